// Allocators when B loses rank: an axis no actuator reaches (a zero row, or failures that
// empty it) and nearly parallel rows or columns. Every registered allocator must stay finite,
// in its bounds and honest about the unreachable axis; the pseudo-inverse family also reports
// the rank it used and names the rank loss in its message.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "ftalloc/allocator.h"
#include "ftalloc/registry.h"
#include "random_problems.h"

namespace ftalloc::test {
namespace {

using ::testing::HasSubstr;

// 4 axes, 8 actuators, and no actuator acts on axis 2.
Problem ZeroRowProblem(unsigned seed) {
  Rng rng(seed);
  Problem problem = RandomProblem(rng, 4, 8);
  problem.B.row(2).setZero();
  problem.tau[2] = 0.5;  // demand on the unreachable axis
  return problem;
}

// 3 axes, 5 actuators: only actuators 1 and 3 act on axis 1; 1 fails, 3 is stuck at 0.
Problem EmptiedAxisProblem() {
  Rng rng(8);
  Problem problem = RandomProblem(rng, 3, 5);
  problem.B.row(1) << 0.0, 0.8, 0.0, -0.6, 0.0;
  problem.health.assign(5, ActuatorHealth{});
  problem.health[1].effectiveness = 0.0;
  problem.health[3].stuck = 0.0;  // removed, and contributes nothing
  problem.tau[1] = 0.3;
  return problem;
}

Problem NearlyParallelRowsProblem(unsigned seed) {
  Rng rng(seed);
  Problem problem = RandomProblem(rng, 4, 8);
  problem.B = NearlyParallelRows(rng, 4, 8);
  problem.tau = RandomVector(rng, 4, -1.0, 1.0);  // rows 2 and 3 disagree: unattainable
  return problem;
}

// --- Every registered allocator -------------------------------------------------------------
class RankLoss : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Allocator> allocator_ = Registry::Global().Create(GetParam());
};

TEST_P(RankLoss, DemandOnAZeroRowIsBestEffortWithinBoundsAndFlagsTheAxis) {
  for (unsigned seed = 0; seed < 20; ++seed) {
    const Problem problem = ZeroRowProblem(seed);
    Solution solution;
    EXPECT_EQ(allocator_->allocate(problem, &solution), Status::kBestEffort)
        << "seed " << seed << ": " << solution.message();
    EXPECT_TRUE(solution.u.allFinite()) << "seed " << seed;
    EXPECT_TRUE(WithinBounds(solution.u, problem.lower, problem.upper)) << "seed " << seed;
    EXPECT_EQ(solution.unreachable_axes, std::uint64_t{1} << 2) << "seed " << seed;
  }
}

TEST_P(RankLoss, FailuresThatEmptyAnAxisFlagItUnreachable) {
  const Problem problem = EmptiedAxisProblem();
  Solution solution;
  EXPECT_EQ(allocator_->allocate(problem, &solution), Status::kBestEffort) << solution.message();
  EXPECT_EQ(solution.unreachable_axes, std::uint64_t{1} << 1);
  Eigen::VectorXd lower, upper;
  AdjustedBounds(problem, &lower, &upper);
  EXPECT_TRUE(WithinBounds(solution.u, lower, upper)) << solution.u.transpose();
}

TEST_P(RankLoss, NearlyParallelRowsGiveFiniteCommandsInTheBox) {
  for (unsigned seed = 0; seed < 20; ++seed) {
    const Problem problem = NearlyParallelRowsProblem(seed);
    ASSERT_GT(ConditionNumber(problem.B), 1e10) << "premise: B is nearly singular";
    Solution solution;
    allocator_->allocate(problem, &solution);
    EXPECT_TRUE(solution.IsUsable()) << "seed " << seed << ": " << solution.message();
    EXPECT_TRUE(solution.u.allFinite()) << "seed " << seed;
    EXPECT_TRUE(WithinBounds(solution.u, problem.lower, problem.upper)) << "seed " << seed;
  }
}

// Square B whose columns 2 and 3 are parallel up to 1e-12.
TEST_P(RankLoss, NearlyParallelColumnsGiveFiniteCommandsInTheBox) {
  for (unsigned seed = 0; seed < 20; ++seed) {
    Rng rng(seed);
    Problem problem = RandomProblem(rng, 4, 4);
    problem.B.col(3) = problem.B.col(2) + 1e-12 * RandomVector(rng, 4, -1.0, 1.0);
    ASSERT_GT(ConditionNumber(problem.B), 1e10) << "premise: B is nearly singular";
    problem.tau = RandomVector(rng, 4, -1.0, 1.0);
    Solution solution;
    allocator_->allocate(problem, &solution);
    EXPECT_TRUE(solution.IsUsable()) << "seed " << seed << ": " << solution.message();
    EXPECT_TRUE(solution.u.allFinite()) << "seed " << seed;
    EXPECT_TRUE(WithinBounds(solution.u, problem.lower, problem.upper)) << "seed " << seed;
  }
}

// Fewer actuators than axes (n < m): B has full column rank at most n, so a demand in its range
// is met by exactly one command. Found by the allocate fuzzer (2026-12-13): the SVD-based
// pseudo-inverses ran their Householder QR of the n×m Bᵀ past its n rows.
TEST_P(RankLoss, FewerActuatorsThanAxesMeetADemandInTheRangeOfB) {
  const double tolerance = Registry::Global().Find(GetParam())->traits.demand_tolerance;
  for (const auto& [m, n] : {std::pair{6, 1}, std::pair{5, 2}, std::pair{4, 3}, std::pair{2, 1}}) {
    for (unsigned seed = 0; seed < 5; ++seed) {
      Rng rng(100 + seed);
      Problem problem = RandomProblem(rng, m, n);
      const Eigen::VectorXd target = RandomVector(rng, n, -0.5, 0.5);  // inside [−1, 1]
      problem.tau = problem.B * target;
      Solution solution;
      const Status status = allocator_->allocate(problem, &solution);
      const std::string where = std::to_string(m) + "x" + std::to_string(n) + " seed " + std::to_string(seed);
      EXPECT_EQ(status, Status::kExact) << where << ": " << solution.message();
      EXPECT_TRUE(solution.u.allFinite()) << where;
      EXPECT_TRUE(WithinBounds(solution.u, problem.lower, problem.upper)) << where;
      const double scale = ForceScale(problem.B, problem.upper, problem.tau);
      EXPECT_LE((solution.tau_achieved - problem.tau).lpNorm<Eigen::Infinity>(), 2.0 * tolerance * scale) << where;
    }
  }
}

// Every actuator nearly failed (f = 1e-300, effectiveness-aware, B ~ 1e-10): the model B is
// subnormal, so a normal demand is far beyond what the box can reach. Every pseudo-inverse drops
// the directions its B⁺ cannot hold (entries 1/(σ s) beyond the largest double) and answers
// with rank 0; the others answer usably too.
TEST_P(RankLoss, EveryActuatorNearlyFailedGivesAUsableAnswerInTheBox) {
  for (unsigned seed = 0; seed < 5; ++seed) {
    Rng rng(200 + seed);
    Problem problem = RandomProblem(rng, 3, 6);
    problem.B *= 1e-10;  // B·diag(f) ~ 1e-310: subnormal
    problem.health.assign(6, ActuatorHealth{});
    for (ActuatorHealth& h : problem.health) h.effectiveness = 1e-300;
    problem.tau = RandomVector(rng, 3, -1.0, 1.0);
    Solution solution;
    allocator_->allocate(problem, &solution);
    EXPECT_TRUE(solution.IsUsable()) << "seed " << seed << ": " << solution.message();
    EXPECT_TRUE(solution.u.allFinite()) << "seed " << seed;
    EXPECT_TRUE(WithinBounds(solution.u, problem.lower, problem.upper)) << "seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(EveryAllocator, RankLoss, ::testing::ValuesIn(RegisteredNames()),
                         [](const auto& info) { return ParamName(info.param); });

// --- The pseudo-inverse family: rank and message --------------------------------------------
class PseudoInverseRankLoss : public RankLoss {};

TEST_P(PseudoInverseRankLoss, ZeroRowReportsRankAndNamesTheRankLoss) {
  for (unsigned seed = 0; seed < 20; ++seed) {
    Solution solution;
    allocator_->allocate(ZeroRowProblem(seed), &solution);
    EXPECT_EQ(solution.rank, 3) << "seed " << seed;
    EXPECT_THAT(std::string(solution.message()), HasSubstr("rank")) << "seed " << seed;
  }
}

TEST_P(PseudoInverseRankLoss, EmptiedAxisReportsRankAndNamesTheRankLoss) {
  Solution solution;
  allocator_->allocate(EmptiedAxisProblem(), &solution);
  EXPECT_EQ(solution.rank, 2);
  EXPECT_THAT(std::string(solution.message()), HasSubstr("rank"));
}

TEST_P(PseudoInverseRankLoss, NearlyParallelRowsCountAsOneDirection) {
  for (unsigned seed = 0; seed < 20; ++seed) {
    Solution solution;
    allocator_->allocate(NearlyParallelRowsProblem(seed), &solution);
    EXPECT_EQ(solution.rank, 3) << "seed " << seed;
  }
}

// τ = B u* has no component on the zero row, so the remaining axes are met exactly.
TEST_P(PseudoInverseRankLoss, ZeroRowWithoutDemandOnItMeetsTheRestExactly) {
  for (unsigned seed = 0; seed < 20; ++seed) {
    Rng rng(seed);
    Problem problem = ZeroRowProblem(seed);
    SetInteriorDemand(rng, &problem);
    Solution solution;
    EXPECT_EQ(allocator_->allocate(problem, &solution), Status::kExact)
        << "seed " << seed << ": " << solution.message();
    EXPECT_EQ(solution.rank, 3) << "seed " << seed;
    Eigen::MatrixXd reachable(3, 8);  // the rows an actuator acts on
    reachable << problem.B.topRows(2), problem.B.bottomRows(1);
    const double condition = ConditionNumber(reachable);
    EXPECT_LE((problem.B * solution.u - problem.tau).norm(),
              16.0 * 3 * AllocatorEpsilon(GetParam()) * condition * condition *
                  ForceScale(problem.B, solution.u, problem.tau))
        << "seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(Registered, PseudoInverseRankLoss,
                         ::testing::ValuesIn(kPseudoInverseFamily),
                         [](const auto& info) { return ParamName(info.param); });

}  // namespace
}  // namespace ftalloc::test
