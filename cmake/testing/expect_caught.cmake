# ctest driver of ftalloc_add_allocator_tests(... EXPECT_CAUGHT): a property suite run on an
# allocator that is wrong on purpose must fail, print the shrunk counterexample (rapidcheck's
# "Falsifiable after …") and leave it as kept-case JSON; `<program> --replay` then solves it
# again, and when the suite saw a plugin defect (outside the bounds, NaN) the replay must
# report it too (exit 3). Passes only when the suite catches the allocator.
# Inputs: -DPROGRAM (property_suites, or a test program linking ftalloc::testing) -DSUITES
#         (FTALLOC_TEST_SUITES) -DALLOCATORS (comma-separated) -DWORK_DIR -DCASES -DSEED
#         [-DPLUGIN] [-DDATA_DIR]
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(environment "FTALLOC_TEST_ALLOCATORS=${ALLOCATORS}" "FTALLOC_TEST_SUITES=${SUITES}" "FTALLOC_REGRESSION_DIR=${WORK_DIR}"
                "RC_PARAMS=max_success=${CASES} seed=${SEED}")
if(PLUGIN)
  list(APPEND environment "FTALLOC_PLUGINS=${PLUGIN}")
endif()
if(DATA_DIR)
  list(APPEND environment "FTALLOC_DATA_DIR=${DATA_DIR}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env ${environment} "${PROGRAM}"
                RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(result EQUAL 0)
  message(FATAL_ERROR "${PROGRAM} (${SUITES}) passed ${ALLOCATORS}, which it should have caught:\n${out}")
endif()
if(NOT out MATCHES "Falsifiable after [0-9]+ tests and [0-9]+ shrinks" OR NOT out MATCHES "counterexample written to")
  message(FATAL_ERROR "${PROGRAM} (${SUITES}) failed without a shrunk counterexample:\n${out}\n${err}")
endif()
file(GLOB kept "${WORK_DIR}/*.json")
list(LENGTH kept kept_count)
if(kept_count EQUAL 0)
  message(FATAL_ERROR "no counterexample file in ${WORK_DIR}:\n${out}")
endif()
list(GET kept 0 first)
execute_process(COMMAND ${CMAKE_COMMAND} -E env ${environment} "${PROGRAM}" --replay "${first}"
                RESULT_VARIABLE replay OUTPUT_VARIABLE replay_out ERROR_VARIABLE replay_err)
if(out MATCHES "plugin defect" AND NOT replay EQUAL 3)
  message(FATAL_ERROR "replaying ${first} gave exit ${replay}, not 3 (the plugin's defect):\n${replay_out}\n${replay_err}")
endif()
if(NOT out MATCHES "plugin defect" AND NOT replay EQUAL 0)
  message(FATAL_ERROR "replaying ${first} gave exit ${replay}:\n${replay_out}\n${replay_err}")
endif()
string(REGEX MATCHALL "Falsifiable[^\n]*" summaries "${out}")
list(LENGTH summaries failed)
message(STATUS "caught by ${failed} propert(ies); counterexamples in ${WORK_DIR}; replayed: exit ${replay}")
message(STATUS "${out}")
