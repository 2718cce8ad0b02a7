# Property-based suites (rapidcheck + GoogleTest). RC_PARAMS bounds the cases CI runs; set
# FTALLOC_SOAK_CASES to run many more (e.g. FTALLOC_SOAK_CASES=100000 ctest -R property).
set(FTALLOC_PROPERTY_CASES 300 CACHE STRING "rapidcheck cases per property in ctest")
foreach(suite conformance_properties exact_properties)
  add_executable(${suite} ${suite}.cpp)
  target_link_libraries(${suite} PRIVATE ftalloc::reference rapidcheck rapidcheck_gtest GTest::gtest_main)
  gtest_discover_tests(${suite} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "RC_PARAMS=max_success=${FTALLOC_PROPERTY_CASES} seed=20261213")
endforeach()
