// Every allocator × vehicle × fault case × demand set: how exact, how hard it pushes, whether
// it respects the bounds, and how long it takes. The engine behind `ftalloc compare`.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ftalloc/registry.h"
#include "ftalloc/reference/demand_sets.h"
#include "ftalloc/reference/vehicle.h"

namespace ftalloc::reference {

struct ComparisonOptions {
  int demands_per_set = 50;   // per vehicle, fault case and demand kind
  std::uint64_t seed = 1;     // demand sets are seeded from (seed, vehicle, fault case, kind)
  FaultModel fault_model = FaultModel::kEffectivenessAware;
  std::vector<std::string> allocators;  // empty: every registered allocator
  // Keep every allocate()'s wall time in the row (and the JSON), for latency distributions.
  bool keep_latency_samples = false;
};

struct ComparisonRow {
  std::string vehicle, fault_case, demand_kind, allocator;
  int solves = 0;
  std::array<int, 6> status_count{};  // indexed by static_cast<int>(Status)
  // Allocation error ‖W_v(B u − τ)‖₂ / ‖W_v(|τ| + r)‖₂, r each axis' reach (RelativeExcess).
  double mean_error = 0.0, max_error = 0.0;
  double mean_effort = 0.0;  // ‖u‖₂ in the actuators' own units (N and rad mixed)
  // Commands outside the fault-adjusted bounds (no tolerance), or not at their stuck value.
  int bound_violations = 0;
  double mean_iterations = 0.0;
  int max_iterations = 0;
  // Wall time of allocate(), µs, over the solves of this row (not a benchmark: unpinned).
  double latency_p50_us = 0.0, latency_p99_us = 0.0, latency_max_us = 0.0;
  std::vector<double> latency_samples_us;  // in solve order; only with keep_latency_samples
};

// Returns false with *error set when an allocator name is unknown.
bool RunComparison(const std::vector<Vehicle>& vehicles, const ComparisonOptions& options,
                   const Registry& registry, std::vector<ComparisonRow>* rows, std::string* error);

// Rows plus provenance and inputs: {"provenance", "options", "vehicles", "rows"}.
nlohmann::json ComparisonToJson(const std::vector<ComparisonRow>& rows, const ComparisonOptions& options,
                                const std::vector<Vehicle>& vehicles);
std::string ComparisonToCsv(const std::vector<ComparisonRow>& rows);
// Fixed-width summary per vehicle, allocator and demand kind, aggregated over fault cases.
std::string ComparisonSummaryTable(const std::vector<ComparisonRow>& rows);

}  // namespace ftalloc::reference
