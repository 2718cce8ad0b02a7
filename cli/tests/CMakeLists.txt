foreach(test_name cli_test simulate_cli_test cli_campaign_test cli_margins_test cli_recommend_test cli_output_test
                  cli_hostile_input_test cli_input_validation_test cli_vehicle_test cli_generated_faults_test
                  cli_priorities_test)
  add_executable(${test_name} ${test_name}.cpp)
  target_link_libraries(${test_name} PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(${test_name} PRIVATE FTALLOC_BINARY="$<TARGET_FILE:ftalloc>"
                                                  FTALLOC_DATA_DIR="${FTALLOC_DATA_DIR}"
                                                  FTALLOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${test_name} ftalloc)
  gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60)
endforeach()

# Campaigns at scale: peak memory flat in the cases, 10⁵ cases killed, resumed and merged.
add_executable(cli_campaign_scale_test cli_campaign_scale_test.cpp)
target_link_libraries(cli_campaign_scale_test PRIVATE ftalloc::reference GTest::gtest_main)
target_compile_definitions(cli_campaign_scale_test PRIVATE FTALLOC_BINARY="$<TARGET_FILE:ftalloc>"
                                                           FTALLOC_DATA_DIR="${FTALLOC_DATA_DIR}")
add_dependencies(cli_campaign_scale_test ftalloc)
gtest_discover_tests(cli_campaign_scale_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)

# Every command on every library and example vehicle: one test per vehicle file and kind of check.
add_executable(cli_every_vehicle_test cli_every_vehicle_test.cpp)
target_link_libraries(cli_every_vehicle_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(cli_every_vehicle_test PRIVATE FTALLOC_BINARY="$<TARGET_FILE:ftalloc>"
                                                          FTALLOC_DATA_DIR="${FTALLOC_DATA_DIR}"
                                                          FTALLOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_every_vehicle_test ftalloc)
gtest_discover_tests(cli_every_vehicle_test DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES TIMEOUT 300)

# ftalloc report: one small run (fixture report_small) that the tests below read, with a small
# compressed campaign file for its campaign section.
set(FTALLOC_REPORT_SMALL_DIR ${CMAKE_CURRENT_BINARY_DIR}/report_small)
set(FTALLOC_REPORT_CAMPAIGN ${CMAKE_CURRENT_BINARY_DIR}/report_small_campaign.jsonl.zst)
add_test(NAME report_small_campaign
         COMMAND sh -c "rm -f '${FTALLOC_REPORT_CAMPAIGN}' && exec '$<TARGET_FILE:ftalloc>' campaign --vehicle '${FTALLOC_DATA_DIR}/vehicles/paper_auv.json' --cases 30 --allocators active-set-sls,redistributed-pseudo-inverse --compress zstd --output '${FTALLOC_REPORT_CAMPAIGN}'")
set_tests_properties(report_small_campaign PROPERTIES FIXTURES_SETUP report_small_campaign TIMEOUT 120)
add_test(NAME report_small_run
         COMMAND ftalloc report --out ${FTALLOC_REPORT_SMALL_DIR} --compare-demands 5 --margin-demands 20
                 --recommend-demands 5 --accuracy-cases 4 --latency-budget-us 1e9
                 --scenarios ${CMAKE_CURRENT_SOURCE_DIR}/data/report_thruster_abrupt.json
                 --campaign ${FTALLOC_REPORT_CAMPAIGN})
# ~8 s in release, ~40 s under ASan (run-tests.sh runs both); the timeouts leave room for a loaded machine.
set_tests_properties(report_small_run PROPERTIES FIXTURES_SETUP report_small FIXTURES_REQUIRED report_small_campaign
                                                 TIMEOUT 300)

# The page's tests, and its deployment section's (the shipped Cortex-M measurements).
foreach(report_test cli_report_test cli_report_deployment_test)
  add_executable(${report_test} ${report_test}.cpp)
  target_link_libraries(${report_test} PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(${report_test} PRIVATE FTALLOC_BINARY="$<TARGET_FILE:ftalloc>"
                                                    FTALLOC_DATA_DIR="${FTALLOC_DATA_DIR}"
                                                    FTALLOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                    FTALLOC_REPORT_SMALL_DIR="${FTALLOC_REPORT_SMALL_DIR}")
  add_dependencies(${report_test} ftalloc)
  gtest_discover_tests(${report_test} DISCOVERY_TIMEOUT 60
                       PROPERTIES FIXTURES_REQUIRED report_small TIMEOUT 300)
endforeach()

# The report's Python side alone: answer box, defect scan, number formats, one allocator per family.
add_test(NAME report_units_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_units_test.py)
set_tests_properties(report_units_test PROPERTIES TIMEOUT 60)

# The page in a real browser: Debian's headless chromium (scripts/setup.sh installs it; missing
# chromium fails the test, it does not skip).
add_test(NAME report_browser_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_browser_test.py ${FTALLOC_REPORT_SMALL_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/report_small_screenshot.png)
set_tests_properties(report_browser_test PROPERTIES FIXTURES_REQUIRED report_small TIMEOUT 180)

# pandas reads a compressed campaign (python3-pandas and python3-zstandard, scripts/setup.sh).
add_test(NAME campaign_pandas_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/campaign_pandas_test.py $<TARGET_FILE:ftalloc>
                 ${FTALLOC_DATA_DIR}/vehicles/bluerov2_heavy.json ${CMAKE_CURRENT_BINARY_DIR}/campaign_pandas)
set_tests_properties(campaign_pandas_test PROPERTIES TIMEOUT 300)

# --plugin with the test plugins of c_abi/tests: one sound, one broken on purpose.
add_executable(cli_plugin_test cli_plugin_test.cpp)
target_link_libraries(cli_plugin_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(cli_plugin_test PRIVATE FTALLOC_BINARY="$<TARGET_FILE:ftalloc>"
  FTALLOC_TEST_PLUGIN="$<TARGET_FILE:ftalloc_test_redistributed_plugin>"
  FTALLOC_BROKEN_PLUGIN="$<TARGET_FILE:ftalloc_test_broken_plugin>" FTALLOC_C_LIBRARY="$<TARGET_FILE:ftalloc_c>"
  FTALLOC_DATA_DIR="${FTALLOC_DATA_DIR}")
add_dependencies(cli_plugin_test ftalloc ftalloc_test_redistributed_plugin ftalloc_test_broken_plugin)
gtest_discover_tests(cli_plugin_test DISCOVERY_TIMEOUT 60)
