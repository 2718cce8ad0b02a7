// Rate limits (Problem::rate_limit, previous_command, cycle_time): validated field by field,
// applied by the effective problem builder as the rate box ∩ the position box, the position box
// winning when they do not meet, and obeyed by every registered allocator.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>

#include "ftalloc/allocator.h"
#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/registry.h"
#include "ftalloc/validation.h"
#include "random_problems.h"

namespace ftalloc::test {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr int kAxes = 3;
constexpr int kActuators = 6;
constexpr double kCycle = 0.05;  // s

// Bounds [−1, 1], a previous command inside, rates 2 units/s: the rate box is ±0.1 around it.
Problem RateLimitedProblem(unsigned seed) {
  Rng rng(seed);
  Problem problem = RandomProblem(rng, kAxes, kActuators);
  problem.previous_command = RandomVector(rng, kActuators, -0.8, 0.8);
  problem.rate_limit = Eigen::VectorXd::Constant(kActuators, 2.0);
  problem.cycle_time = kCycle;
  return problem;
}

// --- Validation: each field named ----------------------------------------------------------
struct BrokenCase {
  const char* what;
  std::function<void(Problem&)> mutate;
  const char* field;
};

std::vector<BrokenCase> BrokenCases() {
  const double nan = kNaN;
  return {
      {"NaN rate", [=](Problem& p) { p.rate_limit[2] = nan; }, "rate_limit[2]"},
      {"negative rate", [](Problem& p) { p.rate_limit[1] = -0.5; }, "rate_limit[1]"},
      {"rate of wrong size", [](Problem& p) { p.rate_limit.resize(kActuators - 1); p.rate_limit.setOnes(); }, "rate_limit:"},
      {"zero cycle time", [](Problem& p) { p.cycle_time = 0.0; }, "cycle_time"},
      {"negative cycle time", [](Problem& p) { p.cycle_time = -0.01; }, "cycle_time"},
      {"infinite cycle time", [](Problem& p) { p.cycle_time = kInf; }, "cycle_time"},
      {"NaN cycle time", [=](Problem& p) { p.cycle_time = nan; }, "cycle_time"},
      {"no previous command", [](Problem& p) { p.previous_command.resize(0); }, "previous_command:"},
      {"NaN previous command", [=](Problem& p) { p.previous_command[3] = nan; }, "previous_command[3]"},
      {"previous command without rates", [](Problem& p) { p.rate_limit.resize(0); p.cycle_time = 0.0; }, "previous_command"},
      {"cycle time without rates", [](Problem& p) { p.rate_limit.resize(0); p.previous_command.resize(0); }, "cycle_time"},
  };
}

class RateLimits : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Allocator> allocator_ = Registry::Global().Create(GetParam());
};

// Rejected with the field named, u and the warm state untouched — from both the full check and
// the per-cycle fast path (the same actuators as the last accepted call, a new previous command).
TEST_P(RateLimits, RejectEachMalformedFieldNamingItAndLeaveTheStateAsItWas) {
  for (const BrokenCase& broken : BrokenCases()) {
    auto undisturbed = Registry::Global().Create(GetParam());
    Solution solution, reference;
    const Problem valid = RateLimitedProblem(1);
    ASSERT_TRUE(allocator_->allocate(valid, &solution) != Status::kInvalidInput) << solution.message();
    undisturbed->allocate(valid, &reference);
    const Eigen::VectorXd u_before = solution.u;
    Problem problem = valid;
    broken.mutate(problem);
    EXPECT_EQ(allocator_->allocate(problem, &solution), Status::kInvalidInput) << broken.what;
    EXPECT_THAT(std::string(solution.message()), StartsWith(broken.field)) << broken.what;
    EXPECT_EQ(solution.u, u_before) << broken.what;
    Problem next = valid;
    next.tau *= 0.9;
    allocator_->allocate(next, &solution);
    undisturbed->allocate(next, &reference);
    EXPECT_EQ(solution.u, reference.u) << broken.what;
  }
}

TEST_P(RateLimits, KeepEveryCommandInsideTheRateBox) {
  for (unsigned seed = 0; seed < 30; ++seed) {
    Problem problem = RateLimitedProblem(seed);
    if (seed % 3 == 1) problem.tau *= 4.0;  // demands that saturate the rate box
    if (seed % 3 == 2) problem.rate_limit[seed % kActuators] = 0.0;  // one actuator frozen
    Solution solution;
    allocator_->allocate(problem, &solution);
    ASSERT_TRUE(solution.IsUsable()) << solution.message();
    for (int j = 0; j < kActuators; ++j) {
      const double step = problem.rate_limit[j] * kCycle;
      EXPECT_GE(solution.u[j], problem.previous_command[j] - step) << "seed " << seed << ", actuator " << j;
      EXPECT_LE(solution.u[j], problem.previous_command[j] + step) << "seed " << seed << ", actuator " << j;
    }
  }
}

// The loop case: same vehicle, the previous command changes each cycle (the validation fast
// path). The box must follow it.
TEST_P(RateLimits, FollowThePreviousCommandFromCycleToCycle) {
  Problem problem = RateLimitedProblem(4);
  problem.tau *= 3.0;
  Solution solution;
  for (int cycle = 0; cycle < 20; ++cycle) {
    allocator_->allocate(problem, &solution);
    ASSERT_TRUE(solution.IsUsable()) << solution.message();
    const double step = 2.0 * kCycle;
    EXPECT_LE((solution.u - problem.previous_command).lpNorm<Eigen::Infinity>(), step * (1 + 1e-12)) << "cycle " << cycle;
    problem.previous_command = solution.u;
  }
}

INSTANTIATE_TEST_SUITE_P(EveryAllocator, RateLimits, ::testing::ValuesIn(RegisteredNames()),
                         [](const auto& info) { return ParamName(info.param); });

// --- The builder ---------------------------------------------------------------------------
TEST(RateBox, IsTheIntersectionOfThePositionAndRateBoxes) {
  Problem problem = RateLimitedProblem(2);
  problem.previous_command << 0.95, -0.95, 0.0, 0.5, -0.3, 0.0;
  problem.rate_limit << 2.0, 2.0, 2.0, kInf, 0.0, 40.0;  // 0.1 per cycle; ∞; frozen; 2 per cycle
  EffectiveProblemBuilder builder;
  builder.Build(problem);
  const EffectiveProblem& e = builder.effective();
  const Eigen::VectorXd lower = (Eigen::VectorXd(6) << 0.85, -1.0, -0.1, -1.0, -0.3, -1.0).finished();
  const Eigen::VectorXd upper = (Eigen::VectorXd(6) << 1.0, -0.85, 0.1, 1.0, -0.3, 1.0).finished();
  EXPECT_LE((e.lower - lower).lpNorm<Eigen::Infinity>(), 4 * kEpsilon);
  EXPECT_LE((e.upper - upper).lpNorm<Eigen::Infinity>(), 4 * kEpsilon);
  EXPECT_EQ(e.rate_pinned_count, 0);
  EXPECT_EQ(builder.position_lower(), Eigen::VectorXd::Constant(6, -1.0));
}

// A range fault halves actuator 0's box while its previous command sits at 0.9: the rate box
// [0.8, 1.0] misses [−0.5, 0.5]. The position box wins: the bounds collapse onto 0.5.
TEST(RateBox, CollapsesOntoTheNearestPositionBoundWhenTheBoxesDoNotMeet) {
  Problem problem = RateLimitedProblem(3);
  problem.previous_command[0] = 0.9;
  problem.previous_command[1] = -2.0;  // outside even the nominal box
  problem.health.assign(kActuators, ActuatorHealth{});
  problem.health[0].range = 0.5;
  EffectiveProblemBuilder builder;
  builder.Build(problem);
  const EffectiveProblem& e = builder.effective();
  EXPECT_EQ(e.lower[0], 0.5);
  EXPECT_EQ(e.upper[0], 0.5);
  EXPECT_EQ(e.lower[1], -1.0);
  EXPECT_EQ(e.upper[1], -1.0);
  EXPECT_EQ(e.rate_pinned_count, 2);
  EXPECT_EQ(e.first_rate_pinned, 0);

  Solution solution;
  auto allocator = Registry::Global().Create("weighted-pseudo-inverse");
  allocator->allocate(problem, &solution);
  EXPECT_EQ(solution.u[0], 0.5);
  EXPECT_EQ(solution.u[1], -1.0);
  EXPECT_EQ(solution.diagnostics.rate_pinned, 2);
  EXPECT_EQ(solution.diagnostics.first_rate_pinned, 0);
  EXPECT_THAT(std::string(solution.message()), HasSubstr("rate box misses the position box for 2 actuator(s) (first 0)"));
}

TEST(RateBox, LeavesRemovedActuatorsAtTheirFixedCommand) {
  Problem problem = RateLimitedProblem(5);
  problem.health.assign(kActuators, ActuatorHealth{});
  problem.health[2].stuck = -0.9;  // far from its previous command: stuck is stuck
  problem.health[4].effectiveness = 0.0;
  problem.previous_command[4] = 0.7;
  Solution solution;
  auto allocator = Registry::Global().Create("svd-pseudo-inverse");
  allocator->allocate(problem, &solution);
  EXPECT_EQ(solution.u[2], -0.9);
  EXPECT_EQ(solution.u[4], 0.0);
}

// Rate limits that never bind give the same answer as none.
TEST(RateBox, ChangesNothingWhenTheRatesAreUnlimited) {
  Problem limited = RateLimitedProblem(6);
  limited.rate_limit.setConstant(kInf);
  Problem free = limited;
  free.rate_limit.resize(0);
  free.previous_command.resize(0);
  free.cycle_time = 0.0;
  for (const std::string& name : RegisteredNames()) {
    Solution a, b;
    Registry::Global().Create(name)->allocate(limited, &a);
    Registry::Global().Create(name)->allocate(free, &b);
    EXPECT_EQ(a.u, b.u) << name;
  }
}

TEST(RateBox, AValidProblemPassesValidation) {
  Solution solution;
  EXPECT_TRUE(ValidateProblem(RateLimitedProblem(0), &solution)) << solution.message();
}

}  // namespace
}  // namespace ftalloc::test
