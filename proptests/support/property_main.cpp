// main() of the property suites. ctest runs each property with RC_PARAMS="max_success=
// FTALLOC_PROPERTY_CASES seed=20261213" (proptests/CMakeLists.txt). Soak mode:
//   FTALLOC_SOAK_CASES=100000 [FTALLOC_SOAK_SEED=…] ctest --preset release -R '^(Conformance|Exact|Metamorphic|WarmStart|FloatTwins)'
// replaces that with max_success=FTALLOC_SOAK_CASES and the given seed (a fresh random one
// otherwise; rapidcheck prints it as "Using configuration: seed=…"). FTALLOC_PLUGINS and
// FTALLOC_TEST_ALLOCATORS choose the allocators judged (under_test.h).
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <string>

#include "under_test.h"

int main(int argc, char** argv) {
  const char* soak = std::getenv("FTALLOC_SOAK_CASES");
  if (soak != nullptr && *soak != '\0') {
    std::string params = std::string("max_success=") + soak;
    const char* seed = std::getenv("FTALLOC_SOAK_SEED");
    if (seed != nullptr && *seed != '\0') params += std::string(" seed=") + seed;
    setenv("RC_PARAMS", params.c_str(), 1);  // read by rapidcheck on its first property
    std::cerr << "soak mode: RC_PARAMS=\"" << params << "\"\n";
  }
  std::string error;
  if (!ftalloc::proptest::PrepareAllocatorsUnderTest(&error)) {
    std::cerr << error << "\n";
    return 2;
  }
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
