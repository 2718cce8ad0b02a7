# ftalloc::reference — vehicles from geometry, the JSON formats, demand sets. Depends on
# ftalloc::algorithms and nlohmann-json.
add_library(ftalloc_reference
  src/demand_sets.cpp
  src/json_reader.cpp
  src/problem_json.cpp
  src/vehicle.cpp
  src/vehicle_json.cpp
)
add_library(ftalloc::reference ALIAS ftalloc_reference)
target_include_directories(ftalloc_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ftalloc_reference PUBLIC ftalloc::algorithms nlohmann_json::nlohmann_json)
target_compile_definitions(ftalloc_reference PUBLIC FTALLOC_DATA_DIR="${FTALLOC_DATA_DIR}")

if(FTALLOC_BUILD_TESTS)
  add_subdirectory(tests)
endif()
