// The test program: ftalloc's property suites on this project's allocators, linked in
// (ftalloc/testing.h). `my_allocator_tests --gtest_filter=Conformance.*` runs one suite,
// `my_allocator_tests --replay <counterexample.json>` solves a kept case again.
#include "ftalloc/testing.h"

extern "C" int ftalloc_plugin_register(int abi_version, ftalloc_plugin_host* host);  // my_allocators.cpp

int main(int argc, char** argv) { return ftalloc_testing_main(argc, argv, ftalloc_plugin_register); }
