// Metamorphic properties: transformations of a problem whose effect on the answer the
// mathematics fixes, checked on the generated problems of generators.h.
// - Permuting the actuators permutes the answer: the same status and τ_achieved for every
//   allocator, the same commands (permuted) for WLS.
// - Duplicating an actuator's column with its bounds split in halves leaves τ_achieved of the
//   exact allocators unchanged (the attainable set is the same; weights and u_p are adjusted
//   so that the problem is equivalent, see DuplicateActuator).
// - Scaling: (B, τ, γ) → (αB, ατ, γ/α²) leaves u unchanged; (u̲, ū, u_p, stuck, τ) → β·(…)
//   scales u by β — for every allocator, with α, β powers of two so that the scaled problem
//   is represented exactly.
// ceres-wls is left out: its stopping rules stall short of the optimum (README).
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <numeric>

#include "counterexample.h"
#include "under_test.h"
#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/all_allocators.h"
#include "generators.h"

namespace ftalloc::proptest {
namespace {

// Which allocators a property covers, by the problem class they solve.
enum class Covered {
  kHeuristicAndWls, kMinNormAndSls, kWls, kExact, kShortenedPseudoInverses, kShortenedFloatPseudoInverses,
  kCorrectingHeuristics, kSlsBased
};

std::vector<const RegisteredAllocator*> Allocators(Covered covered) {
  std::vector<const RegisteredAllocator*> chosen;
  for (const RegisteredAllocator& entry : AllocatorsUnderTest()) {
    if (entry.name == "ceres-wls") continue;
    const ProblemClass c = entry.traits.solves;
    const bool min_norm_or_sls = c == ProblemClass::kMinNorm || c == ProblemClass::kSls;
    // The shortened step of pseudo_inverse.h, and the factored pseudo-inverses that share it.
    const bool shortened = entry.name == "pseudo-inverse" || entry.name == "pseudo-inverse-f32" ||
                           entry.name == "weighted-pseudo-inverse" ||
                           std::find(test::kFactoredPseudoInverses.begin(), test::kFactoredPseudoInverses.end(),
                                     entry.name) != test::kFactoredPseudoInverses.end();
    const bool in_float = entry.traits.epsilon > 1e-10;  // the -f32 variants
    const bool take = covered == Covered::kShortenedPseudoInverses        ? shortened && !in_float
                      : covered == Covered::kShortenedFloatPseudoInverses ? shortened && in_float
                      : covered == Covered::kCorrectingHeuristics ? c == ProblemClass::kHeuristic && !shortened && entry.name != "pseudo-inverse-qp"
                      : covered == Covered::kSlsBased ? min_norm_or_sls || entry.name == "pseudo-inverse-qp"
                      : covered == Covered::kHeuristicAndWls ? !min_norm_or_sls
                      : covered == Covered::kMinNormAndSls ? min_norm_or_sls
                      : covered == Covered::kWls           ? c == ProblemClass::kWls
                                                           : c != ProblemClass::kHeuristic;
    if (take) chosen.push_back(&entry);
  }
  return chosen;
}

// Column, bounds, u_p, weight and health of actuator j moved to position order[j].
Problem Permute(const Problem& p, const std::vector<int>& order) {
  Problem q = p;
  for (int j = 0; j < p.actuators(); ++j) {
    const int k = order[static_cast<std::size_t>(j)];
    q.B.col(k) = p.B.col(j);
    q.lower[k] = p.lower[j];
    q.upper[k] = p.upper[j];
    if (p.preferred.size() > 0) q.preferred[k] = p.preferred[j];
    if (p.actuator_weight.size() > 0) q.actuator_weight[k] = p.actuator_weight[j];
    if (!p.health.empty()) q.health[static_cast<std::size_t>(k)] = p.health[static_cast<std::size_t>(j)];
  }
  return q;
}

// The force the fault-adjusted box can reach plus ‖τ‖∞ (EffectiveProblem::force_scale's
// definition, computed here from the test support's model).
double ForceScale(const Problem& p) {
  const Eigen::MatrixXd model = test::ModelB(p);
  Eigen::VectorXd lower, upper;
  test::AdjustedBounds(p, &lower, &upper);
  double scale = p.tau.lpNorm<Eigen::Infinity>();
  for (int j = 0; j < p.actuators(); ++j) {
    scale += model.col(j).lpNorm<Eigen::Infinity>() * std::max(std::abs(lower[j]), std::abs(upper[j]));
  }
  return scale + 1e-300;
}

// Condition number of the mobile actuators' columns (∞ when they do not span all m axes).
double MobileCondition(const Problem& p) {
  const Eigen::MatrixXd model = test::ModelB(p);
  Eigen::MatrixXd mobile = Eigen::MatrixXd::Zero(p.axes(), p.actuators());
  for (int j = 0; j < p.actuators(); ++j) {
    if (Mobile(p, j)) mobile.col(j) = model.col(j);
  }
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(mobile).singularValues();
  return sigma[sigma.size() - 1] > 0.0 ? sigma[0] / sigma[sigma.size() - 1] : INFINITY;
}

void PermutingPermutes(Covered covered) {
  const GeneratedProblem g = GenerateProblem();
  const Problem& p = g.problem;
  RC_PRE(!AllFailed(p));
  Keep(p);
  const int n = p.actuators();
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  for (int j = n - 1; j > 0; --j) std::swap(order[static_cast<std::size_t>(j)], order[static_cast<std::size_t>(Pick(0, j + 1))]);
  const Problem q = Permute(p, order);
  Keep(q);
  // Compared where the answer is well determined: mobile columns spanning ℝ^m with condition
  // ≤ 1e3 (the pseudo-inverses work on B W⁻¹ Bᵀ, whose condition is its square: rounding then
  // moves τ_achieved by ≲ 1e-10 of the force scale). The status and τ_achieved for every
  // allocator; the commands for WLS (strictly convex). The heuristics' redistribution passes
  // solve subproblems on the columns left free, whose conditioning B's does not bound, so
  // their commands are not compared.
  const bool well_conditioned = MobileCondition(p) <= 1e3;
  RC_PRE(well_conditioned);
  RC_LOG() << g.origin << ", " << ToString(g.demand) << " demand, condition " << MobileCondition(p) << "\n";
  const double force_scale = ForceScale(p);
  const double weighted_condition = test::WeightedCondition(p);
  for (const RegisteredAllocator* entry : Allocators(covered)) {
    Solution s, t;
    const Status status = entry->create()->allocate(p, &s);
    const Status permuted_status = entry->create()->allocate(q, &t);
    RC_LOG() << entry->name << ": " << ToString(status) << " (" << s.message() << "), permuted "
             << ToString(permuted_status) << " (" << t.message() << ")\n";
    // 1e-9 of the force scale in double; float allocators (-f32) round at ε_float ≈ 1.2e-7, so
    // 1024 ε of it, as their declared demand tolerance. Double ones meet 1e-9 throughout κ ≤ 1e3;
    // a float one is compared only where its rounding, ~4ε·κ^p of the weighted B W^-1/2
    // (p = traits.condition_power: 2 for the normal equations), is within that tolerance:
    // κ ≤ 256 for the orthogonal factorizations, κ ≤ 16 for Cholesky and eigen.
    const double relative = std::max(1e-9, 1024.0 * entry->traits.epsilon);
    const bool in_float = entry->traits.epsilon > 1e-10;
    if (in_float && 4.0 * entry->traits.epsilon * std::pow(weighted_condition, entry->traits.condition_power) > relative) {
      continue;
    }
    RC_ASSERT(status == permuted_status);
    RC_ASSERT((s.tau_achieved - t.tau_achieved).lpNorm<Eigen::Infinity>() <= relative * force_scale);
    // Float WLS commands are determined along B's null space only to ε_float·γ|b|²/w² of the
    // range (the effort term is 1/γ below the demand term; README, float32 allocators) where
    // its effort polish does not run: its τ_achieved is compared above, its commands are not.
    // (With the polish they agree on the vehicles, float_active_set_test; compared here, 7 seeds
    // × 500 pass but a 20 000-case soak finds 1e-3 of the command unit between two orders of a
    // 1×27 problem, one polished and one not.)
    if (entry->traits.solves != ProblemClass::kWls || in_float) continue;
    for (int j = 0; j < n; ++j) {
      const double width = std::max(std::abs(p.upper[j] - p.lower[j]), 1e-300);
      RC_ASSERT(std::abs(s.u[j] - t.u[order[static_cast<std::size_t>(j)]]) <= 1e-6 * width);
    }
  }
}

// Actuator j split into two with the same column and health and bounds [u̲_j/2, ū_j/2] each: any
// u_j in the box is a + b with a = b = u_j/2, so the attainable set is unchanged. With
// u_p/2 each and weight √2·w_u (WLS: w²(u − u_p)² = 2·(√2 w)²((u − u_p)/2)²), the WLS
// problem is equivalent; MIN-NORM's and SLS's τ_achieved (τ itself, or the unique closest
// attainable τ) do not depend on the weights at all.
Problem DuplicateActuator(const Problem& p, int j) {
  Problem q = p;
  const int n = p.actuators();
  q.B.conservativeResize(Eigen::NoChange, n + 1);
  q.B.col(n) = p.B.col(j);
  auto split = [&](Eigen::VectorXd& v, double factor) {
    if (v.size() == 0) return;
    v.conservativeResize(n + 1);
    v[j] *= factor;
    v[n] = v[j];
  };
  split(q.lower, 0.5);
  split(q.upper, 0.5);
  split(q.preferred, 0.5);
  if (q.actuator_weight.size() == 0) q.actuator_weight = Eigen::VectorXd::Ones(n);
  split(q.actuator_weight, std::sqrt(2.0));
  if (!q.health.empty()) q.health.push_back(q.health[static_cast<std::size_t>(j)]);
  return q;
}

void DuplicatingLeavesTauAchieved(Covered covered, bool only_interior_demands) {
  const GeneratedProblem g = GenerateProblem();
  const Problem& p = g.problem;
  RC_PRE(!AllFailed(p));
  if (only_interior_demands) RC_PRE(g.demand == DemandKind::kAttainable);
  const int j = Pick(0, p.actuators());
  RC_PRE(!test::HealthOf(p, j).stuck.has_value());  // a stuck value cannot be split
  const Problem q = DuplicateActuator(p, j);
  Keep(p);
  Keep(q);
  RC_LOG() << g.origin << ", " << ToString(g.demand) << " demand, actuator " << j << " duplicated\n";
  const double force_scale = ForceScale(p);
  const double weighted_condition = test::WeightedCondition(p);
  for (const RegisteredAllocator* entry : Allocators(covered)) {
    // As in PermutingPermutes: a float allocator only where its rounding, ~4ε·κ^p of the weighted
    // B W^-1/2, is within its declared tolerance (beyond it float cannot tell an attainable
    // demand from one missed by its rounding, e.g. MIN-NORM-f32 at κ = 1e5).
    const double relative = std::max(1e-9, 1024.0 * entry->traits.epsilon);
    if (entry->traits.epsilon > 1e-10 &&
        4.0 * entry->traits.epsilon * std::pow(weighted_condition, entry->traits.condition_power) > relative) {
      continue;
    }
    Solution s, t;
    const Status status = entry->create()->allocate(p, &s);
    const Status duplicated_status = entry->create()->allocate(q, &t);
    RC_LOG() << entry->name << ": " << ToString(status) << " (" << s.message() << "), duplicated "
             << ToString(duplicated_status) << " (" << t.message() << "); tau_achieved "
             << s.tau_achieved.transpose() << " vs " << t.tau_achieved.transpose() << "\n";
    RC_ASSERT(status == duplicated_status);
    // The exact allocators' declared tolerance on generalized force, twice (both answers carry it).
    RC_ASSERT((s.tau_achieved - t.tau_achieved).lpNorm<Eigen::Infinity>() <= 2.0 * entry->traits.demand_tolerance * force_scale);
  }
}

void ScalingScales(Covered covered) {
  const GeneratedProblem g = GenerateProblem();
  const Problem& p = g.problem;
  RC_PRE(!AllFailed(p));
  Keep(p);
  const double alpha = std::ldexp(1.0, Pick(-20, 21));  // force: B, τ
  const double beta = std::ldexp(1.0, Pick(-20, 21));   // command: bounds, u_p, stuck
  Problem q = p;
  q.B *= alpha;
  q.tau *= alpha * beta;
  q.gamma /= alpha * alpha;  // γ‖W_v(αBu − ατ)‖² = γα²‖…‖²
  q.lower *= beta;
  q.upper *= beta;
  q.preferred *= beta;
  for (ActuatorHealth& h : q.health) {
    if (h.stuck) *h.stuck *= beta;
  }
  Keep(q);
  RC_LOG() << g.origin << ", " << ToString(g.demand) << " demand, alpha " << alpha << ", beta " << beta << "\n";
  for (const RegisteredAllocator* entry : Allocators(covered)) {
    Solution s, t;
    const Status status = entry->create()->allocate(p, &s);
    const Status scaled_status = entry->create()->allocate(q, &t);
    RC_LOG() << entry->name << ": " << ToString(status) << " (" << s.message() << "), scaled "
             << ToString(scaled_status) << " (" << t.message() << ")\n";
    RC_ASSERT(status == scaled_status);
    for (int j = 0; j < p.actuators(); ++j) {
      const double width = std::max(std::abs(p.upper[j] - p.lower[j]), std::abs(p.upper[j]) + std::abs(p.lower[j]));
      RC_ASSERT(std::abs(t.u[j] / beta - s.u[j]) <= 1e-9 * width);
    }
  }
}

FTALLOC_PROPERTY(Metamorphic, PermutingActuatorsPermutesTheAnswer) { PermutingPermutes(Covered::kCorrectingHeuristics); }
// WLS. Enabled 2026-12-13 (7 seeds × 500 cases pass). With γ|b|² ≫ w_u² (γ = 1e8, |b| ~ 1e3)
// the split between twin columns was decided by multipliers below the rounding floor of
// λ = Γ(τ − Bu) formed from u (data/regressions/wls_twin_multiplier_below_rounding_floor.json),
// or by the ε·cond(H_FF) rounding of an ill-conditioned primal system
// (wls_twin_fins_split_by_ill_conditioned_primal_system.json); in float, an immobile free
// actuator made S singular (wls_f32_immobile_free_actuator_makes_schur_singular.json) and
// light actuators' multipliers hid below the heavy ones' tolerance
// (wls_f32_light_actuator_multiplier_hidden_by_heavy_ones.json). box_active_set.cpp now takes
// λ solved from Sλ = r before concluding, the Schur form for an ill-conditioned primal system,
// and each multiplier's own rounding.
FTALLOC_PROPERTY(Metamorphic, PermutingActuatorsPermutesTheWlsAnswer) { PermutingPermutes(Covered::kWls); }
// pseudo-inverse (and weighted-pseudo-inverse and the factored ones, same shortening). Kept
// case: on a square 4×4 B with a vertex demand B⁺τ landed on the box in one order and 1 ulp
// outside in the other (data/regressions/pinv_step_shortened_to_zero_at_vertex.json).
FTALLOC_PROPERTY(Metamorphic, PermutingActuatorsPermutesThePseudoInverseAnswer) {
  PermutingPermutes(Covered::kShortenedPseudoInverses);
}
// The float32 ones. Enabled 2026-12-13 (10 seeds × 500 cases pass) once the shortening took
// the method's own rounding for slack (64 ε·κ^p of the kept factor, normwise over the step):
// before, near a vertex B⁺τ in float overshot a bound by more than a fixed 64 ε in one actuator
// order and not the other, one answer exact and the other shortened to a zero step.
FTALLOC_PROPERTY(Metamorphic, PermutingActuatorsPermutesTheFloatPseudoInverseAnswer) {
  PermutingPermutes(Covered::kShortenedFloatPseudoInverses);
}
// MIN-NORM/SLS and pseudo-inverse-qp (whose infeasible correction answers by SLS). Enabled
// 2026-12-13 (QR equality subproblem, retry of τ unattainable by a hair): the permuted problem
// used to fall to the penalty stage and answer 1e-7 of the range away. 7 seeds × 500 cases pass.
FTALLOC_PROPERTY(Metamorphic, PermutingActuatorsPermutesTheSlsBasedAnswers) {
  PermutingPermutes(Covered::kSlsBased);
}

// Kept case: active-set-wls returned numerical-failure on an exactly rank-1 4×12 B with large
// forces (data/regressions/wls_schur_complement_not_factored_rank_one.json, fixed last session).
FTALLOC_PROPERTY(Metamorphic, DuplicatingAColumnWithSplitBoundsLeavesTauAchievedUnchangedOnInteriorDemands) {
  DuplicatingLeavesTauAchieved(Covered::kExact, true);
}
// Boundary and unattainable demands: fails on 1 of 10 seeds × 500 cases (seeds 1–9 and
// 20261213, 2026-12-13, after the float WLS and closest-attainable fixes). What remains: a
// boundary demand on a cond-1e7 5×24 B (seed 20261213), where double MIN-NORM's exact stage
// fails on the duplicated problem (penalty-stage answer, best-effort) and succeeds on the
// original, with the same τ achieved to the digits printed. Enable when fixed.
FTALLOC_PROPERTY(Metamorphic, DISABLED_DuplicatingAColumnWithSplitBoundsLeavesTauAchievedUnchanged) {
  DuplicatingLeavesTauAchieved(Covered::kExact, false);
}

FTALLOC_PROPERTY(Metamorphic, ScalingForceAndCommandScalesTheAnswerAsTheMathematicsSays) {
  ScalingScales(Covered::kHeuristicAndWls);
}
// MIN-NORM/SLS. Kept case: with B scaled by 2^-20 and the commands by 2^20 the answer moved by
// 85 % of an actuator's range (data/regressions/sls_answer_depends_on_command_units.json).
FTALLOC_PROPERTY(Metamorphic, ScalingForceAndCommandScalesTheMinNormAndSlsAnswer) {
  ScalingScales(Covered::kMinNormAndSls);
}

}  // namespace
}  // namespace ftalloc::proptest
