// The T-S fuzzy PDC's LMI design: a certificate that holds when re-checked without the solver,
// and an honest "infeasible" when there is none.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "ftalloc/reference/lmi_design.h"
#include "ftalloc/reference/ts_fuzzy_controller.h"

namespace ftalloc::reference {
namespace {

TEST(TsFuzzy, RuleWeightsAreNormalisedAndPickTheVertexRules) {
  const TsFuzzyOptions options;
  for (double u : {0.2, 0.5, 0.7, 1.0, 1.4}) {
    for (double r : {-0.3, -0.1, -0.04, 0.0, 0.06, 0.1, 0.2}) {
      const auto h = RuleWeights(options, u, r);
      double sum = 0;
      for (double w : h) {
        EXPECT_GE(w, 0.0);
        sum += w;
      }
      EXPECT_NEAR(sum, 1.0, 1e-12);  // eq. 10
    }
  }
  EXPECT_NEAR(RuleWeights(options, 0.5, -0.1)[0], 1.0, 1e-12);
  EXPECT_NEAR(RuleWeights(options, 1.0, 0.0)[4], 1.0, 1e-12);
  const auto mid = RuleWeights(options, 0.75, 0.05);  // halfway on both premises
  EXPECT_NEAR(mid[1], 0.25, 1e-12);
  EXPECT_NEAR(mid[2], 0.25, 1e-12);
  EXPECT_NEAR(mid[4], 0.25, 1e-12);
  EXPECT_NEAR(mid[5], 0.25, 1e-12);
}

// The six REMUS 100 rules: CSDP finds P and K_i, and the certificate holds when recomputed
// from P and K alone with Eigen; every rule's closed loop decays at least at α.
TEST(PdcLmi, RemusDesignIsCertifiedIndependentlyOfTheSolver) {
  const AuvModel model;
  TsFuzzyDesign design;
  std::string error;
  ASSERT_TRUE(DesignTsFuzzy(model, TsFuzzyOptions{}, &design, &error)) << error;
  const PdcCertificate& c = design.certificate;
  ASSERT_TRUE(c.feasible) << c.message;
  ASSERT_EQ(c.gains.size(), 6u);
  ASSERT_EQ(c.lmi_max_eigenvalues.size(), 6u + 15u);  // Q_ii and Q_ij, i < j
  for (double e : c.lmi_max_eigenvalues) EXPECT_LT(e, 0.0);
  // Independent check: P ≻ 0 and (A_i − B_i K_i)ᵀ P + P (A_i − B_i K_i) + 2αP ≺ 0, by eigenvalues.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> p_eig(c.P);
  EXPECT_GT(p_eig.eigenvalues().minCoeff(), 0.0);
  for (int i = 0; i < 6; ++i) {
    const Eigen::MatrixXd G = design.models[i].A - design.models[i].B * c.gains[i];
    const Eigen::MatrixXd L = G.transpose() * c.P + c.P * G + 2 * c.decay_rate * c.P;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> l_eig(0.5 * (L + L.transpose()));
    EXPECT_LT(l_eig.eigenvalues().maxCoeff(), 0.0) << "rule " << i;
    Eigen::EigenSolver<Eigen::MatrixXd> closed(G);
    EXPECT_LT(closed.eigenvalues().real().maxCoeff(), -c.decay_rate + 1e-9) << "rule " << i;
  }
  // And the pairs of eq. 17 at a mixed operating point: any convex blend of rules is stable.
  const auto h = RuleWeights(design.options, 0.8, 0.03);
  Eigen::MatrixXd blend = Eigen::MatrixXd::Zero(5, 5);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) blend += h[i] * h[j] * (design.models[i].A - design.models[i].B * c.gains[j]);
  }
  const Eigen::MatrixXd L = blend.transpose() * c.P + c.P * blend + 2 * c.decay_rate * c.P;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> l_eig(0.5 * (L + L.transpose()));
  EXPECT_LT(l_eig.eigenvalues().maxCoeff(), 0.0);
}

TEST(PdcLmi, TamperedGainsFailTheCheck) {
  const AuvModel model;
  TsFuzzyDesign design;
  std::string error;
  ASSERT_TRUE(DesignTsFuzzy(model, TsFuzzyOptions{}, &design, &error)) << error;
  ASSERT_TRUE(design.certificate.feasible);
  PdcCertificate tampered = design.certificate;
  tampered.gains[3] = -tampered.gains[3];  // positive feedback
  EXPECT_FALSE(VerifyPdcCertificate(design.models, &tampered));
}

// An unstable mode no input reaches: no P exists, and the design says so.
TEST(PdcLmi, UncontrollableUnstableModelIsReportedInfeasible) {
  LocalModel m;
  m.A = (Eigen::MatrixXd(2, 2) << 0.5, 0.0, 0.0, -1.0).finished();
  m.B = (Eigen::MatrixXd(2, 1) << 0.0, 1.0).finished();
  PdcCertificate c;
  std::string error;
  ASSERT_TRUE(DesignPdcGains({m, m}, PdcLmiOptions{}, &c, &error)) << error;
  EXPECT_FALSE(c.feasible);
  EXPECT_FALSE(c.message.empty());
}

// The same unstable A with an input that reaches the unstable mode is certified.
TEST(PdcLmi, ControllableUnstableModelIsCertified) {
  LocalModel m;
  m.A = (Eigen::MatrixXd(2, 2) << 0.5, 0.0, 0.0, -1.0).finished();
  m.B = (Eigen::MatrixXd(2, 1) << 1.0, 1.0).finished();
  PdcCertificate c;
  std::string error;
  ASSERT_TRUE(DesignPdcGains({m}, PdcLmiOptions{}, &c, &error)) << error;
  EXPECT_TRUE(c.feasible) << c.message;
  Eigen::EigenSolver<Eigen::MatrixXd> closed(m.A - m.B * c.gains[0]);
  EXPECT_LT(closed.eigenvalues().real().maxCoeff(), -0.2 + 1e-9);
}

}  // namespace
}  // namespace ftalloc::reference
