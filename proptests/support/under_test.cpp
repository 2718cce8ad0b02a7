#include "under_test.h"

#include "ftalloc/reference/all_allocators.h"
#include "plugin_host.h"

namespace ftalloc::proptest {
namespace {

AllocatorList& List() {
  static AllocatorList list;
  return list;
}

}  // namespace

bool PrepareAllocatorsUnderTest(std::string* error) {
  Registry& registry = reference::AllAllocators();
  std::vector<const RegisteredAllocator*> selected;
  if (!plugins::LoadPluginsFromEnvironment(registry, error) ||
      !plugins::SelectAllocatorsUnderTest(registry, &selected, error))
    return false;
  List().clear();
  for (const RegisteredAllocator* entry : selected) List().push_back(*entry);
  return true;
}

const AllocatorList& AllocatorsUnderTest() { return List(); }

}  // namespace ftalloc::proptest
