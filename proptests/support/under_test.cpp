#include "under_test.h"

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <limits>

#include "ftalloc/reference/all_allocators.h"
#include "plugin_host.h"

namespace ftalloc::proptest {
namespace {

AllocatorList& List() {
  static AllocatorList list;
  return list;
}

constexpr double kDoubleEpsilon = std::numeric_limits<double>::epsilon();
constexpr double kFloatEpsilon = std::numeric_limits<float>::epsilon();

// "judging my-wls (wls in double: the exact suites too), …" on stderr, so a run says which
// properties applied to whom.
void PrintClaims() {
  std::cerr << "judging";
  const char* separator = " ";
  for (const RegisteredAllocator& entry : List()) {
    const AllocatorTraits& t = entry.traits;
    std::cerr << separator << entry.name << " (" << ToString(t.solves);
    if (t.solves != ProblemClass::kHeuristic)
      std::cerr << " in " << (t.epsilon == kFloatEpsilon ? "float" : "double") << ": the exact suites too";
    if (t.warm_start) std::cerr << "; warm start";
    std::cerr << ")";
    separator = ", ";
  }
  std::cerr << "\n";
}

}  // namespace

bool PrepareAllocatorsUnderTest(const std::vector<std::string>& judged_by_default, std::string* error) {
  Registry& registry = reference::AllAllocators();
  std::vector<const RegisteredAllocator*> selected;
  if (!plugins::LoadPluginsFromEnvironment(registry, error) ||
      !plugins::SelectAllocatorsUnderTest(registry, &selected, error))
    return false;
  const char* named = std::getenv("FTALLOC_TEST_ALLOCATORS");
  if ((named == nullptr || *named == '\0') && !judged_by_default.empty()) {
    selected.clear();
    for (const std::string& name : judged_by_default) selected.push_back(registry.Find(name));
  }
  List().clear();
  for (const RegisteredAllocator* entry : selected) List().push_back(*entry);
  if (selected.size() != registry.entries().size()) PrintClaims();
  return true;
}

const AllocatorList& AllocatorsUnderTest() { return List(); }

bool IsUnderTest(std::string_view name) {
  const AllocatorList& list = AllocatorsUnderTest();
  return std::any_of(list.begin(), list.end(), [&](const RegisteredAllocator& entry) { return entry.name == name; });
}

AllocatorList ClaimingAllocators(std::initializer_list<ProblemClass> classes, Precision precision, bool warm_start) {
  AllocatorList claiming;
  for (const RegisteredAllocator& entry : AllocatorsUnderTest()) {
    const AllocatorTraits& traits = entry.traits;
    const bool in_class = std::find(classes.begin(), classes.end(), traits.solves) != classes.end();
    const bool in_precision = (traits.epsilon == kFloatEpsilon) == (precision == Precision::kFloat);
    if (in_class && in_precision && (!warm_start || traits.warm_start)) claiming.push_back(entry);
  }
  return claiming;
}

double LoosenessOverDouble(const AllocatorTraits& traits) { return std::max(1.0, traits.epsilon / kDoubleEpsilon); }

const RegisteredAllocator& ColdReference(ProblemClass solves) {
  const RegisteredAllocator* entry =
      reference::AllAllocators().Find(solves == ProblemClass::kWls ? "active-set-wls" : "active-set-min-norm");
  if (entry == nullptr) std::abort();  // built in: the registry always holds both
  return *entry;
}

}  // namespace ftalloc::proptest
