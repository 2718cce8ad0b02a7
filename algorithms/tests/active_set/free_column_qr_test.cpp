// FreeColumnQr: MIN-NORM's equality subproblem min ½ zᵀz, z = D^-½(u − u_p), s.t. B_F(u − u_p) = r,
// checked against an SVD pseudo-inverse in long double, on a rank-deficient B_F, and on a
// B of condition 1e8 where the normal equations lose the equality.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <random>

#include "free_column_qr.h"

namespace ftalloc {
namespace {

using LongMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using LongVector = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

// The step of least D⁻¹-norm with B_F step = r: step = D B_Fᵀ (B_F D B_Fᵀ)⁺ r, by SVD of
// B_F D^½ in long double.
LongVector ReferenceStep(const Eigen::MatrixXd& B, const Eigen::VectorXd& d, const AxisVector& r) {
  const LongVector root = d.cast<long double>().cwiseSqrt();
  const LongMatrix scaled = B.cast<long double>() * root.asDiagonal();
  Eigen::JacobiSVD<LongMatrix> svd(scaled, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(1e-12L);  // the data are doubles: a dependence holds to ~1e-16, not to ε_long
  const LongVector z = svd.solve(r.cast<long double>());
  return root.cwiseProduct(z);
}

struct Factored {
  FreeColumnQr qr;
  Eigen::VectorXd step;
  AxisVector lambda;
};

void FactorAndSolve(const Eigen::MatrixXd& B, const Eigen::VectorXd& d, const AxisVector& r, Factored* f) {
  const Eigen::Matrix<bool, Eigen::Dynamic, 1> free = Eigen::Matrix<bool, Eigen::Dynamic, 1>::Constant(B.cols(), true);
  f->qr.Resize(static_cast<int>(B.rows()), static_cast<int>(B.cols()));
  f->qr.Factor(B, d, free, 1e-11);
  f->step = Eigen::VectorXd::Zero(B.cols());
  f->lambda.resize(B.rows());
  f->qr.Solve(r, f->step, f->lambda);
}

TEST(FreeColumnQr, MatchesThePseudoInverseAndItsMultiplier) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> entry(-1.0, 1.0), weight(0.1, 10.0);
  const Eigen::MatrixXd B = Eigen::MatrixXd::NullaryExpr(4, 9, [&] { return entry(rng); });
  const Eigen::VectorXd d = Eigen::VectorXd::NullaryExpr(9, [&] { return weight(rng); });
  const AxisVector r = AxisVector::NullaryExpr(4, [&] { return entry(rng); });
  Factored f;
  FactorAndSolve(B, d, r, &f);
  EXPECT_EQ(f.qr.rank(), 4);
  const LongVector reference = ReferenceStep(B, d, r);
  for (int j = 0; j < 9; ++j) EXPECT_NEAR(f.step[j], static_cast<double>(reference[j]), 1e-13);
  // Stationarity: step = D B_Fᵀ λ.
  const Eigen::VectorXd from_lambda = d.cwiseProduct(B.transpose() * f.lambda);
  EXPECT_LE((from_lambda - f.step).lpNorm<Eigen::Infinity>(), 1e-13);
  EXPECT_LE(f.qr.inconsistency().lpNorm<Eigen::Infinity>(), 0.0);
  AxisVector direction = r;
  f.qr.RemoveRange(direction);  // B_F spans every axis
  EXPECT_EQ(direction.lpNorm<Eigen::Infinity>(), 0.0);
}

TEST(FreeColumnQr, RankDeficientColumnsMeetAConsistentDemandAndReportTheInconsistentPart) {
  // Axis 2 = axis 0 + axis 1 for every actuator: rank 2 of 3.
  Eigen::MatrixXd B(3, 5);
  B << 1.0, 0.5, -0.3, 2.0, 0.1,  //
      0.2, -1.0, 0.7, 0.4, 0.9,   //
      1.2, -0.5, 0.4, 2.4, 1.0;
  const Eigen::VectorXd d = Eigen::VectorXd::Constant(5, 2.0);
  const Eigen::VectorXd u = (Eigen::VectorXd(5) << 0.3, -0.2, 0.5, 0.1, -0.4).finished();
  const AxisVector consistent = B * u;
  Factored f;
  FactorAndSolve(B, d, consistent, &f);
  EXPECT_EQ(f.qr.rank(), 2);
  EXPECT_LE((B * f.step - consistent).lpNorm<Eigen::Infinity>(), 1e-14);
  const LongVector reference = ReferenceStep(B, d, consistent);
  for (int j = 0; j < 5; ++j) EXPECT_NEAR(f.step[j], static_cast<double>(reference[j]), 1e-13);
  // Off the range by ν = (1, 1, −1)/√3 (orthogonal to every column): the least-squares step and
  // ν as the inconsistency.
  const AxisVector normal = (AxisVector(3) << 1.0, 1.0, -1.0).finished() / std::sqrt(3.0);
  FactorAndSolve(B, d, consistent + 0.25 * normal, &f);
  EXPECT_LE((B * f.step - consistent).lpNorm<Eigen::Infinity>(), 1e-14);
  EXPECT_LE((f.qr.inconsistency() - 0.25 * normal).lpNorm<Eigen::Infinity>(), 1e-15);
  AxisVector direction = normal + B.col(3);
  f.qr.RemoveRange(direction);  // leaves the normal only
  EXPECT_LE((direction - normal).lpNorm<Eigen::Infinity>(), 1e-15);
}

TEST(FreeColumnQr, MeetsTheEqualityToRoundingAtConditionOneE8) {
  // Two nearly parallel columns (singular values √2 and ~1.4e-8) and a demand they produce
  // exactly: the QR step meets it to ε‖B‖‖u‖; the normal equations S = B D Bᵀ (cond 1e16)
  // cannot (the defect this replaced: 1e-9 of the force scale at cond 1e7).
  Eigen::MatrixXd B(2, 2);
  B << 0.6158821376815977, -0.5982854895100076, -0.806020231071366, 0.7829910935829216;
  const Eigen::VectorXd d = Eigen::VectorXd::Ones(2);
  const Eigen::VectorXd u = (Eigen::VectorXd(2) << 14.8, 41.06).finished();
  const AxisVector tau = B * u;
  Factored f;
  FactorAndSolve(B, d, tau, &f);
  EXPECT_EQ(f.qr.rank(), 2);
  const double scale = B.cwiseAbs().maxCoeff() * u.cwiseAbs().maxCoeff();
  EXPECT_LE((B * f.step - tau).lpNorm<Eigen::Infinity>(), 8 * std::numeric_limits<double>::epsilon() * scale);
  const Eigen::MatrixXd S = B * d.asDiagonal() * B.transpose();
  const Eigen::VectorXd normal_step = d.asDiagonal() * B.transpose() * S.ldlt().solve(tau);
  EXPECT_GT((B * normal_step - tau).lpNorm<Eigen::Infinity>(), 1e3 * (B * f.step - tau).lpNorm<Eigen::Infinity>());
}

TEST(FreeColumnQr, OnlyFreeAndMobileActuatorsMove) {
  Eigen::MatrixXd B(2, 4);
  B << 1.0, 0.0, 1.0, 0.5, 0.0, 1.0, 1.0, -0.5;
  const Eigen::VectorXd d = (Eigen::VectorXd(4) << 1.0, 1.0, 0.0, 1.0).finished();  // 2: weight-immobile
  Eigen::Matrix<bool, Eigen::Dynamic, 1> free(4);
  free << true, true, true, false;  // 3: held
  FreeColumnQr qr;
  qr.Resize(2, 4);
  EXPECT_EQ(qr.Factor(B, d, free, 1e-11), 2);
  Eigen::VectorXd step = Eigen::VectorXd::Constant(4, 99.0);
  AxisVector lambda(2);
  qr.Solve((AxisVector(2) << 0.3, -0.7).finished(), step, lambda);
  EXPECT_NEAR(step[0], 0.3, 1e-15);
  EXPECT_NEAR(step[1], -0.7, 1e-15);
  EXPECT_EQ(step[2], 99.0);  // untouched: the caller keeps it at u_p
  EXPECT_EQ(step[3], 99.0);
}

}  // namespace
}  // namespace ftalloc
