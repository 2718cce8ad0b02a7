// Properties of the exact allocators: agreement with an independent oracle (oracle.h, n ≤ 7),
// their KKT conditions (reported multipliers on small problems; WLS stationarity from outside
// on every generated family), B u = τ for MIN-NORM, SLS and the paper's two-stage method
// whenever τ is attainable, warm starts against cold starts, and the paper's B(T + M) = τ.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "counterexample.h"
#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/all_allocators.h"
#include "float_tolerance.h"
#include "generators.h"
#include "oracle.h"
#include "small_problems.h"

namespace ftalloc::proptest {
namespace {

double WlsObjective(const oracle::OracleProblem& p, const Eigen::VectorXd& u) {
  return EffortWeightInDouble(p).cwiseProduct((u - p.preferred).cwiseAbs2()).sum() +
         p.gamma * p.demand_weight.cwiseProduct(p.B * u - p.tau).squaredNorm();
}

// The magnitude the objectives are compared against: the cost of the largest command plus
// the cost of ignoring the demand.
double WlsScale(const oracle::OracleProblem& p) {
  const Eigen::VectorXd reach = p.lower.cwiseAbs().cwiseMax(p.upper.cwiseAbs()) + p.preferred.cwiseAbs();
  return EffortWeightInDouble(p).cwiseProduct(reach.cwiseAbs2()).sum() +
         p.gamma * p.demand_weight.cwiseProduct(p.tau).squaredNorm() + 1e-300;
}

FTALLOC_PROPERTY(ExactAllocators, WlsSolversMatchTheOracle) {
  oracle::OracleProblem p = GenerateSmallProblem(true);
  const bool attainable = Pick(0, 2) == 1;
  SetDemand(p, attainable);
  Keep(ToProblem(p));
  RC_CLASSIFY(!attainable, "random demand");
  const oracle::OracleAnswer best = oracle::SolveWls(p);
  RC_ASSERT(std::isfinite(static_cast<double>(best.objective)));
  const Problem problem = ToProblem(p);
  for (const char* name : {"active-set-wls", "warm-active-set-wls"}) {
    auto allocator = reference::AllAllocators().Create(name);
    Solution s;
    const Status status = allocator->allocate(problem, &s);
    RC_ASSERT(status == Status::kExact || status == Status::kBestEffort);
    // Objective within 1e-10 of the problem's scale of the long-double optimum.
    RC_ASSERT(std::abs(WlsObjective(p, s.u) - static_cast<double>(best.objective)) <= 1e-10 * WlsScale(p));
    RC_CLASSIFY(s.iterations > 1, "several working-set changes");
  }
}

FTALLOC_PROPERTY(ExactAllocators, WlsReportsMultipliersThatSatisfyKkt) {
  oracle::OracleProblem p = GenerateSmallProblem(true);
  SetDemand(p, Pick(0, 2) == 1);
  Keep(ToProblem(p));
  auto allocator = reference::AllAllocators().Create("active-set-wls");
  Solution s;
  allocator->allocate(ToProblem(p), &s);
  // g = W(u − u_p) + γBᵀW_v²(Bu − τ) (half the WLS gradient), computed here from u alone.
  const Eigen::VectorXd g = EffortWeightInDouble(p).cwiseProduct(s.u - p.preferred) +
                            p.gamma * p.B.transpose() * p.demand_weight.cwiseAbs2().cwiseProduct(p.B * s.u - p.tau);
  // Scale-aware, per actuator: g_j / H_jj (H_jj = W_j + γ Σ_i w_v,i² b_ij², the curvature
  // along u_j) is the Newton correction to u_j, so |g_j| ≤ 1e-9 · H_jj · (ū_j − u̲_j) says u_j is
  // optimal to 1e-9 of its range. (The multipliers themselves are of size γ·|residual| and carry
  // the Schur complement's conditioning, up to γ|B|²; u does not.)
  const Eigen::VectorXd curvature = EffortWeightInDouble(p) +
                                    p.gamma * p.B.cwiseAbs2().transpose() * p.demand_weight.cwiseAbs2();
  bool saturated = false;
  for (int j = 0; j < s.u.size(); ++j) {
    const double tolerance = 1e-9 * curvature[j] * (p.upper[j] - p.lower[j]);
    const bool at_lower = s.u[j] == p.lower[j], at_upper = s.u[j] == p.upper[j];
    saturated = saturated || at_lower || at_upper;
    if (!at_lower && !at_upper) RC_ASSERT(std::abs(g[j]) <= tolerance);  // stationary inside
    if (at_lower && !at_upper) RC_ASSERT(g[j] >= -tolerance);             // μ̲ ≥ 0
    if (at_upper && !at_lower) RC_ASSERT(g[j] <= tolerance);              // μ̄ ≥ 0
    RC_ASSERT(std::abs(s.bound_multiplier[j] - g[j]) <= tolerance);      // reported g agrees
  }
  RC_CLASSIFY(saturated, "saturated");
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
// where λ ~ 1e7 and the floor passes 1e-8 of the scale (seed 20261215 × 20 000: a 3×3 B with
// σ = 1, 1e-4, 1e-8, whose demand is attainable only to rounding — B⁻¹τ leaves the box by
// 5.6e-10 — objective 1.69e-9 off the oracle's against 1.43e-9; this floor is 2.6e-8).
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
  for (const char* name : {"active-set-min-norm", "warm-active-set-min-norm", "active-set-sls"}) {
    auto allocator = reference::AllAllocators().Create(name);
    Solution s;
    RC_ASSERT(allocator->allocate(problem, &s) == Status::kExact);
    RC_LOG() << name << ": " << s.iterations << " iterations, " << s.message() << "\n";
    const double objective = 0.5 * EffortWeightInDouble(p).cwiseProduct((s.u - p.preferred).cwiseAbs2()).sum();
    RC_ASSERT(std::abs(objective - static_cast<double>(best->objective)) <= 1e-8 * scale + MinNormRoundingFloor(p, s.u));
  }
}
FTALLOC_PROPERTY(ExactAllocators, MinNormSolversMatchTheOracleWhenAttainable) { MinNormMatchesTheOracle(false); }

// The oracle itself on the case that made it change method (seed 7 × 20 000): a 2×3 B with
// σ = 1, 1e-8 whose optimum frees actuators 0 and 2 with 1 at its upper bound, a 2×2 free
// subproblem of condition 1e8. The KKT-matrix LU it used before rejected that working set and
// answered 0.01153 (the next feasible one). The optimum's objective, 0.0023925843896354942, was
// computed independently: every working set solved exactly at 60 digits (mpmath). The oracle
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
// Rank-deficient and ill-conditioned B (cond up to 1e8). Enabled 2026-12-13 once MIN-NORM's
// equality subproblem moved from the normal equations to a column-pivoted QR (FreeColumnQr) and
// the oracle refined its long-double solves; 7 seeds x 500 cases pass.
FTALLOC_PROPERTY(ExactAllocators, MinNormSolversMatchTheOracleWhenAttainableOnRankDeficientAndIllConditionedB) { MinNormMatchesTheOracle(true); }

// The float32 active sets ("-f32") against the long-double oracle. A backward-stable solve in
// float returns the exact answer of a problem perturbed by about n ε_f relative (n ≤ 7 here; 64
// leaves a margin of 9), which moves the optimum's objective by that times κ, the condition
// number of B W^-½ (the matrix the float solve factors; with weights and fault priorities it
// exceeds κ(B)): tolerance 64 κ ε_f of the objective's scale (the double properties above keep
// their 1e-10 and 1e-8). Restricted to κ ≤ 1e3, what float resolves: at the families' cond 1e8
// (or a rank-deficient B, whose dependent column float leaves at ~n ε_f‖A‖) κ ε_f exceeds 1 and
// the float answer is not expected to match; those stay double-only.
double FloatResolvableCondition(const oracle::OracleProblem& p) {
  const Eigen::VectorXd root_inverse = EffortWeightInDouble(p).cwiseSqrt().cwiseInverse();
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(p.B * root_inverse.asDiagonal()).singularValues();
  return sigma[0] / sigma[sigma.size() - 1];
}
constexpr double kFloatCondition = 1e3;
const double kFloatEpsilon = static_cast<double>(std::numeric_limits<float>::epsilon());

FTALLOC_PROPERTY(ExactAllocators, FloatWlsSolversMatchTheOracleWithinFloatTolerance) {
  oracle::OracleProblem p = GenerateSmallProblem(true);
  const double condition = FloatResolvableCondition(p);
  RC_PRE(condition <= kFloatCondition);
  SetDemand(p, Pick(0, 2) == 1);
  Keep(ToProblem(p));
  const oracle::OracleAnswer best = oracle::SolveWls(p);
  RC_ASSERT(std::isfinite(static_cast<double>(best.objective)));
  for (const char* name : {"active-set-wls-f32", "warm-active-set-wls-f32"}) {
    const RegisteredAllocator* entry = reference::AllAllocators().Find(name);
    RC_ASSERT(entry != nullptr && entry->traits.epsilon == kFloatEpsilon);
    Solution s;
    const Status status = entry->create()->allocate(ToProblem(p), &s);
    RC_LOG() << name << ": " << ToString(status) << ", " << s.iterations << " iterations, kappa " << condition << "\n";
    RC_ASSERT(status == Status::kExact || status == Status::kBestEffort);
    RC_ASSERT(std::abs(WlsObjective(p, s.u) - static_cast<double>(best.objective)) <=
              64.0 * condition * entry->traits.epsilon * WlsScale(p));
  }
}

FTALLOC_PROPERTY(ExactAllocators, FloatMinNormSolversMatchTheOracleWithinFloatTolerance) {
  oracle::OracleProblem p = GenerateSmallProblem(true);
  const double condition = FloatResolvableCondition(p);
  RC_PRE(condition <= kFloatCondition);
  SetDemand(p, true);
  Keep(ToProblem(p));
  const auto best = oracle::SolveMinNorm(p);
  RC_PRE(best.has_value());
  const Eigen::VectorXd reach = p.lower.cwiseAbs().cwiseMax(p.upper.cwiseAbs()) + p.preferred.cwiseAbs();
  const double scale = 0.5 * EffortWeightInDouble(p).cwiseProduct(reach.cwiseAbs2()).sum() + 1e-300;
  for (const char* name : {"active-set-min-norm-f32", "warm-active-set-min-norm-f32", "active-set-sls-f32"}) {
    const RegisteredAllocator* entry = reference::AllAllocators().Find(name);
    RC_ASSERT(entry != nullptr && entry->traits.epsilon == kFloatEpsilon);
    Solution s;
    const Status status = entry->create()->allocate(ToProblem(p), &s);
    RC_LOG() << name << ": " << ToString(status) << ", " << s.iterations << " iterations, kappa " << condition << ", "
             << s.message() << "\n";
    RC_ASSERT(status == Status::kExact);
    const double objective = 0.5 * EffortWeightInDouble(p).cwiseProduct((s.u - p.preferred).cwiseAbs2()).sum();
    RC_ASSERT(std::abs(objective - static_cast<double>(best->objective)) <= 64.0 * condition * entry->traits.epsilon * scale);
  }
}

// The paper's two-stage method in float meets every attainable demand to its declared float
// tolerance (1024 ε_f of the force scale), on the B float resolves (κ ≤ 1e3, as above). The
// miss is measured as `exact` is defined (DemandMet, and MeetEveryAttainableDemand below):
// ‖W_v(Bu − τ)‖∞ against the tolerance × the scale × the largest demand weight (the unweighted
// miss failed seed 4 by 0.07 % where the weighted one is within 86 % of it).
FTALLOC_PROPERTY(ExactAllocators, FloatPaperTwoStageMeetsEveryAttainableDemandWithinFloatTolerance) {
  oracle::OracleProblem p = GenerateSmallProblem(true);
  RC_PRE(FloatResolvableCondition(p) <= kFloatCondition);
  SetDemand(p, true);
  Keep(ToProblem(p));
  const RegisteredAllocator* entry = reference::AllAllocators().Find("pseudo-inverse-qp-f32");
  RC_ASSERT(entry != nullptr && entry->traits.epsilon == kFloatEpsilon);
  Solution s;
  RC_ASSERT(entry->create()->allocate(ToProblem(p), &s) == Status::kExact);
  double scale = p.tau.lpNorm<Eigen::Infinity>();
  for (int j = 0; j < s.u.size(); ++j) {
    scale += p.B.col(j).lpNorm<Eigen::Infinity>() * std::max(std::abs(p.lower[j]), std::abs(p.upper[j]));
  }
  RC_ASSERT(p.demand_weight.cwiseProduct(p.B * s.u - p.tau).lpNorm<Eigen::Infinity>() <=
            entry->traits.demand_tolerance * scale * p.demand_weight.maxCoeff());
  for (int j = 0; j < s.u.size(); ++j) RC_ASSERT(s.u[j] >= p.lower[j] && s.u[j] <= p.upper[j]);
}

void MinNormKkt(bool families) {
  oracle::OracleProblem p = GenerateSmallProblem(families);
  SetDemand(p, true);
  Keep(ToProblem(p));
  auto allocator = reference::AllAllocators().Create("active-set-min-norm");
  Solution s;
  RC_ASSERT(allocator->allocate(ToProblem(p), &s) == Status::kExact);
  // λ is unique only when the free actuators' columns span all m axes (LICQ); on a degenerate
  // face the reported λ is the SLS penalty stage's (see SlsSolver) and only approximate.
  std::vector<int> free;
  for (int j = 0; j < s.u.size(); ++j) {
    if (s.u[j] != p.lower[j] && s.u[j] != p.upper[j]) free.push_back(j);
  }
  RC_PRE(free.size() >= static_cast<std::size_t>(p.B.rows()));
  // ... and where λ is well determined: the matrix the equality subproblem factors,
  // B_F W_F^-1/2 (FreeColumnQr's A = diag(√d_F)B_Fᵀ, d = 1/w), with condition κ ≤ 1e6; beyond,
  // λ's own rounding (ε·κ relative) is larger than any tolerance below (not a KKT defect).
  Eigen::MatrixXd free_columns(p.B.rows(), static_cast<Eigen::Index>(free.size()));
  for (std::size_t a = 0; a < free.size(); ++a) {
    free_columns.col(static_cast<Eigen::Index>(a)) = p.B.col(free[a]) / std::sqrt(EffortWeightInDouble(p)[free[a]]);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(free_columns);
  RC_PRE(svd.singularValues().minCoeff() > 1e-6 * svd.singularValues().maxCoeff());
  RC_PRE(!s.diagnostics.penalty_stage);
  // KKT of MIN-NORM (DESIGN.md): g = W(u − u_p) − Bᵀλ = μ̲ − μ̄ with the reported λ,
  // evaluated in long double so that the check adds no rounding of its own.
  const oracle::LongVector lambda = s.demand_multiplier.cast<long double>();
  const oracle::LongVector effort =
      oracle::EffortWeight(p).cwiseProduct(s.u.cast<long double>() - p.preferred.cast<long double>());
  const Eigen::VectorXd g = (effort - p.B.cast<long double>().transpose() * lambda).cast<double>();
  // Per actuator, as for WLS: g_j / W_j is the first-order correction to u_j: optimal to 1e-9
  // of its range, plus the floor that λ's representation in double sets. g_j is a difference of
  // terms of size w_j|u_j − u_p,j| + Σ_i |b_ij||λ_i|, and λ ~ 1/σ_min: even the exact (u, λ)
  // rounded to double leave g_j at up to ε of those terms, and forming Bᵀλ in double, as the
  // solver must, adds (m+1)ε of them (Higham, Accuracy and Stability, §3.1). At κ = 1e6 with
  // u_p four ranges outside the box that is 2.3e-10 against 1e-9·w·range = 1.2e-10 (seed
  // 20261215 × 20 000: a (u, λ) whose exact g is 1.29e-10, where the exact (u, λ) rounded give
  // 1.5e-11 and the exact λ for the solver's u, rounded, 6.2e-11). The floor is counted twice,
  // once for the representation and once for the solver's own Bᵀλ.
  // Answers of SLS's penalty stage (the exact stage stalled; said in the message) are excluded:
  // their multipliers are approximate (SlsSolver).
  const double epsilon = std::numeric_limits<double>::epsilon();
  const Eigen::VectorXd terms = effort.cwiseAbs().cast<double>() + p.B.cwiseAbs().transpose() * s.demand_multiplier.cwiseAbs();
  for (int j = 0; j < s.u.size(); ++j) {
    const double tolerance = 1e-9 * EffortWeightInDouble(p)[j] * (p.upper[j] - p.lower[j]) +
                             2.0 * (p.B.rows() + 1) * epsilon * terms[j];
    const bool at_lower = s.u[j] == p.lower[j], at_upper = s.u[j] == p.upper[j];
    if (!at_lower && !at_upper) RC_ASSERT(std::abs(g[j]) <= tolerance);
    if (at_lower && !at_upper) RC_ASSERT(g[j] >= -tolerance);
    if (at_upper && !at_lower) RC_ASSERT(g[j] <= tolerance);
    RC_ASSERT(std::abs(s.bound_multiplier[j] - (at_lower || at_upper ? g[j] : 0.0)) <= tolerance);
  }
}
FTALLOC_PROPERTY(ExactAllocators, MinNormReportsMultipliersThatSatisfyKkt) { MinNormKkt(false); }
// Rank-deficient and ill-conditioned B. Enabled 2026-12-13 (8 seeds × 500 cases pass) once the
// precondition on conditioning was taken on the weighted B_F W_F^-1/2 the subproblem factors:
// on B_F alone it let through a weighted κ near 1e7, where seed 3 found |g| = 2.28e-11 against
// 2e-11 — λ's own rounding (ε·κ), which no backward-stable method avoids in double.
FTALLOC_PROPERTY(ExactAllocators, MinNormReportsMultipliersThatSatisfyKktOnRankDeficientAndIllConditionedB) { MinNormKkt(true); }

void PaperTwoStageMeetsTheDemand(bool families) {
  oracle::OracleProblem p = GenerateSmallProblem(families);
  SetDemand(p, true);  // attainable ⇔ the correction problem of eqs. 39–42 is feasible
  Keep(ToProblem(p));
  auto allocator = reference::AllAllocators().Create("pseudo-inverse-qp");
  Solution s;
  RC_ASSERT(allocator->allocate(ToProblem(p), &s) == Status::kExact);
  // The allocators' force scale: ‖τ‖∞ + Σ_j ‖b_j‖∞ max(|u̲_j|, |ū_j|), what the box can reach.
  double scale = p.tau.lpNorm<Eigen::Infinity>();
  for (int j = 0; j < s.u.size(); ++j) {
    scale += p.B.col(j).lpNorm<Eigen::Infinity>() * std::max(std::abs(p.lower[j]), std::abs(p.upper[j]));
  }
  RC_ASSERT((p.B * s.u - p.tau).lpNorm<Eigen::Infinity>() <= 1e-9 * scale);  // B(T + M) = τ
  for (int j = 0; j < s.u.size(); ++j) RC_ASSERT(s.u[j] >= p.lower[j] && s.u[j] <= p.upper[j]);
  RC_CLASSIFY(s.iterations > 0, "correction needed");
}
FTALLOC_PROPERTY(ExactAllocators, PaperTwoStageMeetsEveryAttainableDemand) { PaperTwoStageMeetsTheDemand(false); }
// Rank-deficient and ill-conditioned B (cond up to 1e8). Enabled 2026-12-13 once MIN-NORM's
// equality subproblem moved from the normal equations to a column-pivoted QR (FreeColumnQr) and
// the oracle refined its long-double solves; 7 seeds x 500 cases pass.
FTALLOC_PROPERTY(ExactAllocators, PaperTwoStageMeetsEveryAttainableDemandOnRankDeficientAndIllConditionedB) { PaperTwoStageMeetsTheDemand(true); }

// DESIGN.md's warm-start family: fixed B, u*_j(k) = 1.3 sin(0.01k + φ_j), τ(k) = B u*(k).
FTALLOC_PROPERTY(ExactAllocators, WarmStartEqualsColdStartAlongATrajectory) {
  oracle::OracleProblem p = GenerateSmallProblem(true);
  const int n = static_cast<int>(p.B.cols());
  Eigen::VectorXd phase(n);
  for (int j = 0; j < n; ++j) phase[j] = Number(0.0, 6.283);
  const double step = *rc::gen::element(0.01, 0.1);
  for (const auto& [warm_name, cold_name] : {std::pair{"warm-active-set-wls", "active-set-wls"},
                                             std::pair{"warm-active-set-min-norm", "active-set-min-norm"}}) {
    auto warm = reference::AllAllocators().Create(warm_name);
    auto cold = reference::AllAllocators().Create(cold_name);
    Solution w, c;
    int warm_iterations = 0;
    const int steps = 60;
    for (int k = 0; k < steps; ++k) {
      Eigen::VectorXd u_star(n);
      for (int j = 0; j < n; ++j) u_star[j] = 1.3 * std::sin(step * k + phase[j]);
      p.tau = p.B * u_star;  // often outside the box: saturation comes and goes
      Problem problem = ToProblem(p);
      Keep(problem);
      const Status warm_status = warm->allocate(problem, &w);
      const Status cold_status = cold->allocate(problem, &c);
      RC_LOG() << warm_name << " step " << k << ": warm " << ToString(warm_status) << " (" << w.iterations
               << " it, " << w.message() << "), cold " << ToString(cold_status) << " (" << c.iterations << " it)\n";
      RC_ASSERT(warm_status == cold_status);
      const double width = (p.upper - p.lower).maxCoeff();
      RC_ASSERT((w.u - c.u).lpNorm<Eigen::Infinity>() <= 1e-7 * width);
      if (k > 0) warm_iterations += w.iterations;
    }
    // Re-solving the last problem from its own solution changes nothing.
    warm->allocate(ToProblem(p), &w);
    RC_LOG() << warm_name << " re-solved: " << w.iterations << " it, " << w.message() << "\n";
    RC_ASSERT(w.iterations == 0);
    RC_CLASSIFY(warm_iterations <= steps, std::string(warm_name) + ": ≤ 1 iteration per cycle on average");
  }
}

// The same trajectory for the float32 twins (warm-active-set-wls-f32 / active-set-wls-f32,
// warm-active-set-min-norm-f32 / active-set-min-norm-f32), on the B float resolves
// (FloatResolvable, float_tolerance.h: κ(B W^-1/2) ≤ 1e3, full row rank, command units within
// 1e3; an exactly rank-deficient B is rounded to full rank in float, which changes the faces of
// the attainable set: those cases say so and compare nothing). Warm and cold run the same
// float solver from different working sets, so each answer carries float's rounding on its own:
//  - status: the same, unless both demand misses lie within δ = 1024 ε_f of the exactness
//    threshold (the float demand tolerance: how far apart two float answers' B u can be);
//  - τ achieved: ‖W_v(B w − B c)‖∞ ≤ (tol_w + tol_c)·force_scale·max W_v, each answer within
//    its declared tolerance (1024 ε_f) of the one exact τ (τ itself, or SLS's unique τ*);
//  - MIN-NORM commands, where warm and cold hold the same working set (the same free set F; on
//    a nearly degenerate face which bound holds is decided by multipliers of rounding size,
//    which float does not resolve): both solve B_F u_F = τ* − B_held u_held with the least
//    D⁻¹-norm, u_F = P r with P = D_F B_Fᵀ(B_F D_F B_Fᵀ)⁺ = D_F^{1/2} A_F⁺ (A_F = B_F D_F^{1/2}).
//    Their τ* agree to the declared tolerances (above; τ itself when attainable, stage 1's τ*
//    of an unattainable one, which float resolves only to them), so the commands differ by at
//    most ‖P‖∞ (tol_w + tol_c) force_scale, plus each solve's own rounding, 1024 ε_f κ(A_F) of
//    the command unit s_u (the QR's γ_mn through κ of the factored matrix). κ of the whole
//    B W^-1/2 does not bound this: two nearly parallel free columns make ‖P‖ large on a B that
//    is well conditioned (seed 2, 3: an SLS answer trades u_2 against a column 0.16 × it);
//  - WLS commands: the objective is μ-strongly convex with Hessian H = W + γ BᵀW_v²B, and a
//    float answer's KKT residual is at most 1024 ε_f ‖H‖ s_u (s_u = the boundary's command unit,
//    max |u̲|, |ū|, |u_p|), so each lies within 1024 ε_f κ(H) s_u of the optimum and
//    |w − c|∞ ≤ 2·1024 ε_f κ(H) s_u. With γ = 1e6 κ(H) ≈ γ‖B‖²/w_u² puts that beyond the box
//    (the split among actuators is set by the effort term, 1/γ below the demand term: not
//    resolved in float); the commands are compared only where the bound is below the range.
//  - re-solving the last problem from its own answer takes 0 working-set changes.
FTALLOC_PROPERTY(ExactAllocators, FloatWarmStartEqualsFloatColdStartAlongATrajectory) {
  oracle::OracleProblem p = GenerateSmallProblem(true);
  const int n = static_cast<int>(p.B.cols());
  Eigen::VectorXd phase(n);
  for (int j = 0; j < n; ++j) phase[j] = Number(0.0, 6.283);
  const double step = *rc::gen::element(0.01, 0.1);
  p.tau = Eigen::VectorXd::Zero(p.B.rows());  // set along the trajectory; B, box and weights decide
  const Problem first = ToProblem(p);
  EffectiveProblemBuilder healthy;
  healthy.Build(first);
  const bool resolvable = reference::FloatResolvable(healthy.effective());
  RC_CLASSIFY(!resolvable, "beyond float32: not compared");
  if (!resolvable) return;
  const double epsilon = reference::kFloatEpsilon;
  // κ(H) of WLS's Hessian, H = W + γ BᵀW_v²B (n×n).
  const Eigen::MatrixXd hessian = Eigen::MatrixXd(EffortWeightInDouble(p).asDiagonal()) +
                                  p.gamma * p.B.transpose() * p.demand_weight.cwiseAbs2().asDiagonal() * p.B;
  const Eigen::VectorXd curvature = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(hessian).eigenvalues();
  const double hessian_condition = curvature[n - 1] / curvature[0];
  const double command_unit = std::max({p.lower.cwiseAbs().maxCoeff(), p.upper.cwiseAbs().maxCoeff(),
                                        p.preferred.cwiseAbs().maxCoeff()});
  const Eigen::VectorXd range = p.upper - p.lower;
  for (const auto& [warm_name, cold_name] : {std::pair{"warm-active-set-wls-f32", "active-set-wls-f32"},
                                             std::pair{"warm-active-set-min-norm-f32", "active-set-min-norm-f32"}}) {
    auto warm = reference::AllAllocators().Create(warm_name);
    auto cold = reference::AllAllocators().Create(cold_name);
    RC_ASSERT(warm != nullptr && cold != nullptr);
    const bool wls = std::string_view(warm_name).find("wls") != std::string_view::npos;
    const double tolerance = warm->traits().demand_tolerance + cold->traits().demand_tolerance;
    const double wls_bound = 2.0 * 1024.0 * epsilon * hessian_condition * command_unit;
    const bool commands_resolved = !wls || wls_bound < range.minCoeff();
    RC_CLASSIFY(commands_resolved, std::string(warm_name) + ": commands compared");
    Solution w, c;
    const int steps = 60;
    int steps_on_different_working_sets = 0;
    for (int k = 0; k < steps; ++k) {
      Eigen::VectorXd u_star(n);
      for (int j = 0; j < n; ++j) u_star[j] = 1.3 * std::sin(step * k + phase[j]);
      p.tau = p.B * u_star;  // often outside the box: saturation comes and goes
      Problem problem = ToProblem(p);
      Keep(problem);
      EffectiveProblemBuilder builder;
      builder.Build(problem);
      const double force_scale = builder.effective().force_scale * p.demand_weight.maxCoeff();
      const Status warm_status = warm->allocate(problem, &w);
      const Status cold_status = cold->allocate(problem, &c);
      const double warm_miss = p.demand_weight.cwiseProduct(p.B * w.u - p.tau).lpNorm<Eigen::Infinity>() / force_scale;
      const double cold_miss = p.demand_weight.cwiseProduct(p.B * c.u - p.tau).lpNorm<Eigen::Infinity>() / force_scale;
      RC_LOG() << warm_name << " step " << k << ": warm " << ToString(warm_status) << " (" << w.iterations
               << " it, miss " << warm_miss << ", " << w.message() << "), cold " << ToString(cold_status) << " ("
               << c.iterations << " it, miss " << cold_miss << ")\n";
      RC_ASSERT(warm_status == Status::kExact || warm_status == Status::kBestEffort);
      RC_ASSERT(cold_status == Status::kExact || cold_status == Status::kBestEffort);
      const double threshold = cold->traits().demand_tolerance, gap = 1024.0 * epsilon;
      const bool near_threshold = std::abs(warm_miss - threshold) <= gap && std::abs(cold_miss - threshold) <= gap;
      if (!near_threshold) RC_ASSERT(warm_status == cold_status);
      RC_ASSERT(p.demand_weight.cwiseProduct(p.B * (w.u - c.u)).lpNorm<Eigen::Infinity>() <= tolerance * force_scale);
      if (!wls) {
        std::vector<int> free;  // the cold answer's free set: strictly inside the box
        bool same_working_set = true;
        for (int j = 0; j < n; ++j) {
          const bool warm_free = w.u[j] > p.lower[j] && w.u[j] < p.upper[j];
          const bool cold_free = c.u[j] > p.lower[j] && c.u[j] < p.upper[j];
          same_working_set = same_working_set && warm_free == cold_free &&
                             (cold_free || (w.u[j] == p.lower[j]) == (c.u[j] == p.lower[j]));
          if (cold_free) free.push_back(j);
        }
        steps_on_different_working_sets += same_working_set ? 0 : 1;
        if (same_working_set && !free.empty()) {
          Eigen::MatrixXd A(p.B.rows(), free.size());
          Eigen::VectorXd root(free.size());
          for (std::size_t k = 0; k < free.size(); ++k) {
            root[k] = std::sqrt(1.0 / EffortWeightInDouble(p)[free[k]]);  // D = W⁻¹
            A.col(k) = p.B.col(free[k]) * root[k];
          }
          const Eigen::MatrixXd P = root.asDiagonal() * Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(A).pseudoInverse();
          const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues();
          const double free_condition = sigma[sigma.size() - 1] > 0.0 ? sigma[0] / sigma[sigma.size() - 1] : 1e300;
          const double bound = P.cwiseAbs().rowwise().sum().maxCoeff() * tolerance * force_scale +
                               2.0 * 1024.0 * epsilon * free_condition * command_unit;
          for (int j : free) RC_ASSERT(std::abs(w.u[j] - c.u[j]) <= bound);
        }
      } else if (commands_resolved) {
        RC_ASSERT((w.u - c.u).lpNorm<Eigen::Infinity>() <= wls_bound);
      }
    }
    RC_CLASSIFY(steps_on_different_working_sets > 0, std::string(warm_name) + ": some steps on different working sets");
    // Re-solving the last problem from its own solution changes nothing.
    warm->allocate(ToProblem(p), &w);
    RC_LOG() << warm_name << " re-solved: " << w.iterations << " it, " << w.message() << "\n";
    RC_ASSERT(w.iterations == 0);
  }
}


// On every generated family, faults included: MIN-NORM (cold and warm), SLS and the paper's
// two-stage method meet an attainable demand — inside the box or on the boundary of the
// attainable set — exactly (the two-stage method's correction problem, eqs. 39–42, is
// feasible exactly when τ is attainable). Exact means ‖W_v(B_model u − τ)‖∞ within the
// allocator's declared tolerance of the force scale.
void MeetEveryAttainableDemand(std::initializer_list<const char*> names) {
  GeneratedProblem g = GenerateProblem();
  RC_PRE(g.demand != DemandKind::kUnattainable && !AllFailed(g.problem));
  const Problem& p = g.problem;
  Keep(p);
  RC_LOG() << g.origin << ", " << ToString(g.demand) << " demand\n";
  RC_TAG(ToString(g.family), ToString(g.demand));
  EffectiveProblemBuilder builder;
  builder.Build(p);
  const Eigen::VectorXd weight = p.demand_weight.size() == 0 ? Eigen::VectorXd::Ones(p.axes()) : p.demand_weight;
  for (const char* name : names) {
    const RegisteredAllocator* entry = reference::AllAllocators().Find(name);
    RC_ASSERT(entry != nullptr);
    Solution s;
    const Status status = entry->create()->allocate(p, &s);
    const double miss = weight.cwiseProduct(test::ModelB(p) * s.u - p.tau).lpNorm<Eigen::Infinity>();
    RC_LOG() << name << ": " << ToString(status) << ", miss " << miss << ", force scale "
             << builder.effective().force_scale << ", " << s.message() << "\n";
    RC_ASSERT(status == Status::kExact);
    RC_ASSERT(miss <= entry->traits.demand_tolerance * builder.effective().force_scale * weight.maxCoeff());
  }
}
// Enabled 2026-12-13: the correction QP's SLS no longer declares an attainable correction
// infeasible on ill-conditioned B (data/regressions/pinv_qp_correction_declared_infeasible_cond_1e5.json).
FTALLOC_PROPERTY(ExactAllocators, PaperTwoStageMeetsEveryAttainableDemandOnEveryFamily) {
  MeetEveryAttainableDemand({"pseudo-inverse-qp"});
}
// Enabled 2026-12-13 (late): 11 seeds × 500 cases pass (1–10 and 20261213). Seed 4 had failed
// where stage 2 cycles beside inverse weights 0 and 1e-301 on a cond-1e4 B
// (data/regressions/sls_stage_two_cycles_beside_tiny_inverse_weights.json): it still does, and
// the penalty stage still answers there (the file's open_exactness_defect), but after that
// session's changes (the box active set's cycle watch, stage 2's 2n + 4 cap) its answer meets
// the demand: exact instead of best-effort.
FTALLOC_PROPERTY(ExactAllocators, MinNormAndSlsMeetEveryAttainableDemandOnEveryFamily) {
  MeetEveryAttainableDemand({"active-set-min-norm", "warm-active-set-min-norm", "active-set-sls"});
}

// WLS stationarity from outside, in long double, on every generated family with faults: the
// objective is (u − u_p)ᵀW(u − u_p) + γ‖W_v(B u − τ)‖² over the fault-adjusted box, with B the
// model B with removed columns dropped, τ less the stuck actuators' force, and
// W_j = w_u,j² exp(1/f_j − 1) (eq. 32) — about 1e300 for f = 0.0014, representable in long
// double, so a weight-immobile actuator must sit at u_p. g = W(u − u_p) + γBᵀW_v²(Bu − τ)
// (half the gradient); per actuator |g_j| ≤ 1e-9 H_jj (ū_j − u̲_j) inside, the right sign at a
// bound, with H_jj = W_j + γ Σ_i w_v,i² b_ij² the curvature along u_j (the WLS KKT property's
// tolerance on small problems, DESIGN.md).
void WlsIsStationary(bool weight_immobile_actuators) {
  GeneratedProblem g = GenerateProblem();
  RC_PRE(!AllFailed(g.problem));
  if (!weight_immobile_actuators) {
    for (int j = 0; j < g.problem.actuators(); ++j) RC_PRE(Mobile(g.problem, j) || test::IsRemoved(g.problem, j));
  }
  const Problem& p = g.problem;
  Keep(p);
  RC_LOG() << g.origin << ", " << ToString(g.demand) << " demand\n";
  const int m = p.axes(), n = p.actuators();
  using Long = long double;
  const Eigen::Matrix<Long, Eigen::Dynamic, Eigen::Dynamic> B = test::FreeB(p).cast<Long>();
  const Eigen::Matrix<Long, Eigen::Dynamic, 1> tau = test::FreeDemand(p).cast<Long>();
  Eigen::VectorXd lower, upper;
  test::AdjustedBounds(p, &lower, &upper);
  Eigen::Matrix<Long, Eigen::Dynamic, 1> demand_weight2(m), weight2(n), preferred(n);
  for (int i = 0; i < m; ++i) demand_weight2[i] = p.demand_weight.size() == 0 ? 1.0L : Long(p.demand_weight[i]) * p.demand_weight[i];
  for (int j = 0; j < n; ++j) {
    const Long user = p.actuator_weight.size() == 0 ? 1.0L : Long(p.actuator_weight[j]);
    const Long f = test::HealthOf(p, j).effectiveness;
    weight2[j] = test::IsRemoved(p, j) ? 0.0L : user * user * std::exp(1.0L / f - 1.0L);
    preferred[j] = p.preferred.size() == 0 ? 0.0L : Long(p.preferred[j]);
  }
  for (const char* name : {"active-set-wls", "warm-active-set-wls"}) {
    Solution s;
    const Status status = reference::AllAllocators().Create(name)->allocate(p, &s);
    RC_LOG() << name << ": " << ToString(status) << ", " << s.iterations << " iterations, " << s.message() << "\n";
    RC_ASSERT(status == Status::kExact || status == Status::kBestEffort);
    const Eigen::Matrix<Long, Eigen::Dynamic, 1> u = s.u.cast<Long>();
    const Eigen::Matrix<Long, Eigen::Dynamic, 1> residual = demand_weight2.cwiseProduct(B * u - tau);
    for (int j = 0; j < n; ++j) {
      if (test::IsRemoved(p, j) || lower[j] == upper[j]) continue;
      const Long pull = Long(p.gamma) * B.col(j).dot(residual);
      const Long curvature = weight2[j] + Long(p.gamma) * B.col(j).cwiseAbs2().dot(demand_weight2);
      const Long tolerance = 1e-9L * curvature * (Long(upper[j]) - Long(lower[j]));
      if (std::isinf(weight2[j])) {  // infinite weight (f ≲ 8.8e-5): held at u_p
        RC_ASSERT(s.u[j] == std::clamp(static_cast<double>(preferred[j]), lower[j], upper[j]));
        continue;
      }
      const Long gradient = weight2[j] * (u[j] - preferred[j]) + pull;
      const bool at_lower = s.u[j] == lower[j], at_upper = s.u[j] == upper[j];
      RC_LOG() << "  u[" << j << "] = " << s.u[j] << ", g = " << static_cast<double>(gradient)
               << ", tolerance " << static_cast<double>(tolerance) << "\n";
      if (!at_lower && !at_upper) RC_ASSERT(std::abs(gradient) <= tolerance);
      if (at_lower) RC_ASSERT(gradient >= -tolerance);
      if (at_upper) RC_ASSERT(gradient <= tolerance);
    }
  }
}
FTALLOC_PROPERTY(ExactAllocators, WlsIsStationaryOnEveryFamily) { WlsIsStationary(false); }
// With actuators of f ≤ 0.0043 (weight-immobile: ω² underflows) sitting free. Enabled 2026-12-13:
// the Schur complement (γ = 1e8) lost the digits (data/regressions/
// wls_inaccurate_beside_weight_immobile_actuator.json) until S λ = r was refined; 7 seeds × 500.
FTALLOC_PROPERTY(ExactAllocators, WlsIsStationaryOnEveryFamilyWithWeightImmobileActuators) { WlsIsStationary(true); }

// Warm = cold along a sequence of generated demands (attainable, boundary, unattainable, in
// random order) with B, bounds and faults fixed: the same status and, since the solutions are
// compared where they are unique, the same objective — WLS's (strictly convex), and for
// MIN-NORM the demand miss ‖W_v(Bu − τ)‖ and the effort ½Σ W_j (u_j − u_p,j)² with
// W_j = w_u,j² exp(1/f_j − 1) — to 1e-9 of their scale. (Commands themselves are compared on
// the well-conditioned trajectory above; here ill-conditioning can make them differ.)
// Enabled 2026-12-13 (7 seeds × 500 cases: 1..6, 20261213). Seed 3 failed: on a cond-1e6 2×21
// B, a boundary demand (a vertex of the attainable set) after an unattainable one, warm and cold
// MIN-NORM efforts differed by 8.3e-9 of the scale (limit 4.3e-9). The cause was not stage 1
// but warm stage 2's start: the previous answer was taken as a feasible start when it met the
// new τ* to the 1e-9 an answer is accepted at (it missed by 8.4e-10), and from there, with no
// free column to correct along, stage 2 stopped 8.4e-10 off τ; cold met τ exactly. A previous
// answer now starts stage 2 only if it meets τ* to rounding (or τ* is unchanged), and a failed
// warm attempt is retried from stage 1's point (data/regressions/
// warm_min_norm_stage_two_previous_start_off_vertex_demand.json). For unattainable demands
// stage 1's τ* is also made exact (closest_attainable_polish.h: least squares on range(W_v B_F),
// then the exact first stage's active set, residuals in long double), so that point no longer
// depends on the start; that fixed the nearly-rank-1 trajectories of the test above too.
FTALLOC_PROPERTY(ExactAllocators, WarmStartEqualsColdStartOnGeneratedSequences) {
  GeneratedProblem g = GenerateProblem();
  RC_PRE(!AllFailed(g.problem));
  Problem p = g.problem;
  RC_LOG() << g.origin << "\n";
  const int steps = Pick(2, 9);
  for (const auto& [warm_name, cold_name] : {std::pair{"warm-active-set-wls", "active-set-wls"},
                                             std::pair{"warm-active-set-min-norm", "active-set-min-norm"}}) {
    auto warm = reference::AllAllocators().Create(warm_name);
    auto cold = reference::AllAllocators().Create(cold_name);
    const bool wls = std::string_view(warm_name).find("wls") != std::string_view::npos;
    for (int k = 0; k < steps; ++k) {
      const DemandKind kind = *rc::gen::element(DemandKind::kAttainable, DemandKind::kBoundary, DemandKind::kUnattainable);
      GenerateDemand(p, kind);
      Keep(p);
      Solution w, c;
      const Status warm_status = warm->allocate(p, &w);
      const Status cold_status = cold->allocate(p, &c);
      RC_LOG() << warm_name << " step " << k << " (" << ToString(kind) << "): warm " << ToString(warm_status) << " ("
               << w.message() << "), cold " << ToString(cold_status) << " (" << c.message() << ")\n";
      RC_ASSERT(warm_status == cold_status);
      const Eigen::MatrixXd model = test::ModelB(p);
      const Eigen::VectorXd weight_v = p.demand_weight.size() == 0 ? Eigen::VectorXd::Ones(p.axes()) : p.demand_weight;
      auto miss = [&](const Eigen::VectorXd& u) { return weight_v.cwiseProduct(model * u - p.tau).squaredNorm(); };
      auto effort = [&](const Eigen::VectorXd& u, bool squared) {
        long double sum = 0.0L;
        for (int j = 0; j < p.actuators(); ++j) {
          if (!Mobile(p, j)) continue;
          const long double user = p.actuator_weight.size() == 0 ? 1.0L : p.actuator_weight[j];
          const long double w = user * user * std::exp(1.0L / test::HealthOf(p, j).effectiveness - 1.0L);
          const long double offset = u[j] - (p.preferred.size() == 0 ? 0.0 : p.preferred[j]);
          sum += (squared ? w : 0.5L * w) * offset * offset;
        }
        return static_cast<double>(sum);
      };
      // Scales: the largest miss (‖W_v‖ times the force the box can reach plus ‖τ‖, squared)
      // and the largest effort (every mobile actuator at its farthest bound).
      Eigen::VectorXd lower, upper;
      test::AdjustedBounds(p, &lower, &upper);
      double reach = p.tau.lpNorm<Eigen::Infinity>();
      Eigen::VectorXd far(p.actuators());
      for (int j = 0; j < p.actuators(); ++j) {
        reach += model.col(j).lpNorm<Eigen::Infinity>() * std::max(std::abs(lower[j]), std::abs(upper[j]));
        const double pref = p.preferred.size() == 0 ? 0.0 : p.preferred[j];
        far[j] = std::abs(lower[j] - pref) > std::abs(upper[j] - pref) ? lower[j] : upper[j];
      }
      const double miss_scale = weight_v.squaredNorm() * reach * reach * p.axes() + 1e-300;
      if (wls) {
        const double scale = effort(far, true) + p.gamma * miss_scale;
        RC_ASSERT(std::abs(effort(w.u, true) + p.gamma * miss(w.u) - effort(c.u, true) - p.gamma * miss(c.u)) <= 1e-9 * scale);
      } else {
        RC_ASSERT(std::abs(miss(w.u) - miss(c.u)) <= 1e-9 * miss_scale);
        if (warm_status == Status::kExact) {
          // Each exact answer meets τ to rounding, not to the same bits: their τ_achieved differ
          // by Δτ = B(w − c), which moves the least effort by λᵀΔτ (∂effort*/∂τ = λ, the reported
          // multiplier) — above the fixed 1e-9 of the scale at cond 1e7–1e8.
          const Eigen::VectorXd apart = (model * (w.u - c.u)).cwiseAbs();
          double demand_floor = 0.0;
          for (const Solution* s : {&w, &c}) {
            if (s->demand_multiplier.size() == p.axes()) {
              demand_floor = std::max(demand_floor, s->demand_multiplier.cwiseAbs().dot(apart));
            }
          }
          RC_LOG() << "effort " << effort(w.u, false) << " / " << effort(c.u, false) << ", λᵀΔτ floor " << demand_floor
                   << "\n";
          RC_ASSERT(std::abs(effort(w.u, false) - effort(c.u, false)) <=
                    1e-9 * (effort(far, false) + 1e-300) + demand_floor);
        }
      }
    }
  }
}

// SLS beyond the attainable set, certified without an oracle: u is SLS-optimal iff (1) Bu is
// the closest attainable τ* — the gradient h = BᵀW_v²(Bu − τ) of the first stage is 0 where u_j
// is inside, ≥ 0 at u̲, ≤ 0 at ū (the first stage is convex, so this is sufficient) — and (2) u
// is MIN-NORM for τ*: W(u − u_p) − Bᵀλ = g with the reported λ, g ≥ 0 at u̲, ≤ 0 at ū, 0 inside.
// Half of the cases get twin actuators (a duplicated column, as the vehicles' paired fins and
// thrusters), whose faces are degenerate: many commands produce τ*.
FTALLOC_PROPERTY(ExactAllocators, SlsAnswersSatisfyBothStagesOptimalityWhenUnattainable) {
  oracle::OracleProblem p = GenerateSmallProblem(false);
  const bool twins = *rc::gen::arbitrary<bool>();
  if (twins) {
    const int n = static_cast<int>(p.B.cols());
    const int copied = *rc::gen::inRange(0, n);
    p.B.conservativeResize(Eigen::NoChange, n + 1);
    p.B.col(n) = p.B.col(copied);
    for (Eigen::VectorXd* v : {&p.lower, &p.upper, &p.preferred, &p.actuator_weight, &p.effectiveness}) {
      if (v->size() == 0) continue;  // healthy: no effectiveness
      v->conservativeResize(n + 1);
      (*v)[n] = (*v)[copied];
    }
  }
  SetDemand(p, false);
  Keep(ToProblem(p));
  RC_CLASSIFY(twins, "twin actuators");
  for (const char* name : {"active-set-sls", "active-set-min-norm", "warm-active-set-min-norm"}) {
    auto allocator = reference::AllAllocators().Create(name);
    Solution s;
    const Status status = allocator->allocate(ToProblem(p), &s);
    RC_ASSERT(status == Status::kExact || status == Status::kBestEffort);
    RC_LOG() << name << ": " << s.iterations << " iterations, " << s.message() << "\n";
    const bool penalty = s.diagnostics.penalty_stage;
    RC_CLASSIFY(penalty, std::string(name) + ": penalty-stage answer");
    // (1) The first stage, per actuator to 1e-9 of what the actuator can do to the demand
    // residual: ‖b_j‖·max w_v²·(‖τ‖ + ‖B‖·reach).
    const Eigen::VectorXd w2 = p.demand_weight.cwiseAbs2();
    const Eigen::VectorXd h = p.B.transpose() * w2.cwiseProduct(p.B * s.u - p.tau);
    const Eigen::VectorXd reach = p.lower.cwiseAbs().cwiseMax(p.upper.cwiseAbs());
    const double residual_scale = p.tau.norm() + p.B.norm() * reach.norm();
    for (int j = 0; j < s.u.size(); ++j) {
      const double tolerance = 1e-9 * p.B.col(j).norm() * w2.maxCoeff() * residual_scale;
      const bool at_lower = s.u[j] == p.lower[j], at_upper = s.u[j] == p.upper[j];
      if (!at_lower && !at_upper) RC_ASSERT(std::abs(h[j]) <= tolerance);
      if (at_lower && !at_upper) RC_ASSERT(h[j] >= -tolerance);
      if (at_upper && !at_lower) RC_ASSERT(h[j] <= tolerance);
    }
    if (penalty) continue;  // its multipliers are the penalty stage's, approximate (SlsSolver)
    // (2) MIN-NORM for τ* with the reported multipliers, to 1e-9 of each actuator's range.
    const Eigen::VectorXd weight = EffortWeightInDouble(p);
    const Eigen::VectorXd g = weight.cwiseProduct(s.u - p.preferred) - p.B.transpose() * s.demand_multiplier;
    for (int j = 0; j < s.u.size(); ++j) {
      const double tolerance = 1e-9 * weight[j] * (p.upper[j] - p.lower[j]);
      const bool at_lower = s.u[j] == p.lower[j], at_upper = s.u[j] == p.upper[j];
      if (!at_lower && !at_upper) RC_ASSERT(std::abs(g[j]) <= tolerance);
      if (at_lower && !at_upper) RC_ASSERT(g[j] >= -tolerance);
      if (at_upper && !at_lower) RC_ASSERT(g[j] <= tolerance);
    }
  }
}

}  // namespace
}  // namespace ftalloc::proptest
