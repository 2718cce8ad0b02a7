# Property-based suites (rapidcheck + GoogleTest). ctest runs FTALLOC_PROPERTY_CASES cases per
# property from seed 20261213; FTALLOC_SOAK_CASES=N at run time runs N instead, from
# FTALLOC_SOAK_SEED or a random seed (property_main.cpp). A failing case, shrunk, is written to
# $FTALLOC_REGRESSION_DIR (default ${CMAKE_CURRENT_BINARY_DIR}/counterexamples) as a
# regression file (counterexample.h); scripts/keep-counterexample.sh moves it to data/regressions.
# scripts/soak.sh is the soak job: a fresh seed per run, recorded in its log (README, "Soak").
# 300 in release (about 11 s for the suites); the asan preset sets 100 (Debug + ASan runs
# the same code 10-30x slower).
set(FTALLOC_PROPERTY_CASES 300 CACHE STRING "rapidcheck cases per property in ctest")
add_library(ftalloc_proptest_main OBJECT support/property_main.cpp support/under_test.cpp)
target_link_libraries(ftalloc_proptest_main PUBLIC ftalloc::reference ftalloc::plugin_host PRIVATE GTest::gtest)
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

# The suites judge plugin allocators (FTALLOC_PLUGINS, FTALLOC_TEST_ALLOCATORS; under_test.h):
# the sound C plugin of c_abi/tests passes the conformance and metamorphic suites, and the
# broken one, which leaves its bounds when an actuator fails, is caught with its counterexample.
add_test(NAME plugin_suites.sound_plugin_conforms COMMAND conformance_properties)
add_test(NAME plugin_suites.sound_plugin_metamorphic COMMAND metamorphic_properties)
set_tests_properties(plugin_suites.sound_plugin_conforms plugin_suites.sound_plugin_metamorphic PROPERTIES
  ENVIRONMENT "FTALLOC_PLUGINS=$<TARGET_FILE:ftalloc_test_redistributed_plugin>;FTALLOC_TEST_ALLOCATORS=c-redistributed-pseudo-inverse;RC_PARAMS=max_success=${FTALLOC_PROPERTY_CASES} seed=20261213;FTALLOC_REGRESSION_DIR=${CMAKE_CURRENT_BINARY_DIR}/plugin_counterexamples")
add_test(NAME plugin_suites.broken_plugin_is_caught
  COMMAND ${CMAKE_COMMAND} -DSUITE=$<TARGET_FILE:conformance_properties> -DFTALLOC=$<TARGET_FILE:ftalloc>
          -DPLUGIN=$<TARGET_FILE:ftalloc_test_broken_plugin> -DALLOCATORS=broken-leaves-bounds
          -DCASES=${FTALLOC_PROPERTY_CASES} -DSEED=20261213
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/broken_plugin_caught
          -P ${PROJECT_SOURCE_DIR}/cmake/testing/expect_caught.cmake)
