# The ftalloc command: thin; the work is done in ftalloc::reference and ftalloc::algorithms.
add_executable(ftalloc
  commands/accuracy_command.cpp
  commands/campaign_command.cpp
  commands/compare_command.cpp
  commands/list_command.cpp
  main.cpp
  commands/margins_command.cpp
  plugin_option.cpp
  commands/recommend_command.cpp
  register_allocators.cpp
  commands/report_command.cpp
  report_producers.cpp
  commands/simulate_command.cpp
  commands/solve_command.cpp
  commands/vehicle_command.cpp
)
# commands/: one file per subcommand; here: main, the registry's wiring, the shared option helpers.
target_include_directories(ftalloc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ftalloc PRIVATE ftalloc::reference ftalloc::plugin_host CLI11::CLI11)
# ftalloc report finds its page generator (scripts/report/make_report.py) here; --generator overrides.
target_compile_definitions(ftalloc PRIVATE FTALLOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(FTALLOC_BUILD_TESTS)
  add_subdirectory(tests)
endif()
