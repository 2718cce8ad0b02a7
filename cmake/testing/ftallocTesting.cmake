# find_package(ftalloc COMPONENTS testing): ftalloc's property suites and benchmarks for your
# allocators (docs/testing-kit.md). Your allocator enters through the plugin ABI
# (ftalloc/plugin.h), either as a shared library the installed `property_suites` loads, or as a
# registration function linked into your own test program with ftalloc::testing
# (ftalloc/testing.h); the suites judge it as they judge the built-in allocators, its traits
# deciding which properties apply.
#
#   ftalloc_add_allocator_tests(TARGET <plugin library or test program> ALLOCATORS <name>...
#       [CASES 300] [SEED 20261213] [SUITES conformance metamorphic warm_start weight exact]
#       [NAME <test name prefix>] [EXPECT_CAUGHT])
#   ftalloc_add_allocator_benchmarks(TARGET <plugin library> ALLOCATORS <name>...
#       [NAME <test name prefix>] [BASELINE <gate baseline json>])
#
# A failing property leaves its shrunk counterexample as kept-case JSON in
# <build>/ftalloc_counterexamples/<name>/<suite>/; `<program> --replay <file>` (or `ftalloc
# --plugin <lib> solve --allocator <name> <file>`) solves it again. EXPECT_CAUGHT inverts the
# test: it passes only when a suite fails the allocator with a counterexample (for an allocator
# broken on purpose).
include_guard(GLOBAL)
get_filename_component(_ftalloc_prefix "${CMAKE_CURRENT_LIST_DIR}/@FTALLOC_KIT_PREFIX_FROM_CMAKE_DIR@" ABSOLUTE)
set(FTALLOC_KIT_PROGRAM "${_ftalloc_prefix}/@FTALLOC_KIT_PROGRAM@" CACHE INTERNAL "")
set(FTALLOC_KIT_BENCH_DIR "${_ftalloc_prefix}/@FTALLOC_KIT_BENCH_DIR@" CACHE INTERNAL "")
set(FTALLOC_KIT_DATA_DIR "${_ftalloc_prefix}/@FTALLOC_KIT_DATA_DIR@" CACHE INTERNAL "")
set(FTALLOC_KIT_COMMAND "${_ftalloc_prefix}/@FTALLOC_KIT_COMMAND@" CACHE INTERNAL "")
set(FTALLOC_KIT_GATE "${_ftalloc_prefix}/@FTALLOC_KIT_GATE@" CACHE INTERNAL "")
set(FTALLOC_KIT_EXPECT_CAUGHT "${CMAKE_CURRENT_LIST_DIR}/expect_caught.cmake" CACHE INTERNAL "")
set(FTALLOC_KIT_SUITES conformance metamorphic warm_start weight exact CACHE INTERNAL "")
include("${CMAKE_CURRENT_LIST_DIR}/ftallocTestingTargets.cmake")  # ftalloc::testing

function(_ftalloc_kit_common prefix)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "EXPECT_CAUGHT" "TARGET;CASES;SEED;NAME;BASELINE" "ALLOCATORS;SUITES")
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "${prefix}: unknown arguments ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT ARG_TARGET OR NOT ARG_ALLOCATORS)
    message(FATAL_ERROR "${prefix}: TARGET (the plugin library or test program) and ALLOCATORS (their names) are required")
  endif()
  # A test program runs the suites itself; a plugin library is loaded by property_suites.
  set(program "${FTALLOC_KIT_PROGRAM}")
  set(plugin "")
  if(TARGET ${ARG_TARGET})
    get_target_property(type ${ARG_TARGET} TYPE)
    if(type STREQUAL "EXECUTABLE")
      set(program "$<TARGET_FILE:${ARG_TARGET}>")
    else()
      set(plugin "$<TARGET_FILE:${ARG_TARGET}>")
    endif()
  elseif(ARG_TARGET MATCHES "\\.so(\\.[0-9]+)*$")
    set(plugin "${ARG_TARGET}")
  else()
    set(program "${ARG_TARGET}")
  endif()
  list(JOIN ARG_ALLOCATORS "," names)
  if(NOT ARG_NAME)
    list(GET ARG_ALLOCATORS 0 ARG_NAME)
  endif()
  foreach(variable program plugin names)
    set(${variable} "${${variable}}" PARENT_SCOPE)
  endforeach()
  foreach(variable EXPECT_CAUGHT TARGET CASES SEED NAME BASELINE ALLOCATORS SUITES)
    set(ARG_${variable} "${ARG_${variable}}" PARENT_SCOPE)
  endforeach()
endfunction()

function(ftalloc_add_allocator_tests)
  _ftalloc_kit_common(ftalloc_add_allocator_tests ${ARGN})
  if(NOT ARG_CASES)
    set(ARG_CASES 300)
  endif()
  if(NOT ARG_SEED)
    set(ARG_SEED 20261213)
  endif()
  if(NOT ARG_SUITES)
    set(ARG_SUITES ${FTALLOC_KIT_SUITES})
  endif()
  foreach(suite ${ARG_SUITES})
    if(NOT suite IN_LIST FTALLOC_KIT_SUITES)
      message(FATAL_ERROR "ftalloc_add_allocator_tests: SUITES: '${suite}' is not one of ${FTALLOC_KIT_SUITES}")
    endif()
    set(kept "${CMAKE_CURRENT_BINARY_DIR}/ftalloc_counterexamples/${ARG_NAME}/${suite}")
    set(test "ftalloc.${suite}.${ARG_NAME}")
    if(ARG_EXPECT_CAUGHT)
      add_test(NAME ${test}.caught
        COMMAND ${CMAKE_COMMAND} -DPROGRAM=${program} -DSUITES=${suite} -DPLUGIN=${plugin}
                -DALLOCATORS=${names} -DCASES=${ARG_CASES} -DSEED=${ARG_SEED} -DWORK_DIR=${kept}
                -DDATA_DIR=${FTALLOC_KIT_DATA_DIR} -P ${FTALLOC_KIT_EXPECT_CAUGHT})
    else()
      add_test(NAME ${test} COMMAND ${program})
      set(environment "FTALLOC_TEST_ALLOCATORS=${names}" "FTALLOC_TEST_SUITES=${suite}" "RC_PARAMS=max_success=${ARG_CASES} seed=${ARG_SEED}"
                      "FTALLOC_REGRESSION_DIR=${kept}" "FTALLOC_DATA_DIR=${FTALLOC_KIT_DATA_DIR}")
      if(plugin)
        list(APPEND environment "FTALLOC_PLUGINS=${plugin}")
      endif()
      set_tests_properties(${test} PROPERTIES ENVIRONMENT "${environment}")
    endif()
  endforeach()
endfunction()

function(ftalloc_add_allocator_benchmarks)
  _ftalloc_kit_common(ftalloc_add_allocator_benchmarks ${ARGN})
  if(NOT plugin)
    message(FATAL_ERROR "ftalloc_add_allocator_benchmarks: the benchmarks load the allocators as a plugin; TARGET must be its shared library")
  endif()
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  string(REPLACE "," "|" alternatives "${names}")
  file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/ftalloc_benchmarks")
  set(run "${CMAKE_CURRENT_BINARY_DIR}/ftalloc_benchmarks/${ARG_NAME}.json")
  set(test "ftalloc.benchmarks.${ARG_NAME}")
  add_test(NAME ${test}.measure
    COMMAND ${Python3_EXECUTABLE} ${FTALLOC_KIT_GATE} measure --build ${FTALLOC_KIT_BENCH_DIR}
            "--benchmark-filter=^(${alternatives})/" --out ${run})
  set_tests_properties(${test}.measure PROPERTIES FIXTURES_SETUP ${test} ENVIRONMENT
    "FTALLOC_PLUGINS=${plugin};FTALLOC_TEST_ALLOCATORS=${names};FTALLOC_DATA_DIR=${FTALLOC_KIT_DATA_DIR}")
  if(ARG_BASELINE)
    add_test(NAME ${test}.gate
      COMMAND ${Python3_EXECUTABLE} ${FTALLOC_KIT_GATE} compare ${ARG_BASELINE} ${run} --ratios skip --ratio-summary skip)
    set_tests_properties(${test}.gate PROPERTIES FIXTURES_REQUIRED ${test})
  endif()
endfunction()
