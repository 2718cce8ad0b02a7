// What recommendation.cpp (assessing) and recommendation_ranking.cpp (concluding, ranking)
// share: one demand set with its least attainable misses, one allocator's running totals.
#pragma once

#include <string>
#include <vector>

#include "ftalloc/reference/demand_sets.h"
#include "ftalloc/reference/recommendation.h"

namespace ftalloc::reference::detail {

struct DemandSet {
  bool healthy;
  std::string fault_case;
  const std::vector<int>* axis_priority;  // the vehicle's (AllocatorConfig)
  Problem problem;
  std::vector<Eigen::VectorXd> demands;
  std::vector<double> least_error;  // LeastMissSolver's miss per demand, units of τ
  DemandKind kind;
};

// One allocator's running totals over the demand sets assessed so far.
struct Tally {
  AllocatorAssessment assessment;
  std::vector<std::vector<double>> latency_us;  // [pass][sample]
  double healthy_sum = 0.0, fault_sum = 0.0;
  int healthy_count = 0, fault_count = 0;
};

// Means, latency summary, tiers, the exclusion and the reasons, from the totals.
AllocatorAssessment Conclude(Tally& tally, const RecommendOptions& options);
// Excluded last; then the healthy tier, the fault tier, then the faster p99, then the name.
void Rank(std::vector<AllocatorAssessment>* ranking);

}  // namespace ftalloc::reference::detail
