ftalloc_reference_tests(fault_margins_test recommendation_test paper_claims_test
                        least_miss_test allocator_footprint_test)
# The enumeration of every working set the least-miss reference is checked against.
target_include_directories(least_miss_test PRIVATE ${PROJECT_SOURCE_DIR}/proptests/support)
# recommendation_parts.h: the trajectories recommend judges warm-started allocators on.
target_include_directories(recommendation_test PRIVATE ${PROJECT_SOURCE_DIR}/reference/evaluation)
