// Properties every registered allocator must satisfy on the generated problems of
// generators.h (every B family, bounds kind, fault and demand kind): finite, within the
// fault-adjusted bounds, τ_achieved = B_model u, a status that agrees with the τ it achieved,
// and a rejected call that leaves its state as it was. Plus a check that the generator really
// exercises saturated, unattainable, failed-actuator and rank-deficient cases.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <limits>
#include <map>

#include "counterexample.h"
#include "under_test.h"
#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/all_allocators.h"
#include "ftalloc/reference/problem_json.h"
#include "ftalloc/reference/solve_metrics.h"
#include "generators.h"

namespace ftalloc::proptest {
namespace {

// The case classes of issue 4, from the problem and the SLS answer (the closest attainable τ).
struct CaseClasses {
  bool saturated = false;     // some mobile actuator of the SLS answer at a bound
  bool unattainable = false;  // SLS answers best-effort
  bool failed = false;        // some actuator has effectiveness 0
  bool rank_deficient = false;  // the mobile actuators span fewer than m directions
};

CaseClasses Classify(const Problem& p) {
  CaseClasses c;
  c.failed = AnyFailed(p);
  c.rank_deficient = MobileRank(p) < p.axes();
  if (AllFailed(p)) return c;
  auto sls = reference::AllAllocators().Create("active-set-sls");
  Solution s;
  sls->allocate(p, &s);
  c.unattainable = s.status == Status::kBestEffort;
  Eigen::VectorXd lower, upper;
  test::AdjustedBounds(p, &lower, &upper);
  for (int j = 0; j < p.actuators(); ++j) {
    if (Mobile(p, j) && lower[j] < upper[j] && (s.u[j] == lower[j] || s.u[j] == upper[j])) c.saturated = true;
  }
  return c;
}

// Mixed units included: a row of B 1e12 times another must not excuse a miss on it.
FTALLOC_PROPERTY(Conformance, EveryAllocatorIsFiniteWithinBoundsAndHonestAboutItsStatus) {
  GeneratorLimits limits;
  limits.mixed_units = true;
  const GeneratedProblem g = GenerateProblem(limits);
  const Problem& p = g.problem;
  Keep(p);
  RC_LOG() << g.origin << ", " << ToString(g.demand) << " demand\n";
  const CaseClasses classes = Classify(p);
  RC_CLASSIFY(classes.saturated, "saturated");
  RC_CLASSIFY(classes.unattainable, "unattainable");
  RC_CLASSIFY(classes.failed, "failed actuator");
  RC_CLASSIFY(classes.rank_deficient, "rank-deficient");
  if (AllFailed(p)) {
    for (const RegisteredAllocator& entry : AllocatorsUnderTest()) {
      Solution s;
      RC_ASSERT(entry.create()->allocate(p, &s) == Status::kInvalidInput);
    }
    return;
  }
  EffectiveProblemBuilder builder;
  builder.Build(p);
  const EffectiveProblem& e = builder.effective();
  const Eigen::VectorXd axis_scale = AxisForceScale(p);
  const Eigen::MatrixXd free_B = test::FreeB(p);
  const Eigen::VectorXd weight = p.demand_weight.size() == 0 ? Eigen::VectorXd::Ones(p.axes()) : p.demand_weight;
  for (const RegisteredAllocator& entry : AllocatorsUnderTest()) {
    auto allocator = entry.create();
    Solution s;
    const Status status = allocator->allocate(p, &s);
    RC_LOG() << entry.name << ": " << ToString(status) << ", " << s.iterations << " iterations, " << s.message() << "\n";
    RC_ASSERT(s.IsUsable());
    RC_ASSERT(s.u.allFinite());
    RC_ASSERT(s.tau_achieved.allFinite());
    for (int j = 0; j < p.actuators(); ++j) {
      if (e.free[j]) {
        RC_ASSERT(s.u[j] >= e.lower[j]);
        RC_ASSERT(s.u[j] <= e.upper[j]);
      } else {
        RC_ASSERT(s.u[j] == builder.removed_command()[j]);
      }
    }
    // τ_achieved is what u produces under the fault model, B_model u (the test support's
    // independent ModelB), to rounding: 1e-12 of the force the box can reach on each axis.
    const Eigen::VectorXd produced = test::ModelB(p) * s.u;
    RC_ASSERT(((produced - s.tau_achieved).cwiseAbs().array() <= 1e-12 * axis_scale.array()).all());
    // The status agrees with the achieved τ on every axis i: exact ⇒ w_v,i|(Bu − τ)_i| within
    // 2× the allocator's declared tolerance (demand_tolerance · axis_force_scale_i · max w_v,
    // as DemandMet); best-effort ⇒ some axis outside half of it.
    const Eigen::ArrayXd miss = weight.cwiseProduct(produced - p.tau).cwiseAbs().array();
    const Eigen::ArrayXd allowed = entry.traits.demand_tolerance * weight.maxCoeff() * axis_scale.array();
    const double worst = (miss == 0.0).select(0.0, miss / allowed).maxCoeff();  // 0 of 0: met
    RC_LOG() << "  worst miss / tolerance " << worst << "\n";
    if (status == Status::kExact) RC_ASSERT(worst <= 2.0);
    if (status == Status::kBestEffort) RC_ASSERT(worst > 0.5);
    // Flagged unreachable only when no free actuator acts on the axis at all.
    for (int i = 0; i < std::min(p.axes(), 64); ++i) {
      if ((s.unreachable_axes >> i) & 1u) RC_ASSERT((free_B.row(i).array() == 0.0).all());
    }
  }
}

// The excess recommend and compare rank by (reference::RelativeExcess) is finite and at most 2
// on every family, mixed units and vanishing demands (τ = 0, 1e-300 τ) included: |(B u)_i| is
// at most axis i's reach, so a miss measured on the demand plus the vehicle's reach is ≤ 2.
FTALLOC_PROPERTY(Conformance, RankingExcessIsFiniteOnEveryFamilyAndDemand) {
  GeneratorLimits limits;
  limits.mixed_units = true;
  const GeneratedProblem g = GenerateProblem(limits);
  const Problem& p = g.problem;
  RC_PRE(!AllFailed(p));
  Keep(p);
  const double demand = p.tau.lpNorm<Eigen::Infinity>();
  RC_LOG() << g.origin << ", " << ToString(g.demand) << " demand, ‖τ‖∞ " << demand << "\n";
  RC_CLASSIFY(demand == 0.0, "zero demand");
  RC_CLASSIFY(demand > 0.0 && demand < 1e-250, "demand below 1e-250");
  RC_CLASSIFY(g.family == MatrixFamily::kMixedUnits, "mixed units");
  EffectiveProblemBuilder faulted;
  faulted.Build(p);
  for (const RegisteredAllocator& entry : AllocatorsUnderTest()) {
    Solution s;
    entry.create()->allocate(p, &s);
    if (!s.IsUsable()) continue;
    const double excess = reference::RelativeExcess(p, faulted.effective(), s.tau_achieved, 0.0);
    RC_LOG() << entry.name << ": " << ToString(s.status) << ", excess " << excess << "\n";
    RC_ASSERT(std::isfinite(excess));
    RC_ASSERT(excess <= 2.0 * (1.0 + 1e-12));
  }
}

FTALLOC_PROPERTY(Conformance, ARejectedCallLeavesTheSolutionAndStateAsTheyWere) {
  const GeneratedProblem g = GenerateProblem();
  const Problem& p = g.problem;
  RC_PRE(!AllFailed(p));
  Keep(p);
  RC_TAG(ToString(g.family), ToString(g.demand));
  Problem broken = p;
  const int which = Pick(0, 4);
  if (which == 0) broken.tau[0] = std::numeric_limits<double>::quiet_NaN();
  if (which == 1) broken.lower[0] = broken.upper[0] + 1.0;
  if (which == 2) broken.B(0, 0) = std::numeric_limits<double>::infinity();
  if (which == 3) broken.gamma = -1.0;
  // Two instances with the same history, except that `rejecting` also sees the broken
  // problem in between: their answers must agree bit for bit.
  for (const RegisteredAllocator& entry : AllocatorsUnderTest()) {
    auto rejecting = entry.create();
    auto undisturbed = entry.create();
    Solution first, rejected, after, reference_first, reference_after;
    rejecting->allocate(p, &first);
    undisturbed->allocate(p, &reference_first);
    RC_LOG() << entry.name << ": " << ToString(first.status) << ", " << first.message() << "\n";
    rejected = first;
    RC_ASSERT(rejecting->allocate(broken, &rejected) == Status::kInvalidInput);
    RC_ASSERT(rejected.u == first.u);
    RC_ASSERT(!rejected.message().empty());
    rejecting->allocate(p, &after);
    undisturbed->allocate(p, &reference_after);
    RC_ASSERT(after.status == reference_after.status);
    RC_ASSERT(after.u == reference_after.u);
  }
}

// Rate limits (Problem::rate_limit): the previous commands inside the nominal box or, in a third of
// the cases, anywhere in [1.5·u̲, 1.5·ū] (some outside the position box); per actuator a rate of
// 0, small, large or ∞; a cycle of 10–50 ms.
// Every allocator's command stays inside the rate box ∩ the fault-adjusted position box,
// computed here independently; where the two do not meet, at the position bound nearest
// the previous command.
FTALLOC_PROPERTY(Conformance, EveryAllocatorStaysWithinTheRateBox) {
  GeneratedProblem g = GenerateProblem();
  Problem& p = g.problem;
  RC_PRE(!AllFailed(p));
  const int n = p.actuators();
  p.cycle_time = *rc::gen::element(0.01, 0.02, 0.05);
  p.previous_command.resize(n);
  p.rate_limit.resize(n);
  const bool some_outside = Pick(0, 3) == 0;  // else inside the nominal box (a range fault may still shrink it)
  for (int j = 0; j < n; ++j) {
    p.previous_command[j] = some_outside ? Number(1.5 * std::min(p.lower[j], 0.0), 1.5 * std::max(p.upper[j], 0.0))
                                         : Number(p.lower[j], p.upper[j]);
    const double span = std::max(p.upper[j] - p.lower[j], 1e-3);
    const int kind = Pick(0, 4);
    p.rate_limit[j] = kind == 0 ? 0.0 : kind == 1 ? 0.5 * span : kind == 2 ? 20.0 * span
                                                  : std::numeric_limits<double>::infinity();
  }
  Keep(p);
  Eigen::VectorXd lower, upper;
  test::AdjustedBounds(p, &lower, &upper);
  int apart = 0;
  for (int j = 0; j < n; ++j) {
    if (test::IsRemoved(p, j)) continue;  // free actuators, mobile or not, get the rate box
    const double step = p.rate_limit[j] * p.cycle_time;
    const double low = std::max(lower[j], p.previous_command[j] - step);
    const double high = std::min(upper[j], p.previous_command[j] + step);
    if (low <= high) {
      lower[j] = low, upper[j] = high;
    } else {  // the boxes do not meet: the position bound nearest the previous command
      lower[j] = upper[j] = p.previous_command[j] < lower[j] ? lower[j] : upper[j];
      ++apart;
    }
  }
  RC_CLASSIFY(apart > 0, "rate box misses the position box");
  for (const RegisteredAllocator& entry : AllocatorsUnderTest()) {
    Solution s;
    const Status status = entry.create()->allocate(p, &s);
    RC_LOG() << entry.name << ": " << ToString(status) << ", " << s.message() << "\n";
    RC_ASSERT(s.IsUsable());
    for (int j = 0; j < n; ++j) {
      RC_ASSERT(s.u[j] >= lower[j]);
      RC_ASSERT(s.u[j] <= upper[j]);
    }
  }
}

// Not a property: samples the generator directly (fixed seeds) and checks that each class of
// issue 4 — saturated, unattainable, failed actuator, rank-deficient — and each matrix family
// and demand kind is at least 10 % of the cases, so RC_CLASSIFY's shares above are real.
TEST(Generators, EveryCaseClassIsARealShareOfTheCases) {
  const int samples = 400;
  std::map<std::string, int> count;
  const auto generator = rc::gen::exec([] { return GenerateProblem(); });
  for (int k = 0; k < samples; ++k) {
    const GeneratedProblem g = generator(rc::Random(20261213 + k), 100).value();
    const CaseClasses c = Classify(g.problem);
    count["saturated"] += c.saturated;
    count["unattainable"] += c.unattainable;
    count["failed actuator"] += c.failed;
    count["rank-deficient"] += c.rank_deficient;
    ++count[std::string("family ") + ToString(g.family)];
    ++count[std::string("demand ") + ToString(g.demand)];
  }
  for (const auto& [what, n] : count) {
    std::cout << what << ": " << 100.0 * n / samples << " %\n";
    EXPECT_GE(n, samples / 10) << what;
  }
  EXPECT_EQ(count.size(), 4u + 4u + 3u);
}

}  // namespace
}  // namespace ftalloc::proptest
