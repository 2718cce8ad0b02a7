ftalloc_reference_tests(axis_priorities_test problem_json_test px4_params_test scenario_json_test vehicle_format_test
                        vehicle_json_test)
