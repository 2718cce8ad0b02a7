// The float32 exact allocators (traits.epsilon = ε_float, the "-f32" twins and any float
// allocator under test that claims a class): against the long-double oracle within float's
// tolerance, the paper's two-stage method meeting attainable demands, and warm = cold along a
// trajectory, on the problems float resolves.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "counterexample.h"
#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/all_allocators.h"
#include "float_tolerance.h"
#include "generators.h"
#include "oracle.h"
#include "small_problems.h"
#include "under_test.h"

namespace ftalloc::proptest {
namespace {

// The float32 active sets ("-f32") against the long-double oracle. A backward-stable solve in
// float returns the exact answer of a problem perturbed by about n ε_f relative (n ≤ 7 here; 64
// leaves a margin of 9), which moves the optimum's objective by that times κ, the condition
// number of B W^-½ (the matrix the float solve factors; with weights and fault priorities it
// exceeds κ(B)): tolerance 64 κ ε_f of the objective's scale (the double properties keep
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
  for (const RegisteredAllocator& allocator : ClaimingAllocators({ProblemClass::kWls}, Precision::kFloat)) {
    const RegisteredAllocator* entry = &allocator;
    const std::string& name = entry->name;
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
  for (const RegisteredAllocator& allocator :
       ClaimingAllocators({ProblemClass::kMinNorm, ProblemClass::kSls}, Precision::kFloat)) {
    const RegisteredAllocator* entry = &allocator;
    const std::string& name = entry->name;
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
// miss is measured as `exact` is defined (DemandMet, and MeetEveryAttainableDemand): ‖W_v(Bu − τ)‖∞
// against the tolerance × the scale × the largest demand weight.
FTALLOC_PROPERTY(ExactAllocators, FloatPaperTwoStageMeetsEveryAttainableDemandWithinFloatTolerance) {
  if (!IsUnderTest("pseudo-inverse-qp-f32")) return;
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

// DESIGN.md's warm-start trajectory (exact_warm_start_properties.cpp) for the float32 twins (warm-active-set-wls-f32 / active-set-wls-f32,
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
//    is well conditioned (an SLS answer can trade u_2 against a column 0.16 × it);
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
    if (!IsUnderTest(warm_name)) continue;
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

}  // namespace
}  // namespace ftalloc::proptest
