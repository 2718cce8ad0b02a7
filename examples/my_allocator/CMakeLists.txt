# A team's own allocator, outside ftalloc: built against the installed package, property-tested
# and benchmarked by its test kit (find_package(ftalloc COMPONENTS testing)). The plugin library
# holds two allocators: a sound one, and one broken on purpose that the kit must catch.
#
#   cmake -S examples/my_allocator -B build/example -DCMAKE_PREFIX_PATH=<ftalloc's install prefix>
#   cmake --build build/example && ctest --test-dir build/example
cmake_minimum_required(VERSION 3.25)
project(my_allocator LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(ftalloc 0.1 REQUIRED COMPONENTS testing)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_library(my_allocators MODULE my_allocators.cpp)
target_link_libraries(my_allocators PRIVATE ftalloc::plugin_api Eigen3::Eigen)

enable_testing()
# The property suites on the sound allocator: every case must pass.
ftalloc_add_allocator_tests(TARGET my_allocators ALLOCATORS my-redistributed-allocation
                            SUITES conformance metamorphic CASES 300)
# The broken one leaves its bounds when an actuator fails: passes only when the kit catches it.
ftalloc_add_allocator_tests(TARGET my_allocators ALLOCATORS my-broken-allocation NAME broken
                            SUITES conformance EXPECT_CAUGHT)
# Latency (short mode) and the gate's instruction counts for the sound one.
ftalloc_add_allocator_benchmarks(TARGET my_allocators ALLOCATORS my-redistributed-allocation)
