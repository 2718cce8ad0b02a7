# ftalloc::reference — vehicles from geometry, the JSON formats, demand sets, the AUV plant,
# controllers and the closed-loop simulator. Depends on ftalloc::algorithms, nlohmann-json and
# CSDP (the T-S fuzzy controller's LMI design).
#
# Layout: each area <area>/ holds its sources, its headers in <area>/include/ftalloc/reference/
# (included as "ftalloc/reference/<name>.h") and its tests in <area>/tests/. tests/ holds the
# suites that check the allocators against each other on the shipped vehicles and kept cases.
add_library(ftalloc_reference
  # vehicles: geometry → B, the plant's actuators and dynamics, demand sets
  vehicles/actuators.cpp
  vehicles/auv_model.cpp
  vehicles/demand_sets.cpp
  vehicles/generated_fault_cases.cpp
  vehicles/vehicle.cpp
  # simulation: the closed loop, its controllers, reference, faults and metrics; scenario runs
  simulation/controller.cpp
  simulation/fault_timeline.cpp
  simulation/lmi_design.cpp
  simulation/reference_trajectory.cpp
  simulation/scenario_runner.cpp
  simulation/simulation_metrics.cpp
  simulation/simulator.cpp
  simulation/sliding_mode_controller.cpp
  simulation/ts_fuzzy_controller.cpp
  # campaign: Monte Carlo campaigns, their JSON Lines files (plain or zstd), resume and merge
  campaign/campaign.cpp
  campaign/campaign_file.cpp
  campaign/campaign_merge.cpp
  campaign/campaign_shard_run.cpp
  campaign/campaign_summary.cpp
  campaign/done_records.cpp
  campaign/json_lines.cpp
  campaign/quantile_sketch.cpp
  # evaluation: compare, margins, recommend, the accuracy study, paper claims
  evaluation/accuracy_study.cpp
  evaluation/all_allocators.cpp
  evaluation/comparison.cpp
  evaluation/allocator_footprint.cpp
  evaluation/fault_margins.cpp
  evaluation/least_miss.cpp
  evaluation/paper_claims.cpp
  evaluation/pinned_latency.cpp
  evaluation/recommendation.cpp
  evaluation/recommendation_judging.cpp
  evaluation/recommendation_output.cpp
  evaluation/recommendation_ranking.cpp
  evaluation/recommendation_trajectory.cpp
  # io: the JSON formats, output files that are complete or absent, provenance
  io/axis_priorities.cpp
  io/build_info.cpp
  io/json_reader.cpp
  io/output_file.cpp
  io/problem_json.cpp
  io/px4_params.cpp
  io/px4_vehicle.cpp
  io/scenario_json.cpp
  io/actuator_json.cpp
  io/vehicle_csv.cpp
  io/vehicle_format.cpp
  io/vehicle_json.cpp
)
add_library(ftalloc::reference ALIAS ftalloc_reference)
set_target_properties(ftalloc_reference PROPERTIES POSITION_INDEPENDENT_CODE ON)  # linked into the Python module
target_include_directories(ftalloc_reference PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/vehicles/include ${CMAKE_CURRENT_SOURCE_DIR}/simulation/include
  ${CMAKE_CURRENT_SOURCE_DIR}/evaluation/include ${CMAKE_CURRENT_SOURCE_DIR}/campaign/include
  ${CMAKE_CURRENT_SOURCE_DIR}/io/include)
target_link_libraries(ftalloc_reference PUBLIC ftalloc::algorithms_internal ftalloc::ceres nlohmann_json::nlohmann_json
                                         ftalloc_allocation_counter  # MeasureFootprint
                                         PRIVATE CSDP::CSDP Threads::Threads)
if(FTALLOC_PEERS)  # the peer solvers' allocators join reference::AllAllocators() (all_allocators.cpp)
  target_link_libraries(ftalloc_reference PRIVATE ftalloc::peers)
endif()
if(TARGET PkgConfig::ZSTD)  # optional: campaign files compressed with --compress zstd
  target_link_libraries(ftalloc_reference PRIVATE PkgConfig::ZSTD)
  target_compile_definitions(ftalloc_reference PRIVATE FTALLOC_HAVE_ZSTD=1)
endif()
set(FTALLOC_BUILD_INFO_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_target(ftalloc_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUTPUT=${FTALLOC_BUILD_INFO_DIR}/build_info_values.h -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${FTALLOC_BUILD_INFO_DIR}/build_info_values.h
  COMMENT "Recording the git commit")
add_dependencies(ftalloc_reference ftalloc_build_info)
target_include_directories(ftalloc_reference PRIVATE ${FTALLOC_BUILD_INFO_DIR})
target_compile_definitions(ftalloc_reference PUBLIC FTALLOC_DATA_DIR="${FTALLOC_DATA_DIR}")

if(FTALLOC_BUILD_TESTS)
  # One gtest executable per <name>.cpp; the shipped and tiny vehicle fixtures (vehicles/tests)
  # are found by name from every folder.
  function(ftalloc_reference_tests)
    foreach(test_name ${ARGN})
      add_executable(${test_name} ${test_name}.cpp)
      target_link_libraries(${test_name} PRIVATE ftalloc::reference GTest::gtest_main)
      target_include_directories(${test_name} PRIVATE ${PROJECT_SOURCE_DIR}/reference/vehicles/tests)
      gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60)
    endforeach()
  endfunction()
  add_subdirectory(vehicles/tests)
  add_subdirectory(simulation/tests)
  add_subdirectory(evaluation/tests)
  add_subdirectory(campaign/tests)
  add_subdirectory(io/tests)
  add_subdirectory(tests)
endif()
