// Running the property suites: the soak mode's RC_PARAMS, the allocators under test, GoogleTest.
#pragma once

#include <string>
#include <vector>

namespace ftalloc::proptest {

// Runs every registered property (filtered by argv's GoogleTest flags) on the allocators under
// test (under_test.h); `judged_by_default` replaces "every registered allocator" when
// FTALLOC_TEST_ALLOCATORS is unset. 0 when all hold, 1 when one fails, 2 when the selection fails.
int RunPropertySuites(int argc, char** argv, const std::vector<std::string>& judged_by_default = {});

}  // namespace ftalloc::proptest
