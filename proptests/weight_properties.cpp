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
#include <vector>

#include "counterexample.h"
#include "under_test.h"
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

// Eq. 37's matrix from the formula, P = W⁻¹Bᵀ(BW⁻¹Bᵀ)⁻¹, in long double.
oracle::LongMatrix LongEquationThirtySeven(const oracle::OracleProblem& p) {
  const oracle::LongMatrix B = p.B.cast<long double>();
  const oracle::LongVector inverse = oracle::EffortWeight(p).cwiseInverse();
  const oracle::LongMatrix gram = B * inverse.asDiagonal() * B.transpose();
  return inverse.asDiagonal() * B.transpose() * gram.fullPivLu().inverse();
}
Eigen::MatrixXd EquationThirtySeven(const oracle::OracleProblem& p) { return LongEquationThirtySeven(p).cast<double>(); }

// Eq. 37's answer: u_p + P(τ − Bu_p).
Eigen::VectorXd WeightedPseudoInverseAnswer(const oracle::OracleProblem& p) {
  const oracle::LongVector up = p.preferred.cast<long double>();
  const oracle::LongVector rest = p.tau.cast<long double>() - p.B.cast<long double>() * up;
  return (up + LongEquationThirtySeven(p) * rest).cast<double>();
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
  const Eigen::MatrixXd spread = EquationThirtySeven(p).cwiseAbs();  // |P|
  double force_scale = p.tau.lpNorm<Eigen::Infinity>();  // EffectiveProblem::force_scale's formula
  for (Eigen::Index j = 0; j < p.B.cols(); ++j) {
    force_scale += p.B.col(j).lpNorm<Eigen::Infinity>() * std::max(std::abs(p.lower[j]), std::abs(p.upper[j]));
  }
  int compared = 0;
  for (const RegisteredAllocator& entry : AllocatorsUnderTest()) {
    const std::string_view name = entry.name;
    const bool fault_weighted_pinv = entry.traits.solves == ProblemClass::kHeuristic &&
                                     name.find("pseudo-inverse") != std::string_view::npos &&
                                     name != "pseudo-inverse" && name != "pseudo-inverse-f32";  // not the plain B⁺
    const bool min_norm = entry.traits.solves == ProblemClass::kMinNorm || entry.traits.solves == ProblemClass::kSls;
    if (!fault_weighted_pinv && !min_norm) continue;
    const bool float_pinv = fault_weighted_pinv && entry.traits.epsilon > 1e-10;
    const double step = (expected - p.preferred).lpNorm<Eigen::Infinity>();
    // The float pseudo-inverses' own rounding (below) may reach the 1e-3 margin to the box: then
    // a bound can be active in their arithmetic and they clip or redistribute. Not compared.
    const double float_rounding = 1024.0 * condition * condition * entry.traits.epsilon * (range.maxCoeff() + step);
    if (float_pinv && !(float_rounding < 1e-3 * range.minCoeff())) {
      RC_LOG() << entry.name << ": its rounding " << float_rounding << " reaches the margin to the box, not compared\n";
      continue;
    }
    Solution s;
    const Status status = entry.create()->allocate(problem, &s);
    RC_LOG() << entry.name << ": " << ToString(status) << ", " << s.message() << "\n";
    // `exact` allows τ_achieved within demand_tolerance of the force scale on each axis, which
    // moves u by |P| of it (P = W⁻¹Bᵀ(BW⁻¹Bᵀ)⁻¹, eq. 37's matrix); a backward-stable solve adds
    // 1024 κ ε of the range (the float tolerance's form, float_tolerance.h). The float
    // pseudo-inverses factor B W⁻¹ Bᵀ (κ²) or B⁺ in float from u_p, which may lie outside the
    // box: κ² ε of the step |u − u_p| too, and no status asked
    // (data/regressions/float_pinv_preferred_outside_box_best_effort.json).
    if (!float_pinv) RC_ASSERT(status == Status::kExact);
    const Eigen::VectorXd demand_slack = spread * (entry.traits.demand_tolerance * force_scale * p.demand_weight.maxCoeff() *
                                                   p.demand_weight.cwiseInverse());
    for (Eigen::Index j = 0; j < expected.size(); ++j) {
      const double rounding = float_pinv ? 1024.0 * condition * condition * entry.traits.epsilon * (range[j] + step)
                                         : 1024.0 * condition * entry.traits.epsilon * range[j];
      const double allowed = rounding + demand_slack[j];
      RC_LOG() << "  u[" << j << "] " << s.u[j] << " against " << expected[j] << ", allowed " << allowed << "\n";
      RC_ASSERT(std::abs(s.u[j] - expected[j]) <= allowed);
    }
    ++compared;
  }
  // Judging every registered allocator: nine double pseudo-inverses and six MIN-NORM / SLS, always.
  if (AllocatorsUnderTest().size() == reference::AllAllocators().entries().size()) RC_ASSERT(compared >= 15);
}

// The 1/γ bound. On SLS's working set (bounds held, free actuators F), with z = W_F^½(u − u_p)_F
// and C = W_v B_F W_F^-½, WLS minimises ‖z‖² + γ‖Cz − r‖² and SLS's answer is z* = C⁺r. Along
// each singular pair (σ, of C) z* − z_γ = (Uᵀr)/(σ(1 + γσ²)), so from γ = 1e6 to 1e8 the
// distance ‖z_γ − z*‖ shrinks at least (1 + 1e8 s)/(1 + 1e6 s) times, s = σ_min² (σ below 1e-10
// σ_max: a direction neither answer moves along): 100 once γs ≫ 1. Asserted when WLS holds
// SLS's bounds at both γ, down to 1e-9 of the range's W-norm (the exact properties' rounding);
// classified otherwise (γ not yet large enough for that working set).
enum class Held { kFree, kLower, kUpper };
std::vector<Held> WorkingSet(const Eigen::VectorXd& u, const oracle::OracleProblem& p) {
  std::vector<Held> held;
  for (Eigen::Index j = 0; j < u.size(); ++j) {
    held.push_back(u[j] == p.lower[j] ? Held::kLower : u[j] == p.upper[j] ? Held::kUpper : Held::kFree);
  }
  return held;
}

// The least contraction from γ = 1e6 to 1e8 over C's singular directions (above).
double LeastContraction(const oracle::OracleProblem& p, const std::vector<Held>& held) {
  const Eigen::VectorXd weight = EffortWeightInDouble(p);
  std::vector<Eigen::Index> free;
  for (Eigen::Index j = 0; j < static_cast<Eigen::Index>(held.size()); ++j) {
    if (held[static_cast<std::size_t>(j)] == Held::kFree) free.push_back(j);
  }
  if (free.empty()) return 1e300;
  Eigen::MatrixXd C(p.B.rows(), static_cast<Eigen::Index>(free.size()));
  for (std::size_t k = 0; k < free.size(); ++k) {
    C.col(static_cast<Eigen::Index>(k)) = p.demand_weight.cwiseProduct(p.B.col(free[k])) / std::sqrt(weight[free[k]]);
  }
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(C).singularValues();
  double smallest = sigma[0];
  for (Eigen::Index i = 0; i < sigma.size(); ++i) {
    if (sigma[i] > 1e-10 * sigma[0]) smallest = sigma[i];
  }
  const double s = smallest * smallest;
  return (1.0 + 1e8 * s) / (1.0 + 1e6 * s);
}

// For each double allocator under test that claims WLS, against the SLS answer.
void AssertWlsApproachesSls(const RegisteredAllocator& entry, Problem problem, const oracle::OracleProblem& p,
                            const Solution& sls) {
  const std::vector<Held> sls_set = WorkingSet(sls.u, p);
  const Eigen::VectorXd root = EffortWeightInDouble(p).cwiseSqrt();
  double distance[2] = {0.0, 0.0};  // ‖W^½(u_γ − u_sls)‖ at γ = 1e6, 1e8
  bool same_working_set = true;
  for (int k = 0; k < 2; ++k) {
    problem.gamma = k == 0 ? 1e6 : 1e8;
    Solution wls;
    const Status status = entry.create()->allocate(problem, &wls);
    RC_ASSERT(status == Status::kExact || status == Status::kBestEffort);
    distance[k] = root.cwiseProduct(wls.u - sls.u).norm();
    same_working_set = same_working_set && WorkingSet(wls.u, p) == sls_set;
    RC_LOG() << entry.name << ", γ " << problem.gamma << ": ‖W^½(u_wls − u_sls)‖ " << distance[k] << "\n";
  }
  RC_CLASSIFY(same_working_set, "SLS's working set at γ = 1e6 and 1e8");
  if (!same_working_set) return;
  const double contraction = LeastContraction(p, sls_set);
  const double rounding = 1e-9 * LoosenessOverDouble(entry.traits) * root.cwiseProduct(p.upper - p.lower).norm();
  RC_LOG() << "least contraction " << contraction << "\n";
  RC_ASSERT(distance[1] <= distance[0] / contraction + rounding);
}

FTALLOC_PROPERTY(Weights, WlsApproachesSlsAsGammaGrows) {
  const AllocatorList wls = ClaimingAllocators({ProblemClass::kWls}, Precision::kDouble);
  if (wls.empty()) return;
  oracle::OracleProblem p = WeightedProblem();
  SetDemand(p, Pick(0, 2) == 1);
  const Problem problem = ToProblem(p);
  Keep(problem);
  Solution sls;
  RC_ASSERT(reference::AllAllocators().Create("active-set-sls")->allocate(problem, &sls) != Status::kNumericalFailure);
  RC_PRE(!sls.diagnostics.penalty_stage);  // its answer is approximate
  for (const RegisteredAllocator& entry : wls) AssertWlsApproachesSls(entry, problem, p, sls);
}

}  // namespace
}  // namespace ftalloc::proptest
