# The ftalloc command: thin; the work is done in ftalloc::reference and ftalloc::algorithms.
add_executable(ftalloc
  accuracy_command.cpp
  campaign_command.cpp
  compare_command.cpp
  list_command.cpp
  main.cpp
  margins_command.cpp
  recommend_command.cpp
  register_allocators.cpp
  report_command.cpp
  report_producers.cpp
  simulate_command.cpp
  solve_command.cpp
  vehicle_command.cpp
)
target_link_libraries(ftalloc PRIVATE ftalloc::reference CLI11::CLI11)
# ftalloc report finds its page generator (scripts/report/make_report.py) here; --generator overrides.
target_compile_definitions(ftalloc PRIVATE FTALLOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(FTALLOC_BUILD_TESTS)
  add_subdirectory(tests)
endif()
