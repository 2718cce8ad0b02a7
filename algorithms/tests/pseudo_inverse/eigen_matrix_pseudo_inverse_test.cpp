// The pseudo-inverse core by kEigenMatrix (eq. 37 as written) on its own: the formula, its cache,
// its bound under rank loss.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "factored_pseudo_inverse.h"
#include "random_problems.h"

namespace ftalloc::test {
namespace {

double SpectralNorm(const Eigen::MatrixXd& matrix) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(matrix).singularValues()[0];
}

// B⁺ as the weighted-pseudo-inverse family forms it, at the family's rank tolerance by default.
FactoredPseudoInverse<double> EigenMatrixPseudoInverse(double rank_tolerance = 1e-10) {
  return FactoredPseudoInverse<double>(PseudoInverseMethod::kEigenMatrix, rank_tolerance);
}

TEST(EigenMatrixPseudoInverse, EqualsEquation37ForFullRank) {
  for (unsigned seed = 0; seed < 40; ++seed) {
    Rng rng(seed);
    const int m = UniformInt(rng, 3, 6);
    const int n = UniformInt(rng, m, 12);
    const Eigen::MatrixXd B = RandomMatrix(rng, m, n);
    const Eigen::VectorXd inverse_weight = RandomVector(rng, n, 0.05, 2.0);
    const Eigen::MatrixXd gram = B * inverse_weight.asDiagonal() * B.transpose();
    const Eigen::MatrixXd expected = inverse_weight.asDiagonal() * B.transpose() *
                                     gram.ldlt().solve(Eigen::MatrixXd::Identity(m, m));
    FactoredPseudoInverse<double> pseudo_inverse = EigenMatrixPseudoInverse();
    pseudo_inverse.Factor(B, inverse_weight);
    const double condition = ConditionNumber(B * inverse_weight.cwiseSqrt().asDiagonal());
    EXPECT_EQ(pseudo_inverse.rank(), m);
    // error_growth() is κ(B W^-1/2)²: what B⁺ is accurate to, relative to ε (the pseudo-inverse
    // allocators' rounding slack, ShorteningRounding).
    EXPECT_NEAR(pseudo_inverse.error_growth(), condition * condition, 1e-8 * condition * condition) << "seed " << seed;
    EXPECT_LE((pseudo_inverse.matrix() - expected).norm(),
              16.0 * m * kEpsilon * condition * condition * expected.norm())
        << "seed " << seed << ", κ = " << condition;
    // B B⁺ = I: B⁺ is a right inverse.
    EXPECT_LE((B * pseudo_inverse.matrix() - Eigen::MatrixXd::Identity(m, m)).norm(),
              16.0 * m * kEpsilon * condition * condition)
        << "seed " << seed;
  }
}

// error_growth() counts only the kept directions: one below the rank tolerance is dropped.
TEST(EigenMatrixPseudoInverse, ErrorGrowthLeavesOutADroppedDirection) {
  Eigen::MatrixXd B(2, 2);
  B << 1.0, 0.0, 0.0, 1e-8;
  FactoredPseudoInverse<double> pseudo_inverse = EigenMatrixPseudoInverse();
  pseudo_inverse.Factor(B, Eigen::VectorXd::Ones(2));
  EXPECT_EQ(pseudo_inverse.rank(), 1);
  EXPECT_EQ(pseudo_inverse.error_growth(), 1.0);
}

TEST(EigenMatrixPseudoInverse, ZeroInverseWeightGivesTheActuatorAZeroRow) {
  Rng rng(3);
  const Eigen::MatrixXd B = RandomMatrix(rng, 3, 6);
  Eigen::VectorXd inverse_weight = RandomVector(rng, 6, 0.5, 1.0);
  inverse_weight[2] = 0.0;
  FactoredPseudoInverse<double> pseudo_inverse = EigenMatrixPseudoInverse();
  pseudo_inverse.Factor(B, inverse_weight);
  EXPECT_TRUE(pseudo_inverse.matrix().row(2).isZero(0.0));
  EXPECT_EQ(pseudo_inverse.rank(), 3);
}

TEST(EigenMatrixPseudoInverse, RecomputesOnlyWhenBOrWeightsChange) {
  Rng rng(5);
  Eigen::MatrixXd B = RandomMatrix(rng, 4, 7);
  Eigen::VectorXd inverse_weight = RandomVector(rng, 7, 0.5, 1.0);
  FactoredPseudoInverse<double> pseudo_inverse = EigenMatrixPseudoInverse();
  EXPECT_TRUE(pseudo_inverse.Factor(B, inverse_weight));
  EXPECT_EQ(pseudo_inverse.factorizations(), 1);
  const Eigen::MatrixXd B_copy = B;                 // equal values, other storage
  const Eigen::VectorXd weight_copy = inverse_weight;
  EXPECT_FALSE(pseudo_inverse.Factor(B_copy, weight_copy));
  EXPECT_FALSE(pseudo_inverse.Factor(B, inverse_weight));
  EXPECT_EQ(pseudo_inverse.factorizations(), 1);

  B(2, 3) += 0.25;
  EXPECT_TRUE(pseudo_inverse.Factor(B, inverse_weight));
  EXPECT_EQ(pseudo_inverse.factorizations(), 2);
  inverse_weight[6] *= 0.5;
  EXPECT_TRUE(pseudo_inverse.Factor(B, inverse_weight));
  EXPECT_EQ(pseudo_inverse.factorizations(), 3);
  EXPECT_FALSE(pseudo_inverse.Factor(B, inverse_weight));
  EXPECT_EQ(pseudo_inverse.factorizations(), 3);

  const Eigen::MatrixXd wider = RandomMatrix(rng, 4, 8);  // other dimensions
  EXPECT_TRUE(pseudo_inverse.Factor(wider, Eigen::VectorXd::Ones(8)));
  EXPECT_EQ(pseudo_inverse.factorizations(), 4);
  EXPECT_EQ(pseudo_inverse.matrix().rows(), 8);
}

// ‖B⁺‖ ≤ ‖W^{−1/2}‖ / sqrt(rank_tolerance · λ_max(G)), the bound the header promises.
TEST(EigenMatrixPseudoInverse, StaysBoundedWhenBIsNearlySingular) {
  for (unsigned seed = 0; seed < 20; ++seed) {
    Rng rng(seed);
    const Eigen::MatrixXd B = NearlyParallelRows(rng, 4, 8);
    ASSERT_GT(ConditionNumber(B), 1e10) << "premise: B is nearly singular";
    const Eigen::VectorXd inverse_weight = RandomVector(rng, 8, 0.1, 1.0);
    const double rank_tolerance = 1e-10;
    FactoredPseudoInverse<double> pseudo_inverse = EigenMatrixPseudoInverse(rank_tolerance);
    pseudo_inverse.Factor(B, inverse_weight);
    const Eigen::MatrixXd gram = B * inverse_weight.asDiagonal() * B.transpose();
    const double largest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(gram).eigenvalues()[3];
    const double bound =
        std::sqrt(inverse_weight.maxCoeff()) / std::sqrt(rank_tolerance * largest);
    EXPECT_TRUE(pseudo_inverse.matrix().allFinite()) << "seed " << seed;
    EXPECT_LE(SpectralNorm(pseudo_inverse.matrix()), bound * (1 + 1e-6)) << "seed " << seed;
    EXPECT_EQ(pseudo_inverse.rank(), 3) << "seed " << seed;
  }
}

}  // namespace
}  // namespace ftalloc::test
