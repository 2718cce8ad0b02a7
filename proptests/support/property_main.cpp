// main() of ftalloc's property suites. ctest runs each property with RC_PARAMS="max_success=
// FTALLOC_PROPERTY_CASES seed=20261213" (proptests/CMakeLists.txt); FTALLOC_SOAK_CASES runs
// more (suite_runner.cpp). FTALLOC_PLUGINS and FTALLOC_TEST_ALLOCATORS choose the allocators
// judged (under_test.h).
#include "suite_runner.h"

int main(int argc, char** argv) { return ftalloc::proptest::RunPropertySuites(argc, argv); }
