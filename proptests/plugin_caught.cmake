# ctest driver: the conformance suite on a plugin allocator that breaks its bounds must fail,
# print its shrunk counterexample and leave it as a file that `ftalloc --plugin ... solve`
# replays as the plugin's defect (exit 3). Passes only when the suite catches the plugin.
# Inputs: -DSUITE -DFTALLOC -DPLUGIN -DALLOCATOR -DWORK_DIR
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env "FTALLOC_PLUGINS=${PLUGIN}" "FTALLOC_TEST_ALLOCATORS=${ALLOCATOR}"
          "FTALLOC_REGRESSION_DIR=${WORK_DIR}" "RC_PARAMS=max_success=300 seed=20261213"
          "${SUITE}" --gtest_filter=Conformance.EveryAllocatorIsFiniteWithinBoundsAndHonestAboutItsStatus
  RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(result EQUAL 0)
  message(FATAL_ERROR "the conformance suite passed ${ALLOCATOR}, which leaves its bounds:\n${out}")
endif()
if(NOT out MATCHES "Falsifiable after [0-9]+ tests and [0-9]+ shrinks" OR NOT out MATCHES "counterexample written to")
  message(FATAL_ERROR "no shrunk counterexample printed:\n${out}\n${err}")
endif()
set(kept "${WORK_DIR}/Conformance.EveryAllocatorIsFiniteWithinBoundsAndHonestAboutItsStatus.json")
if(NOT EXISTS "${kept}")
  message(FATAL_ERROR "the counterexample file ${kept} was not written:\n${out}")
endif()
execute_process(COMMAND "${FTALLOC}" --plugin "${PLUGIN}" solve --allocator "${ALLOCATOR}" "${kept}"
                RESULT_VARIABLE replay OUTPUT_VARIABLE replay_out ERROR_VARIABLE replay_err)
if(NOT replay EQUAL 3)
  message(FATAL_ERROR "replaying ${kept} gave exit ${replay}, not 3 (the plugin's defect):\n${replay_out}\n${replay_err}")
endif()
string(REGEX MATCH "Falsifiable[^\n]*" summary "${out}")
message(STATUS "caught: ${summary}; replayed as the plugin's defect")
