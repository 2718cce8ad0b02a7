// Which allocator to deploy on a vehicle: ranked by exactness, fault robustness and measured
// latency within a budget, with the reasons. The engine behind `ftalloc recommend`.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ftalloc/registry.h"
#include "ftalloc/reference/vehicle.h"

namespace ftalloc::reference {

struct RecommendOptions {
  int demands_per_set = 50;          // per fault case and demand kind (attainable, boundary, unattainable)
  std::uint64_t seed = 1;
  double latency_budget_us = 1000.0; // p99 of one allocate() allowed (a 1 kHz cycle by default)
  std::vector<std::string> fault_cases;  // names in the vehicle file, or "healthy"; empty: all
  FaultModel fault_model = FaultModel::kEffectivenessAware;
  std::vector<std::string> allocators;   // empty: every registered allocator
  // Called after each fault case is assessed by every allocator: (done, total, its name).
  std::function<void(int done, int total, const std::string& fault_case)> on_fault_case;
};

struct AllocatorAssessment {
  std::string allocator;
  int solves = 0;
  int attainable_solves = 0, attainable_exact = 0;  // attainable + boundary demands, status exact
  int unusable = 0;                                   // invalid-input or numerical-failure
  int bound_violations = 0;
  // Excess error: (‖W_v(Bu − τ)‖ − ‖W_v(Bu_sls − τ)‖)⁺ / ‖W_v(|τ| + r)‖ (RelativeExcess), the
  // miss beyond the least any allocator can achieve (active-set-sls' closest attainable τ; 0 for
  // attainable τ). Unusable
  // solves count as 1. Healthy: the healthy case; faults: every selected fault case.
  double healthy_excess_max = 0.0, healthy_excess_mean = 0.0;
  double fault_excess_max = 0.0, fault_excess_mean = 0.0;
  // steady_clock around each allocate(), µs, over every demand of every set (after one untimed
  // warm-up solve per set, as in a running control loop); unpinned.
  double latency_p50_us = 0.0, latency_p99_us = 0.0;
  bool excluded = false;
  std::string exclusion;              // why, when excluded
  int rank = 0;                       // 1 = recommended; excluded ones ranked after the others
  std::vector<std::string> reasons;
};

struct Recommendation {
  std::string vehicle;
  std::vector<std::string> fault_cases;  // the cases assessed, "healthy" first when selected
  std::vector<AllocatorAssessment> ranking;  // best first
};

// False with *error naming the unknown allocator or fault case.
bool Recommend(const Vehicle& vehicle, const RecommendOptions& options, const Registry& registry,
               Recommendation* out, std::string* error);

nlohmann::json RecommendationToJson(const Recommendation& recommendation, const RecommendOptions& options);
std::string RecommendationTable(const Recommendation& recommendation, const RecommendOptions& options);

}  // namespace ftalloc::reference
