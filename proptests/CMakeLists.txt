# Property-based suites (rapidcheck + GoogleTest). ctest runs FTALLOC_PROPERTY_CASES cases per
# property from seed 20261213; FTALLOC_SOAK_CASES=N at run time runs N instead, from
# FTALLOC_SOAK_SEED or a random seed (property_main.cpp). A failing case, shrunk, is written to
# $FTALLOC_REGRESSION_DIR (default ${CMAKE_CURRENT_BINARY_DIR}/counterexamples) as a
# regression file (counterexample.h); scripts/keep-counterexample.sh moves it to data/regressions.
# scripts/soak.sh is the soak job: a fresh seed per run, recorded in its log (README, "Soak").
# 300 in release (about 11 s for the suites); the asan preset sets 100 (Debug + ASan runs
# the same code 10-30x slower).
set(FTALLOC_PROPERTY_CASES 300 CACHE STRING "rapidcheck cases per property in ctest")
add_library(ftalloc_proptest_main OBJECT support/property_main.cpp)
target_link_libraries(ftalloc_proptest_main PRIVATE GTest::gtest)
foreach(suite azimuth_properties conformance_properties exact_demand_properties exact_float_properties exact_kkt_properties
              exact_oracle_properties exact_warm_start_properties metamorphic_properties
              prioritized_properties warm_start_properties weight_properties)
  add_executable(${suite} ${suite}.cpp)
  target_link_libraries(${suite} PRIVATE ftalloc_proptest_main ftalloc::reference rapidcheck rapidcheck_gtest GTest::gtest)
  # random_problems.h: the test support's independent fault model (ModelB, AdjustedBounds).
  # float_tolerance.h: the float32-vs-double tolerances the vehicle and regression suites use.
  target_include_directories(${suite} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support
                             ${PROJECT_SOURCE_DIR}/algorithms/tests/support
                             ${PROJECT_SOURCE_DIR}/reference/tests)
  target_compile_definitions(${suite} PRIVATE FTALLOC_COUNTEREXAMPLE_DIR="${CMAKE_CURRENT_BINARY_DIR}/counterexamples")
  gtest_discover_tests(${suite} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "RC_PARAMS=max_success=${FTALLOC_PROPERTY_CASES} seed=20261213")
endforeach()
# The allocators' private headers, found by name (the prioritized allocator's options).
target_include_directories(prioritized_properties PRIVATE ${PROJECT_SOURCE_DIR}/algorithms/src/prioritized
                           ${PROJECT_SOURCE_DIR}/algorithms/src/heuristics)
