// Optimality of the exact allocators' answers, certified without an oracle: KKT from the
// multipliers the active sets report (WLS, MIN-NORM), WLS stationarity from u alone on every
// generated family for every allocator under test that claims WLS (under_test.h), and SLS's two
// stages beyond the attainable set.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "counterexample.h"
#include "ftalloc/reference/all_allocators.h"
#include "generators.h"
#include "oracle.h"
#include "random_problems.h"
#include "small_problems.h"
#include "under_test.h"
#include "wls_optimality.h"

namespace ftalloc::proptest {
namespace {

FTALLOC_PROPERTY(ExactAllocators, WlsReportsMultipliersThatSatisfyKkt) {
  if (!IsUnderTest("active-set-wls")) return;
  oracle::OracleProblem p = GenerateSmallProblem(true);
  SetDemand(p, Pick(0, 2) == 1);
  Keep(ToProblem(p));
  auto allocator = reference::AllAllocators().Create("active-set-wls");
  Solution s;
  allocator->allocate(ToProblem(p), &s);
  RC_CLASSIFY(AssertWlsKkt(p, s, 1e-9), "saturated");  // wls_optimality.h
}

void MinNormKkt(bool families) {
  if (!IsUnderTest("active-set-min-norm")) return;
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
  // u_p four ranges outside the box that is 2.3e-10 against 1e-9·w·range = 1.2e-10. The floor is
  // counted twice, once for the representation and once for the solver's own Bᵀλ.
  // Answers of SLS's penalty stage (the exact stage stalled) are excluded above: their
  // multipliers are approximate (SlsSolver).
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
// Rank-deficient and ill-conditioned B. The precondition on conditioning is on the weighted
// B_F W_F^-1/2 the subproblem factors: beyond κ = 1e6 λ's own rounding (ε·κ) exceeds the tolerance.
FTALLOC_PROPERTY(ExactAllocators, MinNormReportsMultipliersThatSatisfyKktOnRankDeficientAndIllConditionedB) { MinNormKkt(true); }

// WLS stationarity from outside (LongDoubleWls, wls_optimality.h), in long double, on every
// generated family with faults, to the WLS KKT property's tolerance on small problems
// (DESIGN.md).
void WlsIsStationary(bool weight_immobile_actuators) {
  GeneratedProblem g = GenerateProblem();
  RC_PRE(!AllFailed(g.problem));
  if (!weight_immobile_actuators) {
    for (int j = 0; j < g.problem.actuators(); ++j) RC_PRE(Mobile(g.problem, j) || test::IsRemoved(g.problem, j));
  }
  const Problem& p = g.problem;
  Keep(p);
  RC_LOG() << g.origin << ", " << ToString(g.demand) << " demand\n";
  const LongDoubleWls wls(p);
  for (const RegisteredAllocator& entry : ClaimingAllocators({ProblemClass::kWls}, Precision::kDouble)) {
    Solution s;
    const Status status = entry.create()->allocate(p, &s);
    RC_LOG() << entry.name << ": " << ToString(status) << ", " << s.iterations << " iterations, " << s.message() << "\n";
    RC_ASSERT(status == Status::kExact || status == Status::kBestEffort);
    wls.AssertStationary(s, 1e-9L * static_cast<long double>(LoosenessOverDouble(entry.traits)));
  }
}
FTALLOC_PROPERTY(ExactAllocators, WlsIsStationaryOnEveryFamily) { WlsIsStationary(false); }
// With actuators of f ≤ 0.0043 (weight-immobile: ω² underflows) sitting free
// (data/regressions/wls_inaccurate_beside_weight_immobile_actuator.json).
FTALLOC_PROPERTY(ExactAllocators, WlsIsStationaryOnEveryFamilyWithWeightImmobileActuators) { WlsIsStationary(true); }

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
    if (!IsUnderTest(name)) continue;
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
