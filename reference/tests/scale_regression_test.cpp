// The kept cases of issue 20 about scale (data/regressions/, each file's "notes"): a huge entry
// of B, τ = 0 in the ranking metric, τ = 1e308 in WLS and an all-subnormal B. Every registered
// allocator is replayed on each; the checks are computed from the Problem alone.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/all_allocators.h"
#include "ftalloc/reference/json_reader.h"
#include "ftalloc/reference/problem_json.h"
#include "ftalloc/reference/solve_metrics.h"

namespace ftalloc::reference {
namespace {

std::vector<Problem> Kept(const std::string& name) {
  nlohmann::json value;
  std::vector<Problem> problems;
  bool was_array = false;
  std::string error;
  const std::string file = std::string(FTALLOC_DATA_DIR) + "/regressions/" + name;
  EXPECT_TRUE(LoadJsonFile(file, &value, &error) && ParseProblems(value, &problems, &was_array, &error)) << error;
  return problems;
}

// Per axis: |τ_i| + Σ_j |B_ij|·max(|u̲_j|, |ū_j|) (all healthy in these files).
Eigen::VectorXd AxisReach(const Problem& p) {
  const Eigen::VectorXd bound = p.lower.cwiseAbs().cwiseMax(p.upper.cwiseAbs());
  return p.tau.cwiseAbs() + p.B.cwiseAbs() * bound;
}

// huge_entry_silences_the_demand.json: B[0][0] = 1e12 (and 1e6) beside a BlueROV2's entries
// of order 1, Z demand 100 N. No axis is unreachable, and an allocator that says exact meets
// every axis to its tolerance of that axis's own reach.
TEST(ScaleRegression, AHugeEntryOfBLeavesEveryOtherAxisItsDemand) {
  for (const Problem& p : Kept("huge_entry_silences_the_demand.json")) {
    const Eigen::VectorXd reach = AxisReach(p);
    for (const RegisteredAllocator& entry : AllAllocators().entries()) {
      Solution s;
      const Status status = entry.create()->allocate(p, &s);
      const std::string what = entry.name + " (B00 " + std::to_string(p.B(0, 0)) + "): " + std::string(s.message());
      EXPECT_TRUE(s.IsUsable()) << what;
      EXPECT_EQ(s.unreachable_axes, 0u) << what;
      const Eigen::ArrayXd miss = (p.B * s.u - p.tau).cwiseAbs().array() / reach.array();
      if (status == Status::kExact) {
        EXPECT_LE(miss.maxCoeff(), 2.0 * entry.traits.demand_tolerance) << what;
      }
    }
  }
}

// zero_demand_ranking_excess_overflows.json: τ = 0 after two demands, through one instance per
// allocator (warm-active-set-wls-f32 left a 3.2e-4 miss there, ranked as 3.2e+296). The excess
// recommend ranks by is finite and at most 2 (|(B u)_i| ≤ reach_i) on every step.
TEST(ScaleRegression, RankingExcessOfAZeroDemandIsFinite) {
  const std::vector<Problem> problems = Kept("zero_demand_ranking_excess_overflows.json");
  ASSERT_EQ(problems.size(), 3u);
  ASSERT_TRUE(problems.back().tau.isZero(0.0));
  for (const RegisteredAllocator& entry : AllAllocators().entries()) {
    auto allocator = entry.create();
    for (const Problem& p : problems) {
      Solution s;
      allocator->allocate(p, &s);
      if (!s.IsUsable()) continue;
      EffectiveProblemBuilder faulted;
      faulted.Build(p);
      const double excess = RelativeExcess(p, faulted.effective(), s.tau_achieved, 0.0);
      EXPECT_TRUE(std::isfinite(excess)) << entry.name;
      EXPECT_LE(excess, 2.0) << entry.name << ": excess " << excess;
    }
  }
}

// wls_numerical_failure_tau_1e308.json: τ_X = 1e308, unattainable by 306 orders. Every
// allocator, the WLS ones included, answers best-effort with a usable command (ceres-wls, the
// reference with its own stopping rules, usable: it stops at max-iterations there).
TEST(ScaleRegression, EveryAllocatorAnswersTau1e308BestEffort) {
  const Problem p = Kept("wls_numerical_failure_tau_1e308.json").at(0);
  for (const RegisteredAllocator& entry : AllAllocators().entries()) {
    Solution s;
    const Status status = entry.create()->allocate(p, &s);
    EXPECT_TRUE(s.IsUsable()) << entry.name << ": " << s.message();
    if (entry.traits.allocation_free) {
      EXPECT_EQ(status, Status::kBestEffort) << entry.name << ": " << s.message();
    }
    EXPECT_TRUE(s.u.allFinite()) << entry.name;
  }
}

// pinv_numerical_failure_subnormal_b.json: every entry of B is 5e-324, so B⁺ (entries ~1e321)
// is not representable. Every allocator answers best-effort; a pseudo-inverse reports rank 0.
TEST(ScaleRegression, AnAllSubnormalBIsAnsweredRankZeroBestEffort) {
  const Problem p = Kept("pinv_numerical_failure_subnormal_b.json").at(0);
  for (const RegisteredAllocator& entry : AllAllocators().entries()) {
    Solution s;
    const Status status = entry.create()->allocate(p, &s);
    EXPECT_EQ(status, Status::kBestEffort) << entry.name << ": " << s.message();
    if (s.rank >= 0) {
      EXPECT_EQ(s.rank, 0) << entry.name << ": " << s.message();
    }
  }
}

}  // namespace
}  // namespace ftalloc::reference
