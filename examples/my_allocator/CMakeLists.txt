# A team's own allocators, outside ftalloc: built against the installed package, property-tested
# and benchmarked by its test kit (find_package(ftalloc COMPONENTS testing)), both ways the kit
# offers:
#  - my_allocator_tests, a test program that links ftalloc::testing with the allocators of
#    my_allocators.cpp (a sound one, and one broken on purpose that the kit must catch);
#  - my_wls, a plugin library of two WLS allocators that claim the class, judged by the exact
#    suites through the installed property_suites (one never releases a bound: caught).
# The benchmarks load allocators as a plugin: my_allocators is built as one too.
#
#   cmake -S examples/my_allocator -B build/example -DCMAKE_PREFIX_PATH=<ftalloc's install prefix>
#   cmake --build build/example && ctest --test-dir build/example
cmake_minimum_required(VERSION 3.25)
project(my_allocator LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(ftalloc 0.1 REQUIRED COMPONENTS testing)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_executable(my_allocator_tests my_allocator_tests.cpp my_allocators.cpp)
target_link_libraries(my_allocator_tests PRIVATE ftalloc::testing Eigen3::Eigen)
add_library(my_allocators MODULE my_allocators.cpp)
target_link_libraries(my_allocators PRIVATE ftalloc::plugin_api Eigen3::Eigen)
add_library(my_wls MODULE my_wls.cpp)
target_link_libraries(my_wls PRIVATE ftalloc::plugin_api Eigen3::Eigen)

enable_testing()
# The property suites on the sound allocator: every case must pass.
ftalloc_add_allocator_tests(TARGET my_allocator_tests ALLOCATORS my-redistributed-allocation
                            SUITES conformance metamorphic weight CASES 300)
# The broken one leaves its bounds when an actuator fails: passes only when the kit catches it.
ftalloc_add_allocator_tests(TARGET my_allocator_tests ALLOCATORS my-broken-allocation NAME broken
                            SUITES conformance EXPECT_CAUGHT)
# A WLS claim is judged against the long-double oracle, KKT and stationarity (the exact suite).
ftalloc_add_allocator_tests(TARGET my_wls ALLOCATORS my-wls SUITES conformance exact CASES 300)
ftalloc_add_allocator_tests(TARGET my_wls ALLOCATORS my-wls-never-frees NAME never-frees
                            SUITES exact EXPECT_CAUGHT)
# Latency (short mode) and the gate's instruction counts for the sound one.
ftalloc_add_allocator_benchmarks(TARGET my_allocators ALLOCATORS my-redistributed-allocation)
