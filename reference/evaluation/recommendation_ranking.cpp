#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "ftalloc/reference/pinned_latency.h"
#include "recommendation_parts.h"

namespace ftalloc::reference {

int ExcessTier(double excess) {
  int tier = 0;
  for (const double bound : kTierBounds) {
    if (excess <= bound) return tier;  // false for NaN: the defect tier
    ++tier;
  }
  return tier;
}

const char* ExcessTierName(int tier) {
  static const char* const kNames[] = {"exact", "near-exact", "close", "approximate", "poor", "defect"};
  return kNames[std::clamp(tier, 0, 5)];
}

namespace detail {
namespace {

std::string Format(const char* format, double a, double b = 0.0, double c = 0.0) {
  char text[256];
  std::snprintf(text, sizeof text, format, a, b, c);
  return text;
}

// An excess as the table and reasons print it: 0 when it is a tie with 0 (≤ kTieExcess).
std::string Excess(double excess) { return excess <= kTieExcess ? "0" : Format("%.1e", excess); }

void Exclude(AllocatorAssessment* a, const RecommendOptions& options) {
  if (a->bound_violations > 0) {
    a->excluded = true;
    a->exclusion = std::to_string(a->bound_violations) + " command(s) outside their bounds";
  } else if (a->ranking_latency_p99_us > options.latency_budget_us) {
    a->excluded = true;
    a->exclusion = Format("p99 latency %.1f µs (median of %.0f passes' p99) exceeds the budget of %.1f µs",
                          a->ranking_latency_p99_us, static_cast<double>(a->latency_pass_p99_us.size()),
                          options.latency_budget_us) +
                   (a->warm_start ? " on the trajectories" : "");
  }
}

}  // namespace

AllocatorAssessment Conclude(Tally& tally, const RecommendOptions& options) {
  AllocatorAssessment a = std::move(tally.assessment);
  a.healthy_excess_mean = tally.healthy_sum / std::max(1, tally.healthy_count);
  a.fault_excess_mean = tally.fault_sum / std::max(1, tally.fault_count);
  a.healthy_tier = ExcessTier(a.healthy_excess_max);
  a.fault_tier = ExcessTier(a.fault_excess_max);
  const LatencySummary latency = SummariseLatency(tally.latency_us);
  a.latency_p50_us = latency.p50_us;
  a.latency_p99_us = latency.p99_us;
  a.latency_pass_p99_us = latency.pass_p99_us;
  const LatencySummary along = SummariseLatency(tally.trajectory.latency_us);
  a.trajectory_latency_p50_us = along.p50_us;
  a.trajectory_latency_p99_us = along.p99_us;
  a.trajectory_latency_pass_p99_us = along.pass_p99_us;
  a.trajectory_excess_max = tally.trajectory.max;
  a.trajectory_excess_mean = tally.trajectory.sum / std::max(1, tally.trajectory.count);
  a.trajectory_tier = ExcessTier(a.trajectory_excess_max);
  a.ranking_fault_tier = a.warm_start ? std::max(a.fault_tier, a.trajectory_tier) : a.fault_tier;
  a.ranking_latency_p99_us = a.warm_start ? a.trajectory_latency_p99_us : a.latency_p99_us;
  Exclude(&a, options);
  std::string verdict;
  if (tally.healthy_count > 0) verdict += std::string(ExcessTierName(a.healthy_tier)) + " when healthy";
  if (tally.fault_count > 0) {
    verdict += std::string(verdict.empty() ? "" : ", ") + ExcessTierName(a.fault_tier) + " under faults";
  }
  verdict += std::string(", ") + ExcessTierName(a.trajectory_tier) + " on trajectories";
  a.reasons.push_back(verdict + Format(", p99 %.2f µs", a.ranking_latency_p99_us) +
                      (a.warm_start ? " (warm start: judged on the trajectories)" : "") +
                      (a.defect_count > 0 ? ", " + std::to_string(a.defect_count) + " defect(s)" : ""));
  if (tally.healthy_count > 0) {
    a.reasons.push_back(std::string(ExcessTierName(a.healthy_tier)) + " when healthy: worst excess error " +
                        Excess(a.healthy_excess_max) + ", mean " + Excess(a.healthy_excess_mean) +
                        " of ‖W_v(|τ| + r)‖");
  }
  if (tally.fault_count > 0) {
    a.reasons.push_back(std::string(ExcessTierName(a.fault_tier)) + " under faults: worst excess error " +
                        Excess(a.fault_excess_max) + ", mean " + Excess(a.fault_excess_mean));
  }
  a.reasons.push_back(std::to_string(a.attainable_exact) + "/" + std::to_string(a.attainable_solves) +
                      " attainable demands met exactly" +
                      (a.unusable > 0 ? ", " + std::to_string(a.unusable) + " unusable solve(s)" : ""));
  a.reasons.push_back(Format("latency p50 %.2f µs, p99 %.2f µs ", a.latency_p50_us, a.latency_p99_us) +
                      (a.latency_p99_us <= options.latency_budget_us ? "within" : "over") +
                      Format(" the budget of %.0f µs", options.latency_budget_us));
  a.reasons.push_back(std::string(ExcessTierName(a.trajectory_tier)) + " on trajectories through the faults: worst " +
                      Excess(a.trajectory_excess_max) + ", mean " + Excess(a.trajectory_excess_mean) +
                      Format("; latency p50 %.2f µs, p99 %.2f µs", a.trajectory_latency_p50_us,
                             a.trajectory_latency_p99_us));
  if (a.defect_count > 0) {
    a.reasons.push_back(std::to_string(a.defect_count) +
                        " defect(s): an excess non-finite, above 1 or below the reference (listed in defects)");
  }
  return a;
}

// A lexicographic key of integers, one double and a name: a strict weak order. Excess enters
// only through its tier, so differences below kTieExcess (or within a tier) never decide;
// within a tier the lower p99 wins (the trajectories' for a warm start, ranking_*).
void Rank(std::vector<AllocatorAssessment>* ranking) {
  auto key = [](const AllocatorAssessment& a) {
    return std::make_tuple(a.excluded, a.healthy_tier, a.ranking_fault_tier, a.ranking_latency_p99_us,
                           std::cref(a.allocator));
  };
  std::sort(ranking->begin(), ranking->end(),
            [&](const AllocatorAssessment& x, const AllocatorAssessment& y) { return key(x) < key(y); });
  for (std::size_t i = 0; i < ranking->size(); ++i) (*ranking)[i].rank = static_cast<int>(i) + 1;
}

}  // namespace detail
}  // namespace ftalloc::reference
