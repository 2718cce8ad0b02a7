# Property-based suites (rapidcheck + GoogleTest). ctest runs FTALLOC_PROPERTY_CASES cases per
# property from seed 20261213; FTALLOC_SOAK_CASES=N at run time runs N instead, from
# FTALLOC_SOAK_SEED or a random seed (property_main.cpp). A failing case, shrunk, is written to
# $FTALLOC_REGRESSION_DIR (default ${CMAKE_CURRENT_BINARY_DIR}/counterexamples) as a
# regression file (counterexample.h); scripts/keep-counterexample.sh moves it to data/regressions.
# scripts/soak.sh is the soak job: a fresh seed per run, recorded in its log (README, "Soak").
# 300 in release (about 11 s for the suites); the asan preset sets 100 (Debug + ASan runs
# the same code 10-30x slower).
set(FTALLOC_PROPERTY_CASES 300 CACHE STRING "rapidcheck cases per property in ctest")
# The suites' support: the allocators under test and the runner (support/), shared by the suite
# programs and libftalloc_testing; position-independent for the latter.
add_library(ftalloc_proptest_support OBJECT support/suite_runner.cpp support/under_test.cpp)
target_link_libraries(ftalloc_proptest_support PUBLIC ftalloc::reference ftalloc::plugin_host GTest::gtest)
set(kit_suites conformance_properties metamorphic_properties warm_start_properties weight_properties
               exact_oracle_properties exact_kkt_properties exact_demand_properties
               exact_warm_start_properties exact_float_properties)
foreach(suite azimuth_properties conformance_properties exact_demand_properties exact_float_properties exact_kkt_properties
              exact_oracle_properties exact_warm_start_properties metamorphic_properties
              prioritized_properties warm_start_properties weight_properties)
  add_library(${suite}_cases OBJECT ${suite}.cpp)
  target_link_libraries(${suite}_cases PUBLIC ftalloc::reference rapidcheck rapidcheck_gtest GTest::gtest)
  # random_problems.h: the test support's independent fault model (ModelB, AdjustedBounds).
  # float_tolerance.h: the float32-vs-double tolerances the vehicle and regression suites use.
  target_include_directories(${suite}_cases PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support
                             ${PROJECT_SOURCE_DIR}/algorithms/tests/support
                             ${PROJECT_SOURCE_DIR}/reference/tests)
  target_compile_definitions(${suite}_cases PRIVATE FTALLOC_COUNTEREXAMPLE_DIR="${CMAKE_CURRENT_BINARY_DIR}/counterexamples")
  add_executable(${suite} support/property_main.cpp)
  target_link_libraries(${suite} PRIVATE ${suite}_cases ftalloc_proptest_support)
  gtest_discover_tests(${suite} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "RC_PARAMS=max_success=${FTALLOC_PROPERTY_CASES} seed=20261213")
endforeach()
set_target_properties(ftalloc_proptest_support PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(ftalloc_proptest_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
foreach(suite ${kit_suites})
  set_target_properties(${suite}_cases PROPERTIES POSITION_INDEPENDENT_CODE ON)
endforeach()

# libftalloc_testing.a (ftalloc::testing, include/ftalloc/testing.h): the kit's suites as one
# relocatable object (ld -r) holding them with everything they use — the reference library,
# rapidcheck and GoogleTest, whose Debian archives are not position-independent, so the kit is
# static — and referenced through ftalloc_testing_main alone, so linking it pulls every
# property in. A test program links it and the shared libraries below; `property_suites`, the
# program the kit installs for plugins, is that archive with main().
add_library(ftalloc_testing_entry OBJECT testing/ftalloc_testing.cpp testing/replay.cpp)
target_include_directories(ftalloc_testing_entry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ftalloc_testing_entry PRIVATE ftalloc_proptest_support)
set(kit_objects $<TARGET_OBJECTS:ftalloc_testing_entry> $<TARGET_OBJECTS:ftalloc_proptest_support>)
foreach(suite ${kit_suites})
  list(APPEND kit_objects $<TARGET_OBJECTS:${suite}_cases>)
endforeach()
set(kit_archives ftalloc_reference ftalloc_plugin_host ftalloc_ceres ftalloc_algorithms ftalloc_allocation_counter
                 rapidcheck GTest::gtest)
set(kit_archive_files "")
foreach(archive ${kit_archives})
  list(APPEND kit_archive_files $<TARGET_FILE:${archive}>)
endforeach()
set(kit_library ${CMAKE_CURRENT_BINARY_DIR}/libftalloc_testing.a)
add_custom_command(OUTPUT ${kit_library}
  COMMAND ${CMAKE_LINKER} -r --undefined=ftalloc_allocation_counter_anchor -o ftalloc_testing.o ${kit_objects}
          --start-group ${kit_archive_files} --end-group
  COMMAND ${CMAKE_COMMAND} -E rm -f ${kit_library}
  COMMAND ${CMAKE_AR} qc ${kit_library} ftalloc_testing.o
  DEPENDS ${kit_objects} ${kit_archives}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} COMMAND_EXPAND_LISTS VERBATIM
  COMMENT "Linking the test kit's archive libftalloc_testing.a")
add_custom_target(ftalloc_testing_archive DEPENDS ${kit_library})
# The shared libraries the archive's code calls: the Ceres bridge (Ceres inside), CSDP, zstd.
set(kit_link_libraries ftalloc_ceres_bridge CSDP::CSDP ${CMAKE_DL_LIBS} Threads::Threads)
if(TARGET PkgConfig::ZSTD)
  list(APPEND kit_link_libraries PkgConfig::ZSTD)
endif()
add_library(ftalloc_testing STATIC IMPORTED GLOBAL)
add_library(ftalloc::testing ALIAS ftalloc_testing)
set_target_properties(ftalloc_testing PROPERTIES IMPORTED_LOCATION ${kit_library}
  IMPORTED_LINK_INTERFACE_LANGUAGES CXX INTERFACE_INCLUDE_DIRECTORIES "${CMAKE_CURRENT_SOURCE_DIR}/include"
  INTERFACE_LINK_LIBRARIES "ftalloc::plugin_api;${kit_link_libraries}")
add_dependencies(ftalloc_testing ftalloc_testing_archive)
add_executable(property_suites testing/property_suites_main.cpp)
target_link_libraries(property_suites PRIVATE ftalloc::testing)

# The allocators' private headers, found by name (the prioritized allocator's options).
target_include_directories(prioritized_properties_cases PRIVATE ${PROJECT_SOURCE_DIR}/algorithms/src/prioritized
                           ${PROJECT_SOURCE_DIR}/algorithms/src/heuristics)

# The suites judge allocators from outside (under_test.h): plugins loaded by property_suites
# (FTALLOC_PLUGINS), and a C test program that links ftalloc::testing with its own registration.
# The sound C plugin of c_abi/tests passes the conformance and metamorphic suites; the example's
# WLS plugin (examples/my_allocator/my_wls.cpp), which claims WLS, passes the exact suites; the
# broken ones — leaving the bounds when an actuator fails, never releasing a bound — are caught
# with their counterexamples (expect_caught.cmake).
add_library(ftalloc_example_wls_plugin MODULE ${PROJECT_SOURCE_DIR}/examples/my_allocator/my_wls.cpp)
target_link_libraries(ftalloc_example_wls_plugin PRIVATE ftalloc::plugin_api Eigen3::Eigen)
add_executable(testing_kit_program testing/tests/kit_program.c ${PROJECT_SOURCE_DIR}/c_abi/tests/plugins/redistributed_plugin.c)
set_target_properties(testing_kit_program PROPERTIES C_STANDARD 99)
target_link_libraries(testing_kit_program PRIVATE ftalloc::testing ftalloc_test_c_pseudo_inverse m)
set(kit_environment "RC_PARAMS=max_success=${FTALLOC_PROPERTY_CASES} seed=20261213")
function(add_kit_test name suites allocators)
  cmake_parse_arguments(PARSE_ARGV 3 ARG "" "PROGRAM;PLUGIN" "")
  add_test(NAME ${name} COMMAND ${ARG_PROGRAM})
  set(environment "${kit_environment}" "FTALLOC_TEST_SUITES=${suites}" "FTALLOC_REGRESSION_DIR=${CMAKE_CURRENT_BINARY_DIR}/kit_counterexamples/${name}")
  if(allocators)  # else the program's own registrations (ftalloc_testing_main's default)
    list(APPEND environment "FTALLOC_TEST_ALLOCATORS=${allocators}")
  endif()
  if(ARG_PLUGIN)
    list(APPEND environment "FTALLOC_PLUGINS=${ARG_PLUGIN}")
  endif()
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${environment}")
endfunction()
function(add_kit_caught_test name suites allocators)
  cmake_parse_arguments(PARSE_ARGV 3 ARG "" "PROGRAM;PLUGIN" "")
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=${ARG_PROGRAM} -DSUITES=${suites} -DPLUGIN=${ARG_PLUGIN}
            -DALLOCATORS=${allocators} -DCASES=${FTALLOC_PROPERTY_CASES} -DSEED=20261213
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/kit_counterexamples/${name}
            -P ${PROJECT_SOURCE_DIR}/cmake/testing/expect_caught.cmake)
endfunction()
set(kit_suites_program $<TARGET_FILE:property_suites>)
add_kit_test(plugin_suites.sound_plugin_conforms conformance c-redistributed-pseudo-inverse
             PROGRAM ${kit_suites_program} PLUGIN $<TARGET_FILE:ftalloc_test_redistributed_plugin>)
add_kit_test(plugin_suites.sound_plugin_metamorphic metamorphic c-redistributed-pseudo-inverse
             PROGRAM ${kit_suites_program} PLUGIN $<TARGET_FILE:ftalloc_test_redistributed_plugin>)
add_kit_caught_test(plugin_suites.broken_plugin_is_caught conformance broken-leaves-bounds
                    PROGRAM ${kit_suites_program} PLUGIN $<TARGET_FILE:ftalloc_test_broken_plugin>)
add_kit_test(plugin_suites.claimed_wls_meets_the_exact_suites exact my-wls
             PROGRAM ${kit_suites_program} PLUGIN $<TARGET_FILE:ftalloc_example_wls_plugin>)
add_kit_caught_test(plugin_suites.wls_never_freeing_a_bound_is_caught exact my-wls-never-frees
                    PROGRAM ${kit_suites_program} PLUGIN $<TARGET_FILE:ftalloc_example_wls_plugin>)
add_kit_test(testing_library.program_judges_its_allocator "conformance,metamorphic,warm_start,weight"
             "" PROGRAM $<TARGET_FILE:testing_kit_program>)
