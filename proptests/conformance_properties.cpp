// Properties every registered allocator must satisfy on generated problems with faults:
// finite, within the fault-adjusted bounds, a status that agrees with the τ it achieved, and a
// rejected call that leaves its state as it was.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <cstdlib>

#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/all_allocators.h"
#include "ftalloc/reference/problem_json.h"

namespace ftalloc {
namespace {

// A number in [low, high] on a grid of 1/1000, which shrinks towards the middle of the range.
double Number(double low, double high) {
  const int step = *rc::gen::inRange(0, 1001);
  return low + (high - low) * step / 1000.0;
}

ActuatorHealth GenerateHealth(double lower, double upper) {
  ActuatorHealth h;
  switch (*rc::gen::inRange(0, 10)) {
    case 0: h.effectiveness = 0.0; break;                                            // failed
    case 1: h.effectiveness = *rc::gen::element(1e-300, 0.0014, 0.00144, 0.5); break;  // degraded
    case 2: h.range = *rc::gen::element(0.25, 0.5, 0.9); break;                      // congested
    case 3: h.stuck = Number(lower, upper); break;                                   // stuck
    default: break;                                                                  // healthy
  }
  return h;
}

// Dimensions first, then values, so that shrinking reduces the size before the entries.
Problem GenerateProblem() {
  const int m = *rc::gen::inRange(1, 7);
  const int n = *rc::gen::inRange(m, 13);
  Problem p;
  p.B.resize(m, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < m; ++i) p.B(i, j) = Number(-1.0, 1.0);
  }
  p.lower.resize(n);
  p.upper.resize(n);
  for (int j = 0; j < n; ++j) {
    switch (*rc::gen::inRange(0, 4)) {
      case 0: p.lower[j] = -1.0; p.upper[j] = 1.0; break;                        // symmetric
      case 1: p.lower[j] = -Number(0.1, 1.0); p.upper[j] = Number(0.1, 2.0); break;  // asymmetric
      case 2: p.lower[j] = Number(0.1, 0.5); p.upper[j] = Number(0.6, 1.0); break;   // push only
      default: p.lower[j] = p.upper[j] = Number(-0.5, 0.5); break;                   // degenerate
    }
  }
  if (*rc::gen::inRange(0, 2) == 0) {
    for (int j = 0; j < n; ++j) p.health.push_back(GenerateHealth(p.lower[j], p.upper[j]));
  }
  p.fault_model = *rc::gen::element(FaultModel::kWeightOnly, FaultModel::kEffectivenessAware);
  if (*rc::gen::inRange(0, 3) == 0) {
    p.actuator_weight.resize(n);
    for (int j = 0; j < n; ++j) p.actuator_weight[j] = Number(0.1, 10.0);
  }
  return p;
}

// τ = B_model u* with u* in the faulted box (attainable), or a random large τ.
void GenerateDemand(Problem& p, bool attainable) {
  p.tau = Eigen::VectorXd::Zero(p.axes());  // Build() takes a valid problem: τ sized first
  EffectiveProblemBuilder builder;
  builder.Build(p);
  const EffectiveProblem& e = builder.effective();
  Eigen::VectorXd u(p.actuators());
  for (int j = 0; j < p.actuators(); ++j) {
    u[j] = e.free[j] ? Number(e.lower[j], e.upper[j]) : builder.removed_command()[j];
  }
  p.tau = builder.model_B() * u;
  if (!attainable) {
    for (int i = 0; i < p.axes(); ++i) p.tau[i] = Number(-20.0, 20.0);
  }
}

bool AllFailed(const Problem& p) {
  if (p.health.empty()) return false;
  for (const ActuatorHealth& h : p.health) {
    if (h.effectiveness != 0.0) return false;
  }
  return true;
}

RC_GTEST_PROP(Conformance, EveryAllocatorIsFiniteWithinBoundsAndHonestAboutItsStatus, ()) {
  Problem p = GenerateProblem();
  const bool attainable = *rc::gen::arbitrary<bool>();
  GenerateDemand(p, attainable);
  RC_CLASSIFY(!p.health.empty(), "faults");
  RC_CLASSIFY(!attainable, "random (mostly unattainable) demand");
  EffectiveProblemBuilder builder;
  builder.Build(p);
  const EffectiveProblem& e = builder.effective();
  RC_CLASSIFY(e.unreachable_axes != 0, "axis unreachable");
  bool best_effort = false;
  for (const RegisteredAllocator& entry : reference::AllAllocators().entries()) {
    auto allocator = entry.create();
    Solution s;
    const Status status = allocator->allocate(p, &s);
    if (AllFailed(p)) {
      RC_ASSERT(status == Status::kInvalidInput);
      continue;
    }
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
    // The status agrees with the achieved τ, recomputed here from the model B:
    // exact ⇒ ‖Bu − τ‖∞ within 2× the allocator's declared tolerance (demand_tolerance ·
    // force_scale); best-effort ⇒ outside half of it.
    const double miss = (builder.model_B() * s.u - p.tau).lpNorm<Eigen::Infinity>();
    const double tolerance = entry.traits.demand_tolerance * e.force_scale;
    if (status == Status::kExact) RC_ASSERT(miss <= 2.0 * tolerance);
    if (status == Status::kBestEffort) RC_ASSERT(miss > 0.5 * tolerance);
    best_effort = best_effort || status == Status::kBestEffort;
  }
  RC_CLASSIFY(best_effort, "some allocator best-effort");
}

RC_GTEST_PROP(Conformance, ARejectedCallLeavesTheSolutionAndStateAsTheyWere, ()) {
  Problem p = GenerateProblem();
  GenerateDemand(p, *rc::gen::arbitrary<bool>());
  RC_PRE(!AllFailed(p));
  Problem broken = p;
  const int which = *rc::gen::inRange(0, 4);
  if (which == 0) broken.tau[0] = std::numeric_limits<double>::quiet_NaN();
  if (which == 1) broken.lower[0] = broken.upper[0] + 1.0;
  if (which == 2) broken.B(0, 0) = std::numeric_limits<double>::infinity();
  if (which == 3) broken.gamma = -1.0;
  // Two instances with the same history, except that `rejecting` also sees the broken
  // problem in between: their answers must agree bit for bit.
  for (const RegisteredAllocator& entry : reference::AllAllocators().entries()) {
    auto rejecting = entry.create();
    auto undisturbed = entry.create();
    Solution first, rejected, after, reference_first, reference_after;
    rejecting->allocate(p, &first);
    undisturbed->allocate(p, &reference_first);
    RC_LOG() << entry.name << ": " << ToString(first.status) << ", " << first.message() << "\n";
    if (first.status == Status::kNumericalFailure) RC_LOG() << reference::ProblemToJson(p).dump() << "\n";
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

}  // namespace
}  // namespace ftalloc
