foreach(test_name vehicle_test problem_json_test vehicle_allocation_test regression_replay_test exact_agreement_test
                  auv_model_test actuators_test lmi_design_test simulator_test scenario_json_test
                  paper_claims_test ceres_agreement_test
                  fault_margins_test campaign_test recommendation_test float_active_set_test
                  warm_and_float_replay_test scale_regression_test)
  add_executable(${test_name} ${test_name}.cpp)
  target_link_libraries(${test_name} PRIVATE ftalloc::reference GTest::gtest_main)
  gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60)
endforeach()
# answer_agreement.h compares through the test support's independent fault model (ModelB).
target_include_directories(warm_and_float_replay_test PRIVATE ${PROJECT_SOURCE_DIR}/algorithms/tests/support)
