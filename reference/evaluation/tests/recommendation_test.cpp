// The ranking puts exact allocators first, excludes what exceeds the latency budget, and says why.
#include "ftalloc/reference/recommendation.h"

#include <gtest/gtest.h>

#include "ftalloc/reference/all_allocators.h"
#include "ftalloc/reference/vehicle_json.h"
#include "tiny_vehicle_fixture.h"

namespace ftalloc::reference {
namespace {

const AllocatorAssessment& Find(const Recommendation& r, const std::string& name) {
  for (const auto& a : r.ranking) {
    if (a.allocator == name) return a;
  }
  ADD_FAILURE() << name << " not ranked";
  return r.ranking.front();
}

TEST(Recommend, ExactAllocatorsRankAboveHeuristicsOnUnattainableDemands) {
  RecommendOptions options;
  options.demands_per_set = 10;
  options.latency_budget_us = 1e9;  // exclusions must not depend on the machine's speed (ASan, load)
  options.allocators = {"pseudo-inverse", "clipped-pseudo-inverse", "active-set-sls", "active-set-min-norm"};
  Recommendation r;
  std::string error;
  ASSERT_TRUE(Recommend(TinyVehicle(), options, AllAllocators(), &r, &error)) << error;
  ASSERT_EQ(r.ranking.size(), 4u);
  EXPECT_EQ(r.fault_cases, (std::vector<std::string>{"healthy", "port failed", "bow stuck at 0.5"}));
  const AllocatorAssessment& sls = Find(r, "active-set-sls");
  EXPECT_LE(sls.healthy_excess_max, 1e-6);
  EXPECT_LE(sls.fault_excess_max, 1e-6);
  EXPECT_EQ(sls.attainable_exact, sls.attainable_solves);
  EXPECT_EQ(sls.solves, 3 * 3 * 10);
  // The plain pseudo-inverse shortens its step on unattainable demands: it misses by more.
  const AllocatorAssessment& plain = Find(r, "pseudo-inverse");
  EXPECT_GT(plain.healthy_excess_max, 1e-3);
  EXPECT_LT(sls.rank, plain.rank);
  for (const auto& a : r.ranking) {
    EXPECT_FALSE(a.excluded) << a.allocator << ": " << a.exclusion;
    EXPECT_EQ(a.bound_violations, 0) << a.allocator;
    EXPECT_GT(a.latency_p99_us, 0.0);
    EXPECT_GE(a.latency_p99_us, a.latency_p50_us);
    EXPECT_GE(a.reasons.size(), 3u);
  }
  const nlohmann::json json = RecommendationToJson(r, options);
  EXPECT_EQ(json["ranking"].size(), 4u);
  EXPECT_TRUE(json.contains("provenance"));
}

TEST(Recommend, LatencyBudgetExcludesWithTheReasonAndRanksThemLast) {
  RecommendOptions options;
  options.demands_per_set = 5;
  options.fault_cases = {"port failed"};
  options.allocators = {"active-set-sls", "weighted-pseudo-inverse"};
  options.latency_budget_us = 1e-6;  // nothing is that fast
  Recommendation r;
  std::string error;
  ASSERT_TRUE(Recommend(TinyVehicle(), options, AllAllocators(), &r, &error)) << error;
  EXPECT_EQ(r.fault_cases, std::vector<std::string>{"port failed"});
  for (const auto& a : r.ranking) {
    EXPECT_TRUE(a.excluded) << a.allocator;
    EXPECT_NE(a.exclusion.find("exceeds the budget"), std::string::npos) << a.exclusion;
  }
}

TEST(Recommend, UnknownFaultCaseOrAllocatorIsNamed) {
  RecommendOptions options;
  options.fault_cases = {"rudder gone"};
  Recommendation r;
  std::string error;
  EXPECT_FALSE(Recommend(TinyVehicle(), options, AllAllocators(), &r, &error));
  EXPECT_NE(error.find("--faults"), std::string::npos) << error;
  EXPECT_NE(error.find("'rudder gone'"), std::string::npos) << error;
  EXPECT_NE(error.find("'port failed'"), std::string::npos) << error;  // lists what exists
  options.fault_cases.clear();
  options.allocators = {"nope"};
  EXPECT_FALSE(Recommend(TinyVehicle(), options, AllAllocators(), &r, &error));
  EXPECT_NE(error.find("'nope'"), std::string::npos) << error;
}

}  // namespace
}  // namespace ftalloc::reference
