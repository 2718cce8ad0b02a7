// The allocators the property suites judge: every one registered in reference::AllAllocators()
// together with the plugins of FTALLOC_PLUGINS (docs/plugins.md), or only those
// FTALLOC_TEST_ALLOCATORS names (comma-separated). Reference allocators a property solves with
// (the SLS answer that classifies a case, say) are taken from the registry by name, not from here.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "ftalloc/registry.h"

namespace ftalloc::proptest {

using AllocatorList = std::vector<std::reference_wrapper<const RegisteredAllocator>>;

// Loads the plugins and resolves the names; false with the reason (property_main exits 2).
bool PrepareAllocatorsUnderTest(std::string* error);

// In registration order; valid after PrepareAllocatorsUnderTest().
const AllocatorList& AllocatorsUnderTest();

}  // namespace ftalloc::proptest
