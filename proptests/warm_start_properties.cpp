// Warm starts against cold starts and float against double, on generated control-loop
// trajectories (trajectory.h) over every family of generators.h, faults included: demand
// drifts and jumps, zero demands and health changes between cycles. What a warm allocator
// keeps between calls must not change its answer: each cycle's answer is compared with a
// fresh instance of the same allocator (answer_agreement.h). A float32 allocator answers as
// its double twin does, within its declared tolerances, wherever float resolves the problem
// (FloatResolvable, float_tolerance.h).
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <initializer_list>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "answer_agreement.h"
#include "counterexample.h"
#include "under_test.h"
#include "ftalloc/reference/all_allocators.h"
#include "trajectory.h"

namespace ftalloc::proptest {
namespace {

std::vector<const RegisteredAllocator*> WarmAllocators() {
  std::vector<const RegisteredAllocator*> warm;
  for (const RegisteredAllocator& entry : AllocatorsUnderTest()) {
    if (entry.traits.warm_start) warm.push_back(&entry);
  }
  return warm;
}

// "<name>-f32" → the registered "<name>", or nullptr.
const RegisteredAllocator* DoubleTwin(const RegisteredAllocator& entry) {
  constexpr std::string_view kSuffix = "-f32";
  const std::string_view name = entry.name;
  if (name.size() <= kSuffix.size() || name.substr(name.size() - kSuffix.size()) != kSuffix) return nullptr;
  return reference::AllAllocators().Find(std::string(name.substr(0, name.size() - kSuffix.size())));
}

void AssertAgree(const Problem& p, ProblemClass solves, const reference::NamedAnswer& a,
                 const reference::NamedAnswer& b) {
  std::ostringstream log;
  const std::string disagreement = reference::Disagreement(p, solves, a, b, log);
  RC_LOG() << log.str() << (disagreement.empty() ? "" : "  disagree: " + disagreement + "\n");
  RC_ASSERT(disagreement.empty());
}

bool Resolvable(const Problem& p) {
  EffectiveProblemBuilder builder;
  builder.Build(p);
  return reference::FloatResolvable(builder.effective());
}

FTALLOC_PROPERTY(WarmStart, EveryWarmAllocatorAnswersAsAFreshInstanceThroughJumpsZerosAndFaults) {
  GeneratedProblem g = GenerateProblem();
  RC_PRE(!AllFailed(g.problem));
  const int cycles = Pick(2, 10);
  std::vector<Problem> trajectory{g.problem};
  std::vector<std::string> changes{g.origin + ", " + ToString(g.demand) + " demand"};
  for (int k = 1; k < cycles; ++k) {
    Problem next = trajectory.back();
    const CycleChange change = AnyCycleChange();
    changes.push_back(NextCycle(next, change));
    RC_TAG(ToString(change));
    trajectory.push_back(std::move(next));
  }
  for (const Problem& p : trajectory) Keep(p);
  for (const RegisteredAllocator* entry : WarmAllocators()) {
    auto warm = entry->create();
    for (std::size_t k = 0; k < trajectory.size(); ++k) {
      Solution w, c;
      warm->allocate(trajectory[k], &w);
      entry->create()->allocate(trajectory[k], &c);
      RC_LOG() << entry->name << " cycle " << k << " (" << changes[k] << "):\n";
      AssertAgree(trajectory[k], entry->traits.solves, {"warm", entry->traits, w}, {"cold", entry->traits, c});
    }
  }
}

// Cold float32 allocators of the given classes on single problems, warm ones along a
// trajectory, against the double twin's cold answer.
void FloatAnswersAsDouble(std::initializer_list<ProblemClass> classes) {
  GeneratedProblem g = GenerateProblem();
  RC_PRE(!AllFailed(g.problem));
  std::vector<Problem> trajectory{g.problem};
  const int cycles = Pick(1, 6);
  for (int k = 1; k < cycles; ++k) {
    Problem next = trajectory.back();
    NextCycle(next, *rc::gen::element(CycleChange::kDrift, CycleChange::kJump, CycleChange::kZero));
    trajectory.push_back(std::move(next));
  }
  RC_LOG() << g.origin << ", " << ToString(g.demand) << " demand\n";
  const bool resolvable = Resolvable(g.problem);
  RC_CLASSIFY(!resolvable, "beyond float32: not compared");
  if (!resolvable) return;
  for (const Problem& p : trajectory) Keep(p);
  for (const RegisteredAllocator& entry : AllocatorsUnderTest()) {
    const RegisteredAllocator* twin = DoubleTwin(entry);
    if (twin == nullptr || std::find(classes.begin(), classes.end(), entry.traits.solves) == classes.end()) continue;
    auto allocator = entry.create();
    const std::size_t steps = entry.traits.warm_start ? trajectory.size() : 1;
    for (std::size_t k = 0; k < steps; ++k) {
      Solution f, d;
      allocator->allocate(trajectory[k], &f);
      twin->create()->allocate(trajectory[k], &d);
      RC_LOG() << entry.name << " against " << twin->name << ", cycle " << k << ":\n";
      AssertAgree(trajectory[k], entry.traits.solves, {"float", entry.traits, f}, {"double", twin->traits, d});
    }
  }
}

// (Heuristics claim no optimum: a rounding can flip one of their bound decisions.)
FTALLOC_PROPERTY(FloatTwins, EveryFloatWlsAllocatorAnswersAsItsDoubleTwinWhereFloatResolvesTheProblem) {
  FloatAnswersAsDouble({ProblemClass::kWls});
}
// DISABLED_ on an open defect: the float MIN-NORM/SLS best-effort command can lie far from
// double's while τ* agrees (data/regressions/min_norm_f32_best_effort_command_apart_from_double_*).
FTALLOC_PROPERTY(FloatTwins, DISABLED_EveryFloatMinNormAndSlsAllocatorAnswersAsItsDoubleTwinWhereFloatResolvesTheProblem) {
  FloatAnswersAsDouble({ProblemClass::kMinNorm, ProblemClass::kSls});
}

}  // namespace
}  // namespace ftalloc::proptest
