// Soak mode:
//   FTALLOC_SOAK_CASES=100000 [FTALLOC_SOAK_SEED=…] ctest --preset release -R '^(Conformance|Exact|Metamorphic|WarmStart|FloatTwins)'
// replaces ctest's RC_PARAMS (proptests/CMakeLists.txt) with max_success=FTALLOC_SOAK_CASES and
// the given seed (a fresh random one otherwise; rapidcheck prints it as "Using configuration:
// seed=…").
#include "suite_runner.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>

#include "under_test.h"

namespace ftalloc::proptest {

int RunPropertySuites(int argc, char** argv, const std::vector<std::string>& judged_by_default) {
  const char* soak = std::getenv("FTALLOC_SOAK_CASES");
  if (soak != nullptr && *soak != '\0') {
    std::string params = std::string("max_success=") + soak;
    const char* seed = std::getenv("FTALLOC_SOAK_SEED");
    if (seed != nullptr && *seed != '\0') params += std::string(" seed=") + seed;
    setenv("RC_PARAMS", params.c_str(), 1);  // read by rapidcheck on its first property
    std::cerr << "soak mode: RC_PARAMS=\"" << params << "\"\n";
  }
  std::string error;
  if (!PrepareAllocatorsUnderTest(judged_by_default, &error)) {
    std::cerr << error << "\n";
    return 2;
  }
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS() == 0 ? 0 : 1;
}

}  // namespace ftalloc::proptest
