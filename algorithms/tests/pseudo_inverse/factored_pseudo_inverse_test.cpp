// The factored pseudo-inverses (SVD, COD, Cholesky, precomputed; double and float) against a
// long-double reference computed independently with Eigen's complete orthogonal
// decomposition, with tolerances that follow each allocator's scalar type and method: the
// orthogonal methods lose about κ·ε, the normal equations (Cholesky) κ²·ε.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <memory>
#include <string>

#include "factored_pseudo_inverse.h"
#include "pseudo_inverse.h"
#include "ftalloc/registry.h"
#include "random_problems.h"

namespace ftalloc::test {
namespace {

using LongMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using LongVector = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

// u = W^{−1/2} (B W^{−1/2})⁺ τ over the free actuators (eq. 37), in long double; pivots of the
// column-pivoted QR below 1e-8 of the largest are dropped.
Eigen::VectorXd LongDoubleWeightedSolution(const Problem& problem) {
  const Eigen::VectorXd root = PaperInverseWeights(problem).cwiseSqrt();
  const LongMatrix scaled = (FreeB(problem) * root.asDiagonal()).cast<long double>();
  const LongVector demand = FreeDemand(problem).cast<long double>();
  Eigen::CompleteOrthogonalDecomposition<LongMatrix> cod;
  cod.setThreshold(1e-8L);  // pivots of a direction lost to rounding (1e-16) count as zero
  cod.compute(scaled);
  const LongVector x = cod.solve(demand);
  return root.cwiseProduct(x.cast<double>());
}

// The methods that form G = B W⁻¹ Bᵀ (the normal equations) and so square κ.
bool IsCholesky(const std::string& name) { return name.starts_with("cholesky") || name.starts_with("eigen"); }

class FactoredPseudoInverses : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Allocator> allocator_ = Registry::Global().Create(GetParam());
  const double epsilon_ = AllocatorEpsilon(GetParam());
  // Forward error bound: 16·m·ε·κ (orthogonal) or 16·m·ε·κ² (normal equations), times ‖u‖.
  double Tolerance(const Problem& problem, double scale) const {
    const double condition = WeightedCondition(problem);
    return 16.0 * problem.axes() * epsilon_ * (IsCholesky(GetParam()) ? condition * condition : condition) * scale;
  }
};

TEST_P(FactoredPseudoInverses, DeclareTheirScalarsEpsilonAndATolerancePastIt) {
  const AllocatorTraits traits = allocator_->traits();
  const bool single = GetParam().ends_with("-f32");
  EXPECT_EQ(traits.epsilon, single ? double(std::numeric_limits<float>::epsilon()) : kEpsilon);
  EXPECT_EQ(traits.demand_tolerance, single ? 1024.0 * traits.epsilon : 1e-9);
  EXPECT_TRUE(traits.allocation_free);
}

TEST_P(FactoredPseudoInverses, AgreeWithTheLongDoubleWeightedSolution) {
  for (unsigned seed = 0; seed < 60; ++seed) {
    Rng rng(seed);
    const int m = UniformInt(rng, 1, 6);
    const int n = UniformInt(rng, m, 32);
    const Problem problem = RandomInteriorProblem(rng, m, n, /*with_faults=*/seed % 2 == 1, 1e2);
    const Eigen::VectorXd expected = LongDoubleWeightedSolution(problem);
    Solution solution;
    EXPECT_EQ(allocator_->allocate(problem, &solution), Status::kExact) << "seed " << seed << ": " << solution.message();
    EXPECT_EQ(solution.rank, m) << "seed " << seed;
    EXPECT_LE((solution.u - expected).norm(), Tolerance(problem, expected.norm()))
        << "seed " << seed << ", m " << m << ", n " << n << ", κ " << WeightedCondition(problem);
  }
}

// An axis no actuator reaches (row 2 zero) is dropped and named; the rest is met exactly.
TEST_P(FactoredPseudoInverses, NameTheAxisAZeroRowDrops) {
  for (unsigned seed = 0; seed < 20; ++seed) {
    Rng rng(seed);
    Problem problem = RandomProblem(rng, 4, 9);
    problem.B.row(2).setZero();
    SetInteriorDemand(rng, &problem);
    Solution solution;
    EXPECT_EQ(allocator_->allocate(problem, &solution), Status::kExact) << solution.message();
    EXPECT_EQ(solution.rank, 3);
    EXPECT_EQ(solution.diagnostics.dropped_axes, std::uint64_t{1} << 2);
    EXPECT_EQ(solution.diagnostics.dropped_axes, std::uint64_t{1} << 2) << solution.message();
    EXPECT_GT(solution.diagnostics.drop_threshold, 0.0);
  }
}

// Rows 1 and 3 parallel to 1e-9: numerically one direction, so one of them is dropped.
TEST_P(FactoredPseudoInverses, DropOneOfTwoNearlyParallelAxes) {
  for (unsigned seed = 0; seed < 20; ++seed) {
    Rng rng(seed);
    Problem problem = RandomProblem(rng, 4, 9);
    problem.B.row(3) = problem.B.row(1) * 0.7 + 1e-9 * RandomMatrix(rng, 1, 9);
    Solution solution;
    allocator_->allocate(problem, &solution);
    EXPECT_EQ(solution.rank, 3) << "seed " << seed;
    const std::uint64_t dropped = solution.diagnostics.dropped_axes;
    EXPECT_TRUE(dropped == std::uint64_t{1} << 1 || dropped == std::uint64_t{1} << 3) << solution.message();
  }
}

// Row 3 = 0.7 · row 1 exactly and τ inconsistent with it: every method, Cholesky included, drops
// one direction and shares the demand of the two axes in least squares, as the reference does.
TEST_P(FactoredPseudoInverses, ShareTheDemandOfExactlyDependentAxesInLeastSquares) {
  for (unsigned seed = 0; seed < 20; ++seed) {
    Rng rng(seed);
    Problem problem = RandomProblem(rng, 4, 9);
    problem.lower.setConstant(-1e3);
    problem.upper.setConstant(1e3);
    problem.B.row(3) = 0.7 * problem.B.row(1);
    problem.tau = RandomVector(rng, 4, -1.0, 1.0);
    const Eigen::VectorXd expected = LongDoubleWeightedSolution(problem);
    const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(FreeB(problem)).singularValues();
    const double condition = sigma[0] / sigma[2];  // of the three directions kept
    Solution solution;
    allocator_->allocate(problem, &solution);  // (the status is relative to the 1e3-wide box)
    EXPECT_EQ(solution.rank, 3);
    const double growth = IsCholesky(GetParam()) ? condition * condition : condition;
    EXPECT_LE((solution.u - expected).norm(), 16.0 * 4 * epsilon_ * growth * expected.norm()) << "seed " << seed;
  }
}

// B and τ scaled by 1e120 (beyond float's range): the normalisation at the boundary gives the
// same command as the unscaled problem.
TEST_P(FactoredPseudoInverses, NormaliseBeforeConvertingSoHugeBAndTauWork) {
  Rng rng(5);
  Problem problem = RandomInteriorProblem(rng, 5, 12, true);
  Solution plain, scaled;
  allocator_->allocate(problem, &plain);
  problem.B *= 1e120;
  problem.tau *= 1e120;
  ASSERT_EQ(allocator_->allocate(problem, &scaled), Status::kExact) << scaled.message();
  EXPECT_LE((scaled.u - plain.u).norm(), 16.0 * epsilon_ * WeightedCondition(problem) * plain.u.norm());
}

INSTANTIATE_TEST_SUITE_P(Registered, FactoredPseudoInverses, ::testing::ValuesIn(kFactoredPseudoInverses),
                         [](const auto& info) { return ParamName(info.param); });

// kPrecomputed forms B⁺ once per B (and W⁻¹): the control loop with fixed B pays a product.
TEST(PrecomputedPseudoInverse, RefactorsOnlyWhenBOrTheWeightsChange) {
  FactoredPseudoInverse<double> precomputed(PseudoInverseMethod::kPrecomputed, 1e-10);
  FactoredPseudoInverse<double> svd(PseudoInverseMethod::kSvd, 1e-10);
  Rng rng(3);
  Eigen::MatrixXd B = RandomMatrix(rng, 5, 10);
  Eigen::VectorXd weight = Eigen::VectorXd::Ones(10);
  Eigen::VectorXd step, expected;
  for (int cycle = 0; cycle < 5; ++cycle) {
    const Eigen::VectorXd residual = RandomVector(rng, 5, -1.0, 1.0);
    precomputed.Factor(B, weight);
    precomputed.Apply(residual, step);
    svd.Factor(B, weight);
    svd.Apply(residual, expected);
    EXPECT_LE((step - expected).norm(), 64 * kEpsilon * ConditionNumber(B) * expected.norm());
  }
  EXPECT_EQ(precomputed.factorizations(), 1);
  EXPECT_EQ(svd.factorizations(), 5);
  weight[4] = 0.5;
  precomputed.Factor(B, weight);
  B(0, 0) += 0.25;
  precomputed.Factor(B, weight);
  EXPECT_EQ(precomputed.factorizations(), 3);
}

// The stated thresholds: σ_min/σ_max = 1e-3 is kept by every method in double and by the
// orthogonal ones in float, but dropped by float Cholesky and eigen, whose floor is sqrt(64 ε_f) = 2.8e-3.
TEST(FactoredPseudoInverseThresholds, FollowTheScalarAndTheMethod) {
  EXPECT_EQ(RankThreshold(PseudoInverseMethod::kSvd, 1e-5, kEpsilon), 1e-5);
  EXPECT_EQ(RankThreshold(PseudoInverseMethod::kCholesky, 1e-5, kEpsilon), 1e-5);
  const double float_epsilon = std::numeric_limits<float>::epsilon();
  EXPECT_EQ(RankThreshold(PseudoInverseMethod::kCod, 1e-5, float_epsilon), 1e-5);
  EXPECT_NEAR(RankThreshold(PseudoInverseMethod::kCholesky, 1e-5, float_epsilon), 2.76e-3, 1e-5);

  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(3, 4);
  B(0, 0) = 1.0, B(1, 1) = 1.0, B(2, 2) = 1e-3, B(2, 3) = 0.0;  // σ = 1, 1, 1e-3
  const Eigen::VectorXd weight = Eigen::VectorXd::Ones(4);
  for (const PseudoInverseMethod method : {PseudoInverseMethod::kSvd, PseudoInverseMethod::kCod,
                                           PseudoInverseMethod::kCholesky, PseudoInverseMethod::kPrecomputed,
                                           PseudoInverseMethod::kEigen}) {
    const bool gram = method == PseudoInverseMethod::kCholesky || method == PseudoInverseMethod::kEigen;
    FactoredPseudoInverse<double> in_double(method, 1e-10);
    FactoredPseudoInverse<float> in_float(method, 1e-10);
    in_double.Factor(B, weight);
    in_float.Factor(B, weight);
    EXPECT_EQ(in_double.rank(), 3) << ToString(method);
    EXPECT_EQ(in_float.rank(), gram ? 2 : 3) << ToString(method);
    if (gram) {
      EXPECT_EQ(in_float.dropped_axes(), std::uint64_t{1} << 2) << ToString(method);
    }
  }
}

// The redistributed pseudo-inverse's later passes in float (FactoredPseudoInverse<float> by
// kCod): σ = 1, 5e-4 — between the family's 1e-5 and the float Gram floor 2.8e-3 — is kept, as in
// double, where the default kEigen drops it; the step B⁺r = B⁻¹r = (0.3, 0.4) to 16·m·ε_f·κ‖u‖
// (without the weak direction it would be (0.3, 0)).
TEST(FaultWeightedPseudoInverseInFloat, CodKeepsTheDirectionTheGramFloorDrops) {
  Eigen::MatrixXd B(2, 2);
  B << 1.0, 0.0, 0.0, 5e-4;  // σ_min/σ_max = 5e-4
  const Eigen::VectorXd weight = Eigen::VectorXd::Ones(2);
  FactoredPseudoInverse<float> gram(PseudoInverseMethod::kEigen, 1e-10), cod(PseudoInverseMethod::kCod, 1e-10);
  EXPECT_NEAR(gram.threshold(), 2.76e-3, 1e-5);
  EXPECT_EQ(cod.threshold(), 1e-5);
  gram.Factor(B, weight);
  cod.Factor(B, weight);
  EXPECT_EQ(gram.rank(), 1);
  EXPECT_EQ(cod.rank(), 2);
  const Eigen::Vector2d residual(0.3, 2e-4);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(2);
  cod.Step(u, residual, u);
  const Eigen::Vector2d expected(0.3, 0.4);
  const double condition = 1.0 / 5e-4;
  EXPECT_LE((u - expected).norm(), 16.0 * 2 * std::numeric_limits<float>::epsilon() * condition * expected.norm())
      << u.transpose();
}

}  // namespace
}  // namespace ftalloc::test
