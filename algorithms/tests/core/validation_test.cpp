// ValidateProblem, exercised through Allocator::allocate of every registered allocator: each
// malformed field is rejected with kInvalidInput and a message that starts with the field's
// name (and index), and a rejected call changes neither the commands nor the allocator's state.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>

#include "ftalloc/allocator.h"
#include "ftalloc/registry.h"
#include "random_problems.h"

namespace ftalloc::test {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr int kAxes = 3;
constexpr int kActuators = 5;

// Every optional field present, so that each one can be broken.
Problem ValidProblem() {
  Rng rng(7);
  Problem problem = RandomProblem(rng, kAxes, kActuators);
  problem.preferred = RandomVector(rng, kActuators, -0.1, 0.1);
  problem.actuator_weight = RandomVector(rng, kActuators, 0.5, 2.0);
  problem.demand_weight = RandomVector(rng, kAxes, 0.5, 2.0);
  problem.health.assign(kActuators, ActuatorHealth{});
  return problem;
}

class Validation : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    allocator_ = Registry::Global().Create(GetParam());
    ASSERT_NE(allocator_, nullptr);
  }

  // Solves the valid problem (so u holds commands), then the mutated one, which must be
  // rejected with a message starting with `field` and u left as it was.
  void ExpectRejected(const std::function<void(Problem&)>& mutate, const std::string& field) {
    Solution solution;
    ASSERT_NE(allocator_->allocate(ValidProblem(), &solution), Status::kInvalidInput)
        << solution.message();
    const Eigen::VectorXd u_before = solution.u;
    Problem problem = ValidProblem();
    mutate(problem);
    EXPECT_EQ(allocator_->allocate(problem, &solution), Status::kInvalidInput);
    EXPECT_EQ(solution.status, Status::kInvalidInput);
    EXPECT_FALSE(solution.IsUsable());
    EXPECT_THAT(std::string(solution.message()), StartsWith(field));
    EXPECT_EQ(solution.u, u_before);
  }

  std::unique_ptr<Allocator> allocator_;
};

TEST_P(Validation, AcceptsTheValidProblemWithEveryOptionalField) {
  Solution solution;
  allocator_->allocate(ValidProblem(), &solution);
  EXPECT_TRUE(solution.IsUsable()) << solution.message();
}

TEST_P(Validation, AcceptsAbsentOptionalFields) {
  Problem problem = ValidProblem();
  problem.preferred.resize(0);
  problem.actuator_weight.resize(0);
  problem.demand_weight.resize(0);
  problem.health.clear();
  Solution solution;
  allocator_->allocate(problem, &solution);
  EXPECT_TRUE(solution.IsUsable()) << solution.message();
}

// --- Non-finite numbers -------------------------------------------------------------------
TEST_P(Validation, RejectsNanInBNamingTheEntry) {
  ExpectRejected([](Problem& p) { p.B(1, 2) = kNaN; }, "B[1][2]");
}
TEST_P(Validation, RejectsInfInBNamingTheEntry) {
  ExpectRejected([](Problem& p) { p.B(0, 4) = kInf; }, "B[0][4]");
}
TEST_P(Validation, RejectsNanInTauNamingTheField) {
  ExpectRejected([](Problem& p) { p.tau[1] = kNaN; }, "tau[1]");
}
TEST_P(Validation, RejectsInfInTauNamingTheField) {
  ExpectRejected([](Problem& p) { p.tau[2] = -kInf; }, "tau[2]");
}
TEST_P(Validation, RejectsNanInLowerNamingTheField) {
  ExpectRejected([](Problem& p) { p.lower[3] = kNaN; }, "lower[3]");
}
TEST_P(Validation, RejectsInfInLowerNamingTheField) {
  ExpectRejected([](Problem& p) { p.lower[0] = -kInf; }, "lower[0]");
}
TEST_P(Validation, RejectsNanInUpperNamingTheField) {
  ExpectRejected([](Problem& p) { p.upper[4] = kNaN; }, "upper[4]");
}
TEST_P(Validation, RejectsInfInUpperNamingTheField) {
  ExpectRejected([](Problem& p) { p.upper[1] = kInf; }, "upper[1]");
}
TEST_P(Validation, RejectsNanInPreferredNamingTheField) {
  ExpectRejected([](Problem& p) { p.preferred[2] = kNaN; }, "preferred[2]");
}
TEST_P(Validation, RejectsInfInPreferredNamingTheField) {
  ExpectRejected([](Problem& p) { p.preferred[0] = kInf; }, "preferred[0]");
}
TEST_P(Validation, RejectsNanInActuatorWeightsNamingTheField) {
  ExpectRejected([](Problem& p) { p.actuator_weight[3] = kNaN; }, "actuator_weights[3]");
}
TEST_P(Validation, RejectsInfInActuatorWeightsNamingTheField) {
  ExpectRejected([](Problem& p) { p.actuator_weight[1] = kInf; }, "actuator_weights[1]");
}
TEST_P(Validation, RejectsNanInDemandWeightsNamingTheField) {
  ExpectRejected([](Problem& p) { p.demand_weight[0] = kNaN; }, "demand_weights[0]");
}
TEST_P(Validation, RejectsInfInDemandWeightsNamingTheField) {
  ExpectRejected([](Problem& p) { p.demand_weight[2] = kInf; }, "demand_weights[2]");
}

// --- Sizes that disagree with B -----------------------------------------------------------
TEST_P(Validation, RejectsTauOfWrongSizeNamingTheField) {
  ExpectRejected([](Problem& p) { p.tau.resize(kAxes + 1); p.tau.setZero(); }, "tau:");
}
TEST_P(Validation, RejectsLowerOfWrongSizeNamingTheField) {
  ExpectRejected([](Problem& p) { p.lower = -Eigen::VectorXd::Ones(kActuators - 1); }, "lower:");
}
TEST_P(Validation, RejectsUpperOfWrongSizeNamingTheField) {
  ExpectRejected([](Problem& p) { p.upper = Eigen::VectorXd::Ones(kActuators + 1); }, "upper:");
}
TEST_P(Validation, RejectsPreferredOfWrongSizeNamingTheField) {
  ExpectRejected([](Problem& p) { p.preferred = Eigen::VectorXd::Zero(kActuators - 1); },
                 "preferred:");
}
TEST_P(Validation, RejectsActuatorWeightsOfWrongSizeNamingTheField) {
  ExpectRejected([](Problem& p) { p.actuator_weight = Eigen::VectorXd::Ones(kActuators + 1); },
                 "actuator_weights:");
}
TEST_P(Validation, RejectsDemandWeightsOfWrongSizeNamingTheField) {
  ExpectRejected([](Problem& p) { p.demand_weight = Eigen::VectorXd::Ones(kAxes - 1); },
                 "demand_weights:");
}
TEST_P(Validation, RejectsHealthOfWrongSizeNamingTheField) {
  ExpectRejected([](Problem& p) { p.health.resize(kActuators - 1); }, "health:");
}

// --- Bounds, weights, priority ------------------------------------------------------------
TEST_P(Validation, RejectsLowerAboveUpperNamingTheField) {
  ExpectRejected([](Problem& p) { p.lower[2] = 0.5, p.upper[2] = 0.25; }, "lower[2]");
  Problem problem = ValidProblem();
  problem.lower[2] = 0.5, problem.upper[2] = 0.25;
  Solution solution;
  allocator_->allocate(problem, &solution);
  EXPECT_THAT(std::string(solution.message()), HasSubstr("upper[2]"));
}
TEST_P(Validation, RejectsZeroActuatorWeightNamingTheField) {
  ExpectRejected([](Problem& p) { p.actuator_weight[1] = 0.0; }, "actuator_weights[1]");
}
TEST_P(Validation, RejectsNegativeActuatorWeightNamingTheField) {
  ExpectRejected([](Problem& p) { p.actuator_weight[4] = -0.5; }, "actuator_weights[4]");
}
TEST_P(Validation, RejectsZeroDemandWeightNamingTheField) {
  ExpectRejected([](Problem& p) { p.demand_weight[1] = 0.0; }, "demand_weights[1]");
}
TEST_P(Validation, RejectsZeroGammaNamingTheField) {
  ExpectRejected([](Problem& p) { p.gamma = 0.0; }, "gamma");
}
TEST_P(Validation, RejectsNanGammaNamingTheField) {
  ExpectRejected([](Problem& p) { p.gamma = kNaN; }, "gamma");
}

// --- Empty B ------------------------------------------------------------------------------
TEST_P(Validation, RejectsBWithoutRowsNamingTheField) {
  ExpectRejected([](Problem& p) {
    p.B.resize(0, kActuators);
    p.tau.resize(0);
    p.demand_weight.resize(0);
  }, "B:");
}
TEST_P(Validation, RejectsBWithoutColumnsNamingTheField) {
  ExpectRejected([](Problem& p) {
    p.B.resize(kAxes, 0);
    for (Eigen::VectorXd* v : {&p.lower, &p.upper, &p.preferred, &p.actuator_weight}) v->resize(0);
    p.health.clear();
  }, "B:");
}

TEST_P(Validation, RejectsMoreThanSixAxesNamingTheField) {
  ExpectRejected([](Problem& p) {
    Rng rng(3);
    p.B = RandomMatrix(rng, 7, kActuators);  // a generalized force has at most 6 axes
    p.tau = Eigen::VectorXd::Zero(7);
    p.demand_weight = Eigen::VectorXd::Ones(7);
  }, "B:");
}

// --- Health -------------------------------------------------------------------------------
TEST_P(Validation, RejectsNegativeEffectivenessNamingTheField) {
  ExpectRejected([](Problem& p) { p.health[2].effectiveness = -0.1; }, "health[2].effectiveness");
}
TEST_P(Validation, RejectsEffectivenessAboveOneNamingTheField) {
  ExpectRejected([](Problem& p) { p.health[0].effectiveness = 1.1; }, "health[0].effectiveness");
}
TEST_P(Validation, RejectsNanEffectivenessNamingTheField) {
  ExpectRejected([](Problem& p) { p.health[4].effectiveness = kNaN; }, "health[4].effectiveness");
}
TEST_P(Validation, RejectsZeroRangeNamingTheField) {
  ExpectRejected([](Problem& p) { p.health[3].range = 0.0; }, "health[3].range");
}
TEST_P(Validation, RejectsRangeAboveOneNamingTheField) {
  ExpectRejected([](Problem& p) { p.health[1].range = 1.5; }, "health[1].range");
}
TEST_P(Validation, RejectsNanStuckValueNamingTheField) {
  ExpectRejected([](Problem& p) { p.health[1].stuck = kNaN; }, "health[1].stuck");
}
TEST_P(Validation, RejectsStuckValueOutsideBoundsNamingTheField) {
  ExpectRejected([](Problem& p) { p.health[3].stuck = p.upper[3] + 0.5; }, "health[3].stuck");
}
TEST_P(Validation, RejectsAllActuatorsFailedNamingTheField) {
  ExpectRejected([](Problem& p) {
    for (ActuatorHealth& h : p.health) h.effectiveness = 0.0;
  }, "health:");
}

// --- What a rejected call leaves behind ---------------------------------------------------
TEST_P(Validation, RejectsNullSolutionWithoutCrashing) {
  EXPECT_EQ(allocator_->allocate(ValidProblem(), nullptr), Status::kInvalidInput);
}

TEST_P(Validation, RejectedCallLeavesCommandsUnchanged) {
  Solution solution;
  solution.u = Eigen::VectorXd::LinSpaced(kActuators, -0.7, 0.9);  // the caller's last commands
  const Eigen::VectorXd caller_commands = solution.u;
  Problem problem = ValidProblem();
  problem.tau[0] = kNaN;
  ASSERT_EQ(allocator_->allocate(problem, &solution), Status::kInvalidInput);
  EXPECT_EQ(solution.u, caller_commands);
}

// A valid call after a rejected one gives what it gives without the rejected call between.
TEST_P(Validation, RejectedCallDoesNotCorruptLaterResults) {
  Rng rng(11);
  const Problem first = ValidProblem();
  Problem second = ValidProblem();
  second.tau = second.B * RandomVector(rng, kActuators, -1.3, 1.3);
  second.health[1].effectiveness = 0.6;
  Problem rejected = RandomProblem(rng, kAxes, kActuators);  // another B, so a cache would move
  rejected.lower[0] = kNaN;

  std::unique_ptr<Allocator> undisturbed = Registry::Global().Create(GetParam());
  Solution expected, actual;
  undisturbed->allocate(first, &expected);
  undisturbed->allocate(second, &expected);
  allocator_->allocate(first, &actual);
  ASSERT_EQ(allocator_->allocate(rejected, &actual), Status::kInvalidInput);
  allocator_->allocate(second, &actual);

  EXPECT_TRUE(actual.IsUsable()) << actual.message();
  EXPECT_EQ(actual.status, expected.status);
  EXPECT_EQ(actual.u, expected.u);  // bitwise: the same arithmetic on the same inputs
  EXPECT_EQ(actual.tau_achieved, expected.tau_achieved);
  EXPECT_EQ(actual.iterations, expected.iterations);
  EXPECT_EQ(actual.rank, expected.rank);
  EXPECT_EQ(actual.message(), expected.message());
}

INSTANTIATE_TEST_SUITE_P(EveryAllocator, Validation, ::testing::ValuesIn(RegisteredNames()),
                         [](const auto& info) { return ParamName(info.param); });

}  // namespace
}  // namespace ftalloc::test
