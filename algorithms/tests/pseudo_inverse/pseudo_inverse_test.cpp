// The pseudo-inverse family (eqs. 37–38 and redistribution) against independent Eigen
// computations: exact on attainable demands, feasible and best-effort on unattainable ones.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "ftalloc/allocator.h"
#include "ftalloc/registry.h"
#include "random_problems.h"

namespace ftalloc::test {
namespace {

// Forward error of a pseudo-inverse solve: G = B W⁻¹ Bᵀ is factored, so rounding is amplified
// by κ(G) = κ(B W^{−1/2})²; 16·m·ε per unit of that, relative to `scale`.
// ε is that of the allocator's scalar type (float for the "-f32" variants).
double SolveTolerance(const Problem& problem, double scale, double epsilon = kEpsilon) {
  const double condition = WeightedCondition(problem);
  return 16.0 * problem.axes() * epsilon * condition * condition * scale;
}

// Seeded problems with m = 3..6 axes and n = m..12 actuators; odd seeds carry faults.
Problem InteriorProblem(unsigned seed) {
  Rng rng(seed);
  const int m = UniformInt(rng, 3, 6);
  const int n = UniformInt(rng, m, 12);
  return RandomInteriorProblem(rng, m, n, /*with_faults=*/seed % 2 == 1);
}

// u = W⁻¹ Bᵀ (B W⁻¹ Bᵀ)⁻¹ τ (eq. 37) over the free actuators, by Cholesky of G.
Eigen::VectorXd WeightedMinimumNormSolution(const Problem& problem) {
  const Eigen::VectorXd inverse_weight = PaperInverseWeights(problem);
  const Eigen::MatrixXd B = FreeB(problem);
  const Eigen::MatrixXd gram = B * inverse_weight.asDiagonal() * B.transpose();
  return inverse_weight.asDiagonal() * B.transpose() * gram.llt().solve(FreeDemand(problem));
}

class PseudoInverseFamily : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Allocator> allocator_ = Registry::Global().Create(GetParam());
  const double epsilon_ = AllocatorEpsilon(GetParam());
};

TEST_P(PseudoInverseFamily, MeetsAttainableDemandExactly) {
  ASSERT_NE(allocator_, nullptr);
  for (unsigned seed = 0; seed < 60; ++seed) {
    const Problem problem = InteriorProblem(seed);
    Solution solution;
    EXPECT_EQ(allocator_->allocate(problem, &solution), Status::kExact)
        << "seed " << seed << ": " << solution.message();
    const Eigen::MatrixXd model_b = ModelB(problem);
    const double miss = (model_b * solution.u - problem.tau).norm();
    EXPECT_LE(miss, SolveTolerance(problem, ForceScale(model_b, solution.u, problem.tau), epsilon_))
        << "seed " << seed;
    EXPECT_EQ(solution.rank, problem.axes()) << "seed " << seed;
  }
}

// In float ("pseudo-inverse-f32": the SVD, κ ε) the same bound at ε_f holds with room.
TEST(PseudoInverse, EqualsMoorePenroseSolutionIgnoringWeights) {
  for (const std::string name : {"pseudo-inverse", "pseudo-inverse-f32"}) {
    std::unique_ptr<Allocator> allocator = Registry::Global().Create(name);
    ASSERT_NE(allocator, nullptr) << name;
    int weighted_cases = 0;
    for (unsigned seed = 0; seed < 60; ++seed) {
      const Problem problem = InteriorProblem(seed);  // odd seeds: weights it must ignore
      const Eigen::MatrixXd B = FreeB(problem);
      const Eigen::VectorXd expected =
          Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(B).pseudoInverse() *
          FreeDemand(problem);
      Solution solution;
      allocator->allocate(problem, &solution);
      const double condition = ConditionNumber(B);
      const double tolerance = 16.0 * problem.axes() * AllocatorEpsilon(name) * condition * condition * expected.norm();
      EXPECT_LE((solution.u - expected).norm(), tolerance) << name << ", seed " << seed;
      // The premise: the fault-weighted answer is further from it than that (weights matter).
      weighted_cases += (WeightedMinimumNormSolution(problem) - expected).norm() > 10.0 * tolerance ? 1 : 0;
    }
    EXPECT_GE(weighted_cases, 20) << name;
  }
}

// The weighted, clipped and redistributed allocators coincide with eq. 37 when nothing saturates.
class FaultWeightedFamily : public PseudoInverseFamily {};

TEST_P(FaultWeightedFamily, EqualsFaultWeightedMinimumNormSolutionInsideTheBox) {
  for (unsigned seed = 0; seed < 60; ++seed) {
    const Problem problem = InteriorProblem(seed);
    const Eigen::VectorXd expected = WeightedMinimumNormSolution(problem);
    Solution solution;
    allocator_->allocate(problem, &solution);
    EXPECT_LE((solution.u - expected).norm(), SolveTolerance(problem, expected.norm(), epsilon_))
        << "seed " << seed;
  }
}

// Faulted (degraded, failed, stuck, shrunk) problems with |τ_i| beyond what the box can produce.
Problem UnattainableProblem(unsigned seed) {
  Rng rng(seed);
  const int m = UniformInt(rng, 3, 6);
  const int n = UniformInt(rng, m, 12);
  Problem problem = RandomProblem(rng, m, n);
  problem.health = RandomDegradation(rng, n, 0.05, 0.5);
  problem.actuator_weight = RandomVector(rng, n, 0.5, 2.0);
  if (seed % 3 == 0) problem.health[0].effectiveness = 0.0;
  if (seed % 3 == 1) problem.health[0].stuck = Uniform(rng, -1.0, 1.0);
  if (seed % 2 == 0) problem.fault_model = FaultModel::kWeightOnly;
  SetUnattainableDemand(rng, &problem);
  return problem;
}

TEST_P(PseudoInverseFamily, StaysInBoundsAndReportsBestEffortForUnattainableDemand) {
  for (unsigned seed = 0; seed < 60; ++seed) {
    const Problem problem = UnattainableProblem(seed);
    Solution solution;
    EXPECT_EQ(allocator_->allocate(problem, &solution), Status::kBestEffort) << "seed " << seed;
    EXPECT_FALSE(solution.message().empty()) << "seed " << seed;
    Eigen::VectorXd lower, upper;
    AdjustedBounds(problem, &lower, &upper);
    EXPECT_TRUE(solution.u.allFinite()) << "seed " << seed;
    EXPECT_TRUE(WithinBounds(solution.u, lower, upper))
        << "seed " << seed << ": u = " << solution.u.transpose();
  }
}

// The shortened step keeps the direction of τ: τ_achieved = α τ with α ∈ (0, 1) (full rank,
// u_p = 0 inside the box, no stuck actuator).
TEST(ShortenedPseudoInverse, KeepsTheDirectionOfAnUnattainableDemand) {
  for (const char* name : {"pseudo-inverse", "weighted-pseudo-inverse", "pseudo-inverse-f32"}) {
    std::unique_ptr<Allocator> allocator = Registry::Global().Create(name);
    for (unsigned seed = 0; seed < 30; ++seed) {
      Rng rng(seed);
      Problem problem = InteriorProblem(seed);  // full rank, nothing stuck
      SetUnattainableDemand(rng, &problem);
      Solution solution;
      EXPECT_EQ(allocator->allocate(problem, &solution), Status::kBestEffort) << name;
      const double alpha = solution.tau_achieved.dot(problem.tau) / problem.tau.squaredNorm();
      EXPECT_GT(alpha, 0.0) << name << ", seed " << seed;
      EXPECT_LT(alpha, 1.0) << name << ", seed " << seed;
      EXPECT_LE((solution.tau_achieved - alpha * problem.tau).norm(),
                SolveTolerance(problem, ForceScale(ModelB(problem), solution.u, problem.tau), AllocatorEpsilon(name)))
          << name << ", seed " << seed;
    }
  }
}

// The clip is 1-Lipschitz, so the float twin stays within the unclipped step's tolerance at ε_f.
TEST(ClippedPseudoInverse, ClipsEachActuatorOfTheWeightedSolution) {
  for (const std::string name : {"clipped-pseudo-inverse", "clipped-pseudo-inverse-f32"}) {
    std::unique_ptr<Allocator> allocator = Registry::Global().Create(name);
    ASSERT_NE(allocator, nullptr) << name;
    int clipped_cases = 0;
    for (unsigned seed = 0; seed < 30; ++seed) {
      Problem problem = InteriorProblem(seed);
      problem.tau *= 4.0;  // some actuators leave the box
      Eigen::VectorXd lower, upper;
      AdjustedBounds(problem, &lower, &upper);
      const Eigen::VectorXd unclipped = WeightedMinimumNormSolution(problem);
      const Eigen::VectorXd expected = unclipped.cwiseMax(lower).cwiseMin(upper);  // eq. 38
      clipped_cases += expected != unclipped ? 1 : 0;
      Solution solution;
      allocator->allocate(problem, &solution);
      EXPECT_LE((solution.u - expected).norm(), SolveTolerance(problem, unclipped.norm(), AllocatorEpsilon(name)))
          << name << ", seed " << seed;
    }
    EXPECT_GE(clipped_cases, 5) << name;  // the premise: clipping was exercised (8 of the 30 seeds)
  }
}

// B = [1 1 1], box [−1, 1]³, actuator 0 four times cheaper: eq. 37 gives u = τ·[4, 1, 1]/6, so
// τ = 2.4 puts actuator 0 at 1.6. Clipping loses 0.6 of the demand; redistribution fixes
// actuator 0 at 1 and spreads the remaining 1.4 over the others: u = [1, 0.7, 0.7].
Problem OneSaturatingActuator() {
  Problem problem;
  problem.B = Eigen::RowVector3d(1.0, 1.0, 1.0);
  problem.tau = Eigen::VectorXd::Constant(1, 2.4);
  problem.lower = Eigen::Vector3d::Constant(-1.0);
  problem.upper = Eigen::Vector3d::Constant(1.0);
  problem.actuator_weight = Eigen::Vector3d(0.5, 1.0, 1.0);  // W = W_u² = diag(0.25, 1, 1)
  return problem;
}

// In float the same answer to 16 ε_f |τ|: G = B W⁻¹ Bᵀ is 1×1 here (κ = 1), each pass a few roundings.
TEST(RedistributedPseudoInverse, MeetsAttainableDemandThatClippingMisses) {
  const Problem problem = OneSaturatingActuator();
  for (const char* suffix : {"", "-f32"}) {
    const std::string clipped_name = std::string("clipped-pseudo-inverse") + suffix;
    const std::string redistributed_name = std::string("redistributed-pseudo-inverse") + suffix;
    const double tolerance = 16 * AllocatorEpsilon(redistributed_name) * problem.tau.norm();
    Solution clipped, redistributed;
    Registry::Global().Create(clipped_name)->allocate(problem, &clipped);
    Registry::Global().Create(redistributed_name)->allocate(problem, &redistributed);

    EXPECT_EQ(clipped.status, Status::kBestEffort) << clipped_name;
    EXPECT_LE((clipped.u - Eigen::Vector3d(1.0, 0.4, 0.4)).norm(), tolerance) << clipped_name;
    EXPECT_EQ(redistributed.status, Status::kExact) << redistributed_name << ": " << redistributed.message();
    EXPECT_LE((redistributed.u - Eigen::Vector3d(1.0, 0.7, 0.7)).norm(), tolerance) << redistributed_name;
    EXPECT_LE(std::abs(redistributed.tau_achieved[0] - 2.4), tolerance) << redistributed_name;
    EXPECT_GE(redistributed.iterations, 2) << redistributed_name;
  }
}

// B = [0 1 1; 1 0 η] (columns c0 = (0, 1), c1 = (1, 0), c2 = (1, η)), η = 1e-3, box [−1, 1]³,
// τ = (0.8, 1 + 0.5η). The first pass is well conditioned (κ ≈ 1.4): eq. 37 gives
// u0 = (2 + 0.2η)/(2 + η²) = 1 + 1e-4, so actuator 0 is fixed at 1. The second pass allocates
// r = τ − c0 = (0.8, 0.5η) over B_F = [1 1; 0 η], whose σ_min/σ_max = η/2 = 5e-4 lies between
// the family's threshold 1e-5 (double keeps it) and the float Gram floor √(64 ε_f) = 2.8e-3:
// B_F v = r exactly gives v = (0.3, 0.5), inside the box, so u = (1, 0.3, 0.5) meets τ. Dropping
// the weak direction (the Gram floor did) gave v ≈ (0.4, 0.4), 0.1 off. Tolerance: an
// orthogonal factorization's 16·m·ε·κ of the second pass, times ‖u‖.
TEST(RedistributedPseudoInverse, LaterPassKeepsTheWeakDirectionOfTwoNearlyParallelColumnsInFloatAsInDouble) {
  constexpr double eta = 1e-3;
  Problem problem;
  problem.B.resize(2, 3);
  problem.B << 0.0, 1.0, 1.0,
               1.0, 0.0, eta;
  problem.tau = Eigen::Vector2d(0.8, 1.0 + 0.5 * eta);
  problem.lower = Eigen::Vector3d::Constant(-1.0);
  problem.upper = Eigen::Vector3d::Constant(1.0);
  Eigen::MatrixXd second_pass(2, 2);
  second_pass << 1.0, 1.0, 0.0, eta;
  const double condition = ConditionNumber(second_pass);
  ASSERT_GT(condition, 1.0 / 2.8e-3);  // the premise: beyond the float Gram floor
  ASSERT_LT(condition, 1e5);           // and within the family's threshold
  const Eigen::Vector3d expected(1.0, 0.3, 0.5);
  for (const std::string name : {"redistributed-pseudo-inverse", "redistributed-pseudo-inverse-f32"}) {
    Solution solution;
    EXPECT_EQ(Registry::Global().Create(name)->allocate(problem, &solution), Status::kExact)
        << name << ": " << solution.message();
    EXPECT_EQ(solution.iterations, 2) << name;
    const double tolerance = 16.0 * problem.axes() * AllocatorEpsilon(name) * condition * expected.norm();
    EXPECT_LE((solution.u - expected).norm(), tolerance) << name << ": u = " << solution.u.transpose();
  }
}

// A case decides "saturates" from the double reference; one whose eq. 37 answer lies within the
// float solve's rounding of a bound could go either way in float, so the float twin is held to
// the pass counts only where the margin to the box exceeds that rounding.
TEST(RedistributedPseudoInverse, TakesMoreThanOnePassWhenTheWeightedSolutionSaturates) {
  for (const std::string name : {"redistributed-pseudo-inverse", "redistributed-pseudo-inverse-f32"}) {
    std::unique_ptr<Allocator> allocator = Registry::Global().Create(name);
    ASSERT_NE(allocator, nullptr) << name;
    int saturated_cases = 0;
    for (unsigned seed = 0; seed < 60; ++seed) {
      Problem problem = InteriorProblem(seed);
      problem.tau *= 1.0 + seed % 5;  // ×1 (inside) up to ×5 (beyond the box)
      Eigen::VectorXd lower, upper;
      AdjustedBounds(problem, &lower, &upper);
      const Eigen::VectorXd weighted = WeightedMinimumNormSolution(problem);
      double margin = std::numeric_limits<double>::infinity();  // nearest approach to a bound of a movable actuator
      for (int j = 0; j < problem.actuators(); ++j) {
        if (upper[j] > lower[j]) margin = std::min({margin, std::abs(weighted[j] - lower[j]), std::abs(upper[j] - weighted[j])});
      }
      const bool in_float = AllocatorEpsilon(name) > kEpsilon;
      const bool decided = !in_float || margin > SolveTolerance(problem, weighted.norm(), AllocatorEpsilon(name));
      const bool saturates = !WithinBounds(weighted, lower, upper);
      Solution solution;
      allocator->allocate(problem, &solution);
      if (saturates) ++saturated_cases;
      if (decided && saturates) EXPECT_GE(solution.iterations, 2) << name << ", seed " << seed;
      if (decided && !saturates) EXPECT_EQ(solution.iterations, 1) << name << ", seed " << seed;
      EXPECT_LE(solution.iterations, problem.actuators()) << name << ", seed " << seed;
      EXPECT_TRUE(WithinBounds(solution.u, lower, upper)) << name << ", seed " << seed;
    }
    EXPECT_GE(saturated_cases, 10) << name;  // the premise: saturation was exercised
  }
}

// Non-zero preferred command: u = u_p + B⁺(τ − B u_p), in a box too wide to bite.
TEST_P(PseudoInverseFamily, StepsFromThePreferredCommand) {
  for (unsigned seed = 0; seed < 30; ++seed) {
    Problem problem = InteriorProblem(seed);
    Rng rng(seed + 1000);
    const int n = problem.actuators();
    problem.preferred = RandomVector(rng, n, -0.5, 0.5);
    problem.lower = Eigen::VectorXd::Constant(n, -1e3);
    problem.upper = Eigen::VectorXd::Constant(n, 1e3);
    const Eigen::MatrixXd B = FreeB(problem);
    Eigen::VectorXd preferred = problem.preferred;
    for (int j = 0; j < n; ++j)
      if (IsRemoved(problem, j)) preferred[j] = 0.0;
    Eigen::VectorXd inverse_weight = PaperInverseWeights(problem);
    if (IsPlainPseudoInverse(GetParam())) {
      for (int j = 0; j < n; ++j) inverse_weight[j] = IsRemoved(problem, j) ? 0.0 : 1.0;
    }
    const Eigen::MatrixXd gram = B * inverse_weight.asDiagonal() * B.transpose();
    const Eigen::VectorXd expected =
        preferred + inverse_weight.asDiagonal() * B.transpose() *
                        gram.ldlt().solve(FreeDemand(problem) - B * preferred);
    Solution solution;
    EXPECT_EQ(allocator_->allocate(problem, &solution), Status::kExact) << "seed " << seed;
    const double condition = ConditionNumber(B * inverse_weight.cwiseSqrt().asDiagonal());
    EXPECT_LE((solution.u - expected).norm(),
              16.0 * problem.axes() * epsilon_ * condition * condition * expected.norm())
        << "seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(Registered, PseudoInverseFamily, ::testing::ValuesIn(kPseudoInverseFamily),
                         [](const auto& info) { return ParamName(info.param); });
INSTANTIATE_TEST_SUITE_P(Registered, FaultWeightedFamily,
                         ::testing::ValuesIn([] {
                           std::vector<std::string> names = {"weighted-pseudo-inverse", "clipped-pseudo-inverse",
                                                             "redistributed-pseudo-inverse",
                                                             "clipped-pseudo-inverse-f32",
                                                             "redistributed-pseudo-inverse-f32"};
                           names.insert(names.end(), kFactoredPseudoInverses.begin(), kFactoredPseudoInverses.end());
                           return names;
                         }()),
                         [](const auto& info) { return ParamName(info.param); });

}  // namespace
}  // namespace ftalloc::test
