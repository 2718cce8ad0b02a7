// One meaning of the actuator weights for every allocator (problem.h): the effort weight is
// W = W_u²·diag(w), w_j = exp(1/f_j − 1) (eq. 32). Checked against formulas written here, in
// long double, from W_u and f directly (oracle.h's EffortWeight), with non-unit weights and
// weight-only faults in every case:
//  - inside the box, every fault-weighted pseudo-inverse and every MIN-NORM / SLS allocator
//    answers u = u_p + W⁻¹Bᵀ(BW⁻¹Bᵀ)⁻¹(τ − Bu_p) (eq. 37);
//  - WLS approaches SLS as γ grows, by the 1/γ the penalty's optimality condition gives.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <optional>

#include "counterexample.h"
#include "ftalloc/reference/all_allocators.h"
#include "small_problems.h"

namespace ftalloc::proptest {
namespace {

// A small dense problem whose weights and fault priorities are never all 1.
oracle::OracleProblem WeightedProblem() {
  oracle::OracleProblem p = GenerateSmallProblem(false);
  const Eigen::Index n = p.B.cols();
  for (Eigen::Index j = 0; j < n; ++j) p.actuator_weight[j] = Number(0.2, 5.0);
  p.effectiveness.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) p.effectiveness[j] = *rc::gen::element(1.0, 0.8, 0.5, 0.3, 0.2);
  return p;
}

// Eq. 37 from the formula: u_p + W⁻¹Bᵀ(BW⁻¹Bᵀ)⁻¹(τ − Bu_p), in long double.
Eigen::VectorXd WeightedPseudoInverseAnswer(const oracle::OracleProblem& p) {
  const oracle::LongMatrix B = p.B.cast<long double>();
  const oracle::LongVector inverse = oracle::EffortWeight(p).cwiseInverse();
  const oracle::LongVector up = p.preferred.cast<long double>();
  const oracle::LongMatrix gram = B * inverse.asDiagonal() * B.transpose();
  const oracle::LongVector rest = p.tau.cast<long double>() - B * up;
  return (up + inverse.asDiagonal() * B.transpose() * gram.fullPivLu().solve(rest)).cast<double>();
}

// κ(B W^-½): how far rounding of relative size ε moves the answer, relative to the range.
double WeightedCondition(const oracle::OracleProblem& p) {
  const Eigen::VectorXd root = EffortWeightInDouble(p).cwiseSqrt().cwiseInverse();
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(p.B * root.asDiagonal()).singularValues();
  return sigma[0] / sigma[sigma.size() - 1];
}

FTALLOC_PROPERTY(Weights, EveryWeightedPseudoInverseAndMinNormAnswersEq37InsideTheBox) {
  oracle::OracleProblem p = WeightedProblem();
  SetDemand(p, true);
  const Eigen::VectorXd expected = WeightedPseudoInverseAnswer(p);
  const Eigen::VectorXd range = p.upper - p.lower;
  // Strictly inside by 1e-3 of each range: no bound active, so no allocator clips or shortens.
  for (Eigen::Index j = 0; j < expected.size(); ++j) {
    RC_PRE(expected[j] > p.lower[j] + 1e-3 * range[j] && expected[j] < p.upper[j] - 1e-3 * range[j]);
  }
  const double condition = WeightedCondition(p);
  RC_PRE(condition <= 1e3);  // float's resolvable range (float_tolerance.h)
  const Problem problem = ToProblem(p);
  Keep(problem);
  int compared = 0;
  for (const RegisteredAllocator& entry : reference::AllAllocators().entries()) {
    const std::string_view name = entry.name;
    const bool fault_weighted_pinv = entry.traits.solves == ProblemClass::kHeuristic &&
                                     name.find("pseudo-inverse") != std::string_view::npos &&
                                     name.rfind("pseudo-inverse", 0) != 0;  // not the plain B⁺
    const bool min_norm = entry.traits.solves == ProblemClass::kMinNorm || entry.traits.solves == ProblemClass::kSls;
    if (!fault_weighted_pinv && !min_norm) continue;
    Solution s;
    const Status status = entry.create()->allocate(problem, &s);
    RC_LOG() << entry.name << ": " << ToString(status) << ", " << s.message() << "\n";
    // A backward-stable solve: 1024 κ ε of the range (the float tolerance's form,
    // float_tolerance.h). The float pseudo-inverses factor B W⁻¹ Bᵀ (κ²) or B⁺ in float from
    // u_p, which may lie outside the box: κ² ε of the step |u − u_p| too, and no status asked
    // (data/regressions/float_pinv_preferred_outside_box_best_effort.json).
    const bool float_pinv = fault_weighted_pinv && entry.traits.epsilon > 1e-10;
    if (!float_pinv) RC_ASSERT(status == Status::kExact);
    const double step = (expected - p.preferred).lpNorm<Eigen::Infinity>();
    for (Eigen::Index j = 0; j < expected.size(); ++j) {
      const double allowed = float_pinv ? 1024.0 * condition * condition * entry.traits.epsilon * (range[j] + step)
                                        : 1024.0 * condition * entry.traits.epsilon * range[j];
      RC_LOG() << "  u[" << j << "] " << s.u[j] << " against " << expected[j] << ", allowed " << allowed << "\n";
      RC_ASSERT(std::abs(s.u[j] - expected[j]) <= allowed);
    }
    ++compared;
  }
  RC_ASSERT(compared >= 10);
}

// The 1/γ rate: WLS's optimality W(u − u_p) + γBᵀW_v²(Bu − τ) = μ against SLS's W(u* − u_p) =
// Bᵀλ* + μ* says γW_v²(τ − Bu_γ) → λ*, so u_γ − u* = O(‖λ*‖/γ) once the working set settles.
// Measured rather than bounded by a constant: from γ = 1e6 to 1e8 the distance to the SLS
// answer must shrink at least 30 times (100 expected), down to the rounding of either answer
// (1e-9 of the range, the exact properties' tolerance).
FTALLOC_PROPERTY(Weights, WlsApproachesSlsAsGammaGrows) {
  oracle::OracleProblem p = WeightedProblem();
  SetDemand(p, Pick(0, 2) == 1);
  Problem problem = ToProblem(p);
  Keep(problem);
  Solution sls;
  RC_ASSERT(reference::AllAllocators().Create("active-set-sls")->allocate(problem, &sls) != Status::kNumericalFailure);
  RC_PRE(sls.message().find("penalty-stage") == std::string_view::npos);  // its answer is approximate
  const Eigen::VectorXd range = p.upper - p.lower;
  double distance[3] = {0.0, 0.0, 0.0};
  const double gammas[3] = {1e4, 1e6, 1e8};
  for (int k = 0; k < 3; ++k) {
    problem.gamma = gammas[k];
    Solution wls;
    const Status status = reference::AllAllocators().Create("active-set-wls")->allocate(problem, &wls);
    RC_ASSERT(status == Status::kExact || status == Status::kBestEffort);
    distance[k] = (wls.u - sls.u).cwiseAbs().cwiseQuotient(range).maxCoeff();
    RC_LOG() << "γ " << gammas[k] << ": |u_wls − u_sls|/range " << distance[k] << "\n";
  }
  const double rounding = 1e-9;
  RC_ASSERT(distance[2] <= distance[1] / 30.0 + rounding);
  RC_CLASSIFY(distance[1] <= distance[0] / 30.0 + rounding, "already settled at γ = 1e4");
}

}  // namespace
}  // namespace ftalloc::proptest
