#include "under_test.h"

#include <cstdlib>
#include <sstream>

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
  if (!plugins::LoadPluginsFromEnvironment(registry, error)) return false;
  AllocatorList& list = List();
  list.clear();
  const char* names = std::getenv("FTALLOC_TEST_ALLOCATORS");
  if (names == nullptr || *names == '\0') {
    for (const RegisteredAllocator& entry : registry.entries()) list.push_back(entry);
    return true;
  }
  std::istringstream in(names);
  for (std::string name; std::getline(in, name, ',');) {
    if (name.empty()) continue;
    const RegisteredAllocator* entry = registry.Find(name);
    if (entry == nullptr) {
      *error = "FTALLOC_TEST_ALLOCATORS: unknown allocator '" + name + "' (FTALLOC_PLUGINS loads a plugin's)";
      return false;
    }
    list.push_back(*entry);
  }
  return true;
}

const AllocatorList& AllocatorsUnderTest() { return List(); }

}  // namespace ftalloc::proptest
