// Monte Carlo fault campaigns: random faults and demands per case, every chosen allocator,
// one JSON Lines record per (case, allocator). Case k is seeded from (seed, k) alone, so any
// split into shards (k mod N), any order and any resumption give the same records (all but
// the measured latency).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ftalloc/registry.h"
#include "ftalloc/reference/vehicle.h"

namespace ftalloc::reference {

struct CampaignOptions {
  std::uint64_t seed = 1;
  std::int64_t cases = 1000;
  std::vector<std::string> allocators;  // empty: every registered allocator (filled in by Resolve)
  FaultModel fault_model = FaultModel::kEffectivenessAware;
  // Each actuator is faulted with this probability, the kind uniform over: failed (f = 0),
  // effectiveness f ~ U[0.05, 1), range r ~ U[0.2, 1), stuck at u ~ U[lower, upper].
  double fault_probability = 0.25;
  // Instead: each case draws one of its vehicle's fault cases, uniform (e.g. the generated
  // single and double failures of --faults all-pairs); fault_probability is then unused.
  bool draw_fault_cases = false;
};

// What case k is: drawn from (seed, k) only.
struct CampaignCase {
  std::int64_t index = 0;
  int vehicle = 0;                        // index into the campaign's vehicles (uniform)
  std::vector<ActuatorHealth> health;     // one per actuator
  std::string fault_case;                 // its name, with draw_fault_cases; else empty
  std::string demand_kind;                // attainable | boundary | unattainable (uniform)
  Eigen::VectorXd tau;                    // MakeDemands of that kind for the faulted problem
};

CampaignCase MakeCampaignCase(const std::vector<Vehicle>& vehicles, const CampaignOptions& options,
                              std::int64_t index);

// The campaign's identity: everything that decides its records. Two files belong to the same
// campaign exactly when their headers' "campaign" objects are equal.
nlohmann::json CampaignIdentity(const std::vector<Vehicle>& vehicles, const CampaignOptions& options);
// {"type": "header", "format": "ftalloc-campaign/1", "campaign", "shard": {"index", "count"},
//  "latency_us": how it is measured, "provenance"}.
nlohmann::json CampaignHeader(const nlohmann::json& identity, int shard_index, int shard_count);

// Runs case `c` on every allocator of options.allocators (each created fresh per case, so no
// warm-start state crosses cases) and returns one record per allocator:
// {"type": "case", "case", "vehicle", "health", "demand_kind", "tau", "allocator", "status",
//  "error" (‖W_v(Bu − τ)‖, units of τ), "relative_error" (÷ ‖W_v(|τ| + r)‖, RelativeExcess), "effort" (‖u‖₂),
//  "bound_violations", "iterations", "latency_us" (steady_clock around allocate(), on the calling
//  thread: the shard run's workers are pinned), "u"}. Safe to call from several threads at once.
// `skip(allocator)` true leaves that allocator out (already written).
class CampaignRunner {
 public:
  // False with *error when an allocator is unknown; fills options.allocators when empty.
  bool Init(std::vector<Vehicle> vehicles, CampaignOptions options, const Registry& registry, std::string* error);
  const CampaignOptions& options() const { return options_; }
  const std::vector<Vehicle>& vehicles() const { return vehicles_; }
  std::vector<nlohmann::json> Run(std::int64_t index, const std::vector<bool>& skip_allocator) const;

 private:
  std::vector<Vehicle> vehicles_;
  CampaignOptions options_;
  std::vector<const RegisteredAllocator*> entries_;
};

}  // namespace ftalloc::reference
