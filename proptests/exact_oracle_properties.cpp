// The exact allocators against an independent long-double oracle (oracle.h) that enumerates
// every working set of a small problem (n ≤ 7): every double allocator under test that claims
// WLS on any demand, MIN-NORM or SLS on attainable ones (under_test.h), to tolerances that
// scale with its declared looseness over double rounding.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <vector>

#include "counterexample.h"
#include "ftalloc/reference/all_allocators.h"
#include "generators.h"
#include "oracle.h"
#include "small_problems.h"
#include "under_test.h"

namespace ftalloc::proptest {
namespace {

FTALLOC_PROPERTY(ExactAllocators, WlsSolversMatchTheOracle) {
  oracle::OracleProblem p = GenerateSmallProblem(true);
  const bool attainable = Pick(0, 2) == 1;
  SetDemand(p, attainable);
  Keep(ToProblem(p));
  RC_CLASSIFY(!attainable, "random demand");
  const oracle::OracleAnswer best = oracle::SolveWls(p);
  RC_ASSERT(std::isfinite(static_cast<double>(best.objective)));
  const Problem problem = ToProblem(p);
  for (const RegisteredAllocator& entry : ClaimingAllocators({ProblemClass::kWls}, Precision::kDouble)) {
    Solution s;
    const Status status = entry.create()->allocate(problem, &s);
    RC_LOG() << entry.name << ": " << ToString(status) << ", " << s.iterations << " iterations\n";
    RC_ASSERT(status == Status::kExact || status == Status::kBestEffort);
    // Objective within 1e-10 of the problem's scale of the long-double optimum.
    RC_ASSERT(std::abs(WlsObjective(p, s.u) - static_cast<double>(best.objective)) <=
              1e-10 * LoosenessOverDouble(entry.traits) * WlsScale(p));
    RC_CLASSIFY(s.iterations > 1, "several working-set changes");
  }
}

// How far rounding alone may move the MIN-NORM objective at u: the optimum's sensitivity to
// the demand is its multiplier, ∂f*/∂τ = λ (for the active set at u), and a backward-stable
// solver returns the exact optimum of a demand perturbed by ~(m+1)ε(|τ| + |B||u|) per axis
// (Higham, Accuracy and Stability, §3.1), so f may differ from the oracle's f* by up to
// Σ_i |λ_i| · 2(m+1)ε(|τ_i| + (|B||u|)_i) (doubled: the rounding of u itself). λ is computed
// here, in long double, from u alone: W_F(u_F − u_p,F) = B_Fᵀλ over the free actuators F, i.e.
// Aᵀλ = z with A = B_F W_F^-1/2 and z = W_F^1/2(u_F − u_p,F), by A's SVD. Where A is
// rank-deficient to 1e-9 (λ is not determined; the families' exactly rank-deficient B) the
// floor is 0: the tolerance stays as tight as on well-conditioned B. It matters at cond 1e8,
// where λ ~ 1e7 and the floor passes 1e-8 of the scale.
double MinNormRoundingFloor(const oracle::OracleProblem& p, const Eigen::VectorXd& u) {
  const Eigen::Index m = p.B.rows();
  std::vector<Eigen::Index> free;
  for (Eigen::Index j = 0; j < u.size(); ++j) {
    if (u[j] != p.lower[j] && u[j] != p.upper[j]) free.push_back(j);
  }
  const auto k = static_cast<Eigen::Index>(free.size());
  if (k < m) return 0.0;
  oracle::LongMatrix A(m, k);
  oracle::LongVector z(k);
  for (Eigen::Index a = 0; a < k; ++a) {
    const Eigen::Index j = free[static_cast<std::size_t>(a)];
    const long double root = std::sqrt(oracle::EffortWeight(p)[j]);
    A.col(a) = p.B.col(j).cast<long double>() / root;
    z[a] = root * (static_cast<long double>(u[j]) - static_cast<long double>(p.preferred[j]));
  }
  const Eigen::JacobiSVD<oracle::LongMatrix> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const oracle::LongVector& sigma = svd.singularValues();
  if (!(sigma[m - 1] > 1e-9L * sigma[0])) return 0.0;
  oracle::LongVector lambda = oracle::LongVector::Zero(m);  // (Aᵀ)⁺z = U Σ⁻¹ Vᵀz
  for (Eigen::Index i = 0; i < m; ++i) lambda += svd.matrixU().col(i) * (svd.matrixV().col(i).dot(z) / sigma[i]);
  const Eigen::VectorXd terms = p.tau.cwiseAbs() + p.B.cwiseAbs() * u.cwiseAbs();
  return 2.0 * static_cast<double>(m + 1) * std::numeric_limits<double>::epsilon() *
         lambda.cwiseAbs().cast<double>().dot(terms);
}

void MinNormMatchesTheOracle(bool families) {
  oracle::OracleProblem p = GenerateSmallProblem(families);
  SetDemand(p, true);
  Keep(ToProblem(p));
  const auto best = oracle::SolveMinNorm(p);
  RC_PRE(best.has_value());  // the oracle's consistency test can reject a nearly singular τ
  const Problem problem = ToProblem(p);
  const Eigen::VectorXd reach = p.lower.cwiseAbs().cwiseMax(p.upper.cwiseAbs()) + p.preferred.cwiseAbs();
  const double scale = 0.5 * EffortWeightInDouble(p).cwiseProduct(reach.cwiseAbs2()).sum() + 1e-300;
  for (const RegisteredAllocator& entry :
       ClaimingAllocators({ProblemClass::kMinNorm, ProblemClass::kSls}, Precision::kDouble)) {
    Solution s;
    RC_ASSERT(entry.create()->allocate(problem, &s) == Status::kExact);
    RC_LOG() << entry.name << ": " << s.iterations << " iterations, " << s.message() << "\n";
    const double objective = 0.5 * EffortWeightInDouble(p).cwiseProduct((s.u - p.preferred).cwiseAbs2()).sum();
    RC_ASSERT(std::abs(objective - static_cast<double>(best->objective)) <=
              LoosenessOverDouble(entry.traits) * (1e-8 * scale + MinNormRoundingFloor(p, s.u)));
  }
}
FTALLOC_PROPERTY(ExactAllocators, MinNormSolversMatchTheOracleWhenAttainable) { MinNormMatchesTheOracle(false); }

// The oracle itself on a 2×3 B with σ = 1, 1e-8 whose optimum frees actuators 0 and 2 with 1 at
// its upper bound, a 2×2 free subproblem of condition 1e8. The objective, 0.0023925843896354942,
// was computed independently: every working set solved exactly at 60 digits (mpmath). The oracle
// is accurate to ε_long·cond ≈ 1e-11 relative (the rounding of its residual in long double).
TEST(Oracle, MinNormFindsTheOptimumWhoseFreeSubproblemHasCondition1e8) {
  oracle::OracleProblem p;
  p.B.resize(2, 3);
  p.B << 0.1923700178705822, -0.3847400514222038, -0.12234732958308435,  //
      -0.3847400497241248, 0.7694800916077299, 0.24469467251584628;
  p.tau = Eigen::Vector2d(-0.02575526907060846, 0.05151053601825301);
  p.lower = Eigen::Vector3d(0.0, 0.0, -0.081);
  p.upper = Eigen::Vector3d(0.17980000000000002, 0.1, 0.1);
  p.preferred = Eigen::Vector3d::Zero();
  p.actuator_weight = Eigen::Vector3d(0.608, 0.2, 3.2527999999999997).cwiseSqrt();  // W = 0.608, 0.2, 3.2528
  p.demand_weight = Eigen::Vector2d::Ones();
  const auto best = oracle::SolveMinNorm(p);
  ASSERT_TRUE(best.has_value());
  EXPECT_NEAR(static_cast<double>(best->objective), 0.0023925843896354942, 1e-10 * 0.0023925843896354942);
  EXPECT_EQ(best->u[1], p.upper[1]);
}
// Rank-deficient and ill-conditioned B (cond up to 1e8).
FTALLOC_PROPERTY(ExactAllocators, MinNormSolversMatchTheOracleWhenAttainableOnRankDeficientAndIllConditionedB) { MinNormMatchesTheOracle(true); }

}  // namespace
}  // namespace ftalloc::proptest
