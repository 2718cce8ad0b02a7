# The allocators against each other (exact twins, Ceres, float32 against double, warm against
# cold) and against every kept case of data/regressions/, on the shipped vehicles.
ftalloc_reference_tests(vehicle_allocation_test regression_replay_test exact_agreement_test ceres_agreement_test
                        float_active_set_test warm_and_float_replay_test scale_regression_test azimuth_disc_test)
# answer_agreement.h compares through the test support's independent fault model (ModelB).
target_include_directories(warm_and_float_replay_test PRIVATE ${PROJECT_SOURCE_DIR}/algorithms/tests/support)
