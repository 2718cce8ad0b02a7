# ftalloc::reference — vehicles from geometry, the JSON formats, demand sets, the AUV plant,
# controllers and the closed-loop simulator. Depends on ftalloc::algorithms, nlohmann-json and
# CSDP (the T-S fuzzy controller's LMI design).
add_library(ftalloc_reference
  src/accuracy_study.cpp
  src/actuators.cpp
  src/all_allocators.cpp
  src/auv_model.cpp
  src/controller.cpp
  src/fault_timeline.cpp
  src/lmi_design.cpp
  src/reference_trajectory.cpp
  src/scenario_json.cpp
  src/scenario_runner.cpp
  src/simulation_metrics.cpp
  src/simulator.cpp
  src/sliding_mode_controller.cpp
  src/ts_fuzzy_controller.cpp
  src/build_info.cpp
  src/campaign.cpp
  src/campaign_merge.cpp
  src/comparison.cpp
  src/demand_sets.cpp
  src/fault_margins.cpp
  src/json_reader.cpp
  src/output_file.cpp
  src/paper_claims.cpp
  src/problem_json.cpp
  src/recommendation.cpp
  src/vehicle.cpp
  src/vehicle_json.cpp
)
add_library(ftalloc::reference ALIAS ftalloc_reference)
target_include_directories(ftalloc_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ftalloc_reference PUBLIC ftalloc::algorithms ftalloc::ceres nlohmann_json::nlohmann_json
                                         PRIVATE CSDP::CSDP)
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
  add_subdirectory(tests)
endif()
