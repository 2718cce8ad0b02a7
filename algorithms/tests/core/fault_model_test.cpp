// The fault model (eqs. 31–33): the overflow-free inverse priority weight, the
// EffectiveProblemBuilder for both fault models, and what Allocator::allocate writes for
// stuck and failed actuators.
#include <gtest/gtest.h>

#include <cfloat>
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "ftalloc/allocator.h"
#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/health.h"
#include "ftalloc/registry.h"
#include "random_problems.h"

namespace ftalloc::test {
namespace {

// --- InverseFaultWeight: ω = exp(1 − 1/f) -------------------------------------------------
TEST(InverseFaultWeight, IsOneForHealthyActuator) { EXPECT_EQ(InverseFaultWeight(1.0), 1.0); }

TEST(InverseFaultWeight, IsZeroForFailedActuator) { EXPECT_EQ(InverseFaultWeight(0.0), 0.0); }

TEST(InverseFaultWeight, IsExpMinusOneAtHalfEffectiveness) {
  EXPECT_DOUBLE_EQ(InverseFaultWeight(0.5), std::exp(-1.0));
}

TEST(InverseFaultWeight, IncreasesMonotonicallyWithEffectiveness) {
  std::vector<double> grid;
  for (int k = 0; k <= 1000; ++k) grid.push_back(k / 1000.0);
  for (int e = -300; e <= 0; ++e) grid.push_back(std::pow(10.0, e));
  std::sort(grid.begin(), grid.end());
  for (std::size_t k = 1; k < grid.size(); ++k) {
    const double before = InverseFaultWeight(grid[k - 1]);
    const double after = InverseFaultWeight(grid[k]);
    EXPECT_LE(before, after) << "f = " << grid[k - 1] << " then " << grid[k];
    // Strictly, once ω has left the underflow region.
    if (before > DBL_MIN && grid[k] > grid[k - 1]) {
      EXPECT_LT(before, after) << "f = " << grid[k];
    }
  }
}

// w = exp(1/f − 1) overflows for f < 0.0014; ω must not, and must agree with 1/w where w exists.
TEST(InverseFaultWeight, StaysFiniteWhereThePaperWeightOverflows) {
  for (double f : {1e-300, 1e-10, 0.0014, 0.00144, 0.0015, 0.01, 0.3, 0.9}) {
    const double omega = InverseFaultWeight(f);
    EXPECT_TRUE(std::isfinite(omega)) << "f = " << f;
    EXPECT_GE(omega, 0.0) << "f = " << f;
    const double paper_weight = std::exp(1.0 / f - 1.0);
    if (std::isfinite(paper_weight)) {
      EXPECT_NEAR(omega, 1.0 / paper_weight, 8 * kEpsilon * (1.0 / paper_weight)) << "f = " << f;
    } else {
      EXPECT_LE(omega, 1.0 / DBL_MAX) << "f = " << f;  // ω is below anything 1/w could show
    }
  }
}

// --- EffectiveProblemBuilder ----------------------------------------------------------------
// 3 axes, 4 actuators; axis 0 is reached by actuator 0 alone.
Problem SmallProblem() {
  Problem problem;
  problem.B.resize(3, 4);
  problem.B << 2.0, 0.0, 0.0, 0.0,
               0.0, 1.5, -1.0, 0.0,
               0.0, 0.5, 1.0, -3.0;
  problem.tau = Eigen::Vector3d(0.4, -0.3, 0.8);
  problem.lower = Eigen::Vector4d(-1.0, -0.5, 0.2, -2.0);
  problem.upper = Eigen::Vector4d(1.0, 2.0, 1.0, 0.5);
  problem.preferred = Eigen::Vector4d(0.1, -0.2, 0.3, 0.0);
  problem.actuator_weight = Eigen::Vector4d(1.0, 2.0, 0.5, 4.0);
  problem.health.assign(4, ActuatorHealth{});
  return problem;
}

EffectiveProblem Build(const Problem& problem, EffectiveProblemBuilder* builder) {
  builder->Build(problem);
  return builder->effective();
}

TEST(EffectiveProblemBuilder, EffectivenessAwareScalesColumnsByEffectiveness) {
  Problem problem = SmallProblem();
  const double f[] = {1.0, 0.5, 0.25, 0.8};
  for (int j = 0; j < 4; ++j) problem.health[j].effectiveness = f[j];
  EffectiveProblemBuilder builder;
  const EffectiveProblem e = Build(problem, &builder);
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(e.B.col(j), problem.B.col(j) * f[j]) << "column " << j;
    EXPECT_EQ(builder.model_B().col(j), problem.B.col(j) * f[j]) << "column " << j;
  }
  EXPECT_EQ(e.free_count, 4);
}

TEST(EffectiveProblemBuilder, WeightOnlyKeepsNominalColumns) {
  Problem problem = SmallProblem();
  problem.fault_model = FaultModel::kWeightOnly;
  for (ActuatorHealth& h : problem.health) h.effectiveness = 0.3;
  EffectiveProblemBuilder builder;
  const EffectiveProblem e = Build(problem, &builder);
  EXPECT_EQ(e.B, problem.B);
  EXPECT_EQ(builder.model_B(), problem.B);
}

TEST(EffectiveProblemBuilder, BothModelsSetInverseWeightFromEffectivenessAndActuatorWeight) {
  for (FaultModel model : {FaultModel::kEffectivenessAware, FaultModel::kWeightOnly}) {
    Problem problem = SmallProblem();
    problem.fault_model = model;
    const double f[] = {1.0, 0.5, 0.1, 0.02};
    for (int j = 0; j < 4; ++j) problem.health[j].effectiveness = f[j];
    EffectiveProblemBuilder builder;
    const EffectiveProblem e = Build(problem, &builder);
    const Eigen::VectorXd expected = PaperInverseWeights(problem);  // 1 / (w_u² · exp(1/f − 1))
    for (int j = 0; j < 4; ++j) {
      EXPECT_NEAR(e.inverse_weight[j], expected[j], 8 * kEpsilon * expected[j])
          << ToString(model) << ", actuator " << j;
    }
    EXPECT_EQ(e.actuator_weight, problem.actuator_weight) << ToString(model);
  }
}

TEST(EffectiveProblemBuilder, RangeScalesBothBounds) {
  Problem problem = SmallProblem();
  const double range[] = {1.0, 0.5, 0.8, 0.3};
  for (int j = 0; j < 4; ++j) problem.health[j].range = range[j];
  EffectiveProblemBuilder builder;
  const EffectiveProblem e = Build(problem, &builder);
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(e.lower[j], range[j] * problem.lower[j]) << "actuator " << j;
    EXPECT_EQ(e.upper[j], range[j] * problem.upper[j]) << "actuator " << j;
    EXPECT_TRUE(e.free[j]);
  }
}

TEST(EffectiveProblemBuilder, FailedActuatorIsRemovedWithZeroColumnAndBounds) {
  Problem problem = SmallProblem();
  problem.health[2] = {.effectiveness = 0.0, .range = 0.5, .stuck = std::nullopt};  // bounds 0.5·[0.2, 1]
  EffectiveProblemBuilder builder;
  const EffectiveProblem e = Build(problem, &builder);
  EXPECT_TRUE(e.B.col(2).isZero(0.0));
  EXPECT_TRUE(builder.model_B().col(2).isZero(0.0));
  EXPECT_EQ(e.lower[2], 0.0);
  EXPECT_EQ(e.upper[2], 0.0);
  EXPECT_EQ(e.preferred[2], 0.0);
  EXPECT_EQ(e.inverse_weight[2], 0.0);
  EXPECT_FALSE(e.free[2]);
  EXPECT_EQ(e.free_count, 3);
  EXPECT_EQ(builder.removed_command()[2], 0.1);  // 0 clamped into 0.5·[0.2, 1]
  EXPECT_EQ(e.tau, problem.tau);                 // a failed actuator produces nothing
}

TEST(EffectiveProblemBuilder, StuckActuatorMovesItsEffectIntoTau) {
  for (FaultModel model : {FaultModel::kEffectivenessAware, FaultModel::kWeightOnly}) {
    Problem problem = SmallProblem();
    problem.fault_model = model;
    problem.health[1] = {.effectiveness = 0.5, .range = 1.0, .stuck = 0.4};
    EffectiveProblemBuilder builder;
    const EffectiveProblem e = Build(problem, &builder);
    const double f = model == FaultModel::kEffectivenessAware ? 0.5 : 1.0;
    const Eigen::VectorXd expected_tau = problem.tau - problem.B.col(1) * (f * 0.4);
    EXPECT_LE((e.tau - expected_tau).norm(), 4 * kEpsilon * problem.tau.norm()) << ToString(model);
    EXPECT_TRUE(e.B.col(1).isZero(0.0)) << ToString(model);
    EXPECT_EQ(builder.model_B().col(1), problem.B.col(1) * f) << ToString(model);
    EXPECT_EQ(e.lower[1], 0.0);
    EXPECT_EQ(e.upper[1], 0.0);
    EXPECT_FALSE(e.free[1]);
    EXPECT_EQ(builder.removed_command()[1], 0.4);
  }
}

TEST(EffectiveProblemBuilder, MarksAxisUnreachableWhenAllItsActuatorsFailed) {
  Problem problem = SmallProblem();
  EffectiveProblemBuilder builder;
  EXPECT_EQ(Build(problem, &builder).unreachable_axes, 0u);
  problem.health[0].effectiveness = 0.0;  // axis 0's only actuator
  EXPECT_EQ(Build(problem, &builder).unreachable_axes, 0b001u);
  problem.health[3].effectiveness = 0.0;  // axis 2 keeps actuators 1 and 2
  EXPECT_EQ(Build(problem, &builder).unreachable_axes, 0b001u);
  problem.health[0] = {.effectiveness = 1.0, .range = 1.0, .stuck = 0.5};  // stuck: not free either
  EXPECT_EQ(Build(problem, &builder).unreachable_axes, 0b001u);
}

// A row 1e-24 of another's is still a row: reachable (issue 20: a relative 1e-12 test flagged
// a BlueROV2's axes 1–5 unreachable beside B[0][0] = 1e12).
TEST(EffectiveProblemBuilder, AxisOfATinyRowBesideAHugeEntryIsReachable) {
  Problem problem = SmallProblem();
  EffectiveProblemBuilder builder;
  problem.B.row(1) *= 1e-12;
  problem.B(0, 0) = 1e12;
  EXPECT_EQ(Build(problem, &builder).unreachable_axes, 0u);
}

// Per axis: |τ_i| + Σ_j |B_ij|·max(|u̲_j|, |ū_j|), stuck actuators at their value.
TEST(EffectiveProblemBuilder, AxisForceScaleIsEachAxisDemandPlusItsReach) {
  Problem problem = SmallProblem();
  problem.health[2] = {.effectiveness = 1.0, .range = 1.0, .stuck = 0.5};
  EffectiveProblemBuilder builder;
  const EffectiveProblem& e = Build(problem, &builder);
  for (int i = 0; i < problem.axes(); ++i) {
    double expected = std::abs(problem.tau[i]);
    for (int j = 0; j < 4; ++j) {
      const double reach = j == 2 ? 0.5 : std::max(std::abs(problem.lower[j]), std::abs(problem.upper[j]));
      expected += std::abs(problem.B(i, j)) * reach;
    }
    EXPECT_NEAR(e.axis_force_scale[i], expected, 4 * kEpsilon * expected) << "axis " << i;
  }
}

TEST(EffectiveProblemBuilder, ForceScaleIsDemandPlusLargestProducibleForce) {
  const Problem problem = SmallProblem();
  EffectiveProblemBuilder builder;
  double expected = problem.tau.lpNorm<Eigen::Infinity>();
  for (int j = 0; j < 4; ++j) {
    expected += problem.B.col(j).lpNorm<Eigen::Infinity>() *
                std::max(std::abs(problem.lower[j]), std::abs(problem.upper[j]));
  }
  EXPECT_NEAR(Build(problem, &builder).force_scale, expected, 4 * kEpsilon * expected);
}

// --- Through Allocator::allocate ------------------------------------------------------------
class FaultedAllocation : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Allocator> allocator_ = Registry::Global().Create(GetParam());
};

// 3 axes, 6 actuators: 1 stuck, 4 failed (0 lies below its bounds), 2 degraded and shrunk.
Problem FaultedProblem(Rng& rng, FaultModel model) {
  Problem problem = RandomProblem(rng, 3, 6);
  problem.fault_model = model;
  problem.health.assign(6, ActuatorHealth{});
  problem.health[1].stuck = 0.35;
  problem.lower[4] = 0.4;
  problem.health[4] = {.effectiveness = 0.0, .range = 0.5, .stuck = std::nullopt};
  problem.health[2] = {.effectiveness = 0.6, .range = 0.5, .stuck = std::nullopt};
  return problem;
}

TEST_P(FaultedAllocation, StuckActuatorOutputsItsStuckValue) {
  for (FaultModel model : {FaultModel::kEffectivenessAware, FaultModel::kWeightOnly}) {
    Rng rng(21);
    Solution solution;
    allocator_->allocate(FaultedProblem(rng, model), &solution);
    ASSERT_TRUE(solution.IsUsable()) << solution.message();
    EXPECT_EQ(solution.u[1], 0.35) << ToString(model);
  }
}

TEST_P(FaultedAllocation, FailedActuatorOutputsZeroClampedIntoItsBounds) {
  for (FaultModel model : {FaultModel::kEffectivenessAware, FaultModel::kWeightOnly}) {
    Rng rng(22);
    Problem problem = FaultedProblem(rng, model);
    problem.health[0].effectiveness = 0.0;  // bounds [−1, 1] contain 0
    Solution solution;
    allocator_->allocate(problem, &solution);
    ASSERT_TRUE(solution.IsUsable()) << solution.message();
    EXPECT_EQ(solution.u[4], 0.2) << ToString(model);  // 0 clamped into 0.5·[0.4, 1]
    EXPECT_EQ(solution.u[0], 0.0) << ToString(model);
  }
}

TEST_P(FaultedAllocation, AchievedTauIsModelEffectivenessTimesCommands) {
  for (FaultModel model : {FaultModel::kEffectivenessAware, FaultModel::kWeightOnly}) {
    for (unsigned seed = 0; seed < 20; ++seed) {
      Rng rng(seed);
      Problem problem = FaultedProblem(rng, model);
      if (seed % 2 == 1) SetUnattainableDemand(rng, &problem);  // saturated half of the cases
      Solution solution;
      allocator_->allocate(problem, &solution);
      ASSERT_TRUE(solution.IsUsable()) << solution.message();
      const Eigen::MatrixXd model_b = ModelB(problem);
      const Eigen::VectorXd expected = model_b * solution.u;
      EXPECT_LE((solution.tau_achieved - expected).norm(),
                8 * kEpsilon * model_b.norm() * solution.u.norm())
          << ToString(model) << ", seed " << seed;
      Eigen::VectorXd lower, upper;
      AdjustedBounds(problem, &lower, &upper);
      EXPECT_TRUE(WithinBounds(solution.u, lower, upper))
          << ToString(model) << ", seed " << seed << ": u = " << solution.u.transpose();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EveryAllocator, FaultedAllocation, ::testing::ValuesIn(RegisteredNames()),
                         [](const auto& info) { return ParamName(info.param); });

}  // namespace
}  // namespace ftalloc::test
