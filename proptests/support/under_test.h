// The allocators the property suites judge: every one registered in reference::AllAllocators()
// together with the plugins of FTALLOC_PLUGINS (docs/plugins.md), or only those
// FTALLOC_TEST_ALLOCATORS names (comma-separated). The exact suites judge those of them that
// claim a problem class (AllocatorTraits::solves), so a plugin that claims WLS meets the
// long-double oracle as the built-ins do. Reference allocators a property solves with (the SLS
// answer that classifies a case, say) are taken from the registry by name, not from here.
#pragma once

#include <functional>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "ftalloc/registry.h"

namespace ftalloc::proptest {

using AllocatorList = std::vector<std::reference_wrapper<const RegisteredAllocator>>;

// Loads the plugins and resolves the names; `judged_by_default` (when not empty) replaces
// "every registered allocator" while FTALLOC_TEST_ALLOCATORS is unset. A selection other than
// every allocator is printed with each one's claim. False with the reason (the run exits 2).
bool PrepareAllocatorsUnderTest(const std::vector<std::string>& judged_by_default, std::string* error);

// In registration order; valid after PrepareAllocatorsUnderTest().
const AllocatorList& AllocatorsUnderTest();

// Whether `name` is among them: properties of one built-in allocator (its multipliers, the
// paper's two-stage method) run only when it is.
bool IsUnderTest(std::string_view name);

// Which rounding an exact suite judges: float's (traits.epsilon = ε_float, the "-f32" twins,
// exact_float_properties.cpp) or any other, double's or an iterative solver's stopping tolerance.
enum class Precision { kDouble, kFloat };

// The allocators under test that claim one of `classes`, in `precision`; `warm_start` true
// keeps only those that claim a warm start.
AllocatorList ClaimingAllocators(std::initializer_list<ProblemClass> classes, Precision precision,
                                 bool warm_start = false);

// How much looser than double's rounding an allocator's answers are: traits.epsilon / ε_double,
// at least 1 (OSQP's stopping tolerance 1e-6 gives 4.5e9). The exact suites' tolerances,
// written for double solvers, are multiplied by it.
double LoosenessOverDouble(const AllocatorTraits& traits);

// A cold built-in solver of `solves` (kWls or kMinNorm), the reference a warm claimer is
// compared with.
const RegisteredAllocator& ColdReference(ProblemClass solves);

}  // namespace ftalloc::proptest
