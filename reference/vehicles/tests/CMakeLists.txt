ftalloc_reference_tests(vehicle_test actuator_kinds_test actuators_test auv_model_test vehicle_library_test
                        generated_fault_cases_test)
