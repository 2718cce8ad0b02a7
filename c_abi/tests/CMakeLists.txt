# The C interface from C, the plugin host with plugins written in C (one sound, one broken on
# purpose), and the C interface's answers against the C++ interface's.
add_library(ftalloc_test_c_pseudo_inverse OBJECT plugins/c_pseudo_inverse.c)
set_target_properties(ftalloc_test_c_pseudo_inverse PROPERTIES POSITION_INDEPENDENT_CODE ON C_STANDARD 99)
target_include_directories(ftalloc_test_c_pseudo_inverse PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include
  ${CMAKE_CURRENT_SOURCE_DIR}/plugins)
foreach(plugin redistributed broken)
  add_library(ftalloc_test_${plugin}_plugin MODULE plugins/${plugin}_plugin.c)
  set_target_properties(ftalloc_test_${plugin}_plugin PROPERTIES C_STANDARD 99)
  target_link_libraries(ftalloc_test_${plugin}_plugin PRIVATE ftalloc_test_c_pseudo_inverse m)
endforeach()
if(FTALLOC_SANITIZE)
  # The plugins stand for a user's library, built without the sanitizers: instrumented, UBSan
  # would end the broken plugin's NULL load itself, before the host's crash report could.
  foreach(target ftalloc_test_c_pseudo_inverse ftalloc_test_redistributed_plugin ftalloc_test_broken_plugin)
    target_compile_options(${target} PRIVATE -fno-sanitize=all)
  endforeach()
endif()

add_executable(c_api_test c_api_test.c)
set_target_properties(c_api_test PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF ENABLE_EXPORTS ON)
target_link_libraries(c_api_test PRIVATE ftalloc::c m)
if(NOT FTALLOC_SANITIZE AND NOT FTALLOC_BUILD_FUZZERS)  # the sanitizers own malloc
  target_compile_definitions(c_api_test PRIVATE FTALLOC_COUNT_HEAP)
endif()
add_test(NAME c_abi.c_program COMMAND c_api_test $<TARGET_FILE:ftalloc_test_redistributed_plugin>)

add_executable(c_abi_host_test plugin_host_test.cpp c_interface_answers_test.cpp)
target_link_libraries(c_abi_host_test PRIVATE ftalloc_plugin_host ftalloc::c ftalloc::reference
  ftalloc_allocation_counter GTest::gtest_main)
target_compile_definitions(c_abi_host_test PRIVATE
  FTALLOC_TEST_PLUGIN="$<TARGET_FILE:ftalloc_test_redistributed_plugin>"
  FTALLOC_BROKEN_PLUGIN="$<TARGET_FILE:ftalloc_test_broken_plugin>"
  FTALLOC_C_LIBRARY="$<TARGET_FILE:ftalloc_c>")
add_dependencies(c_abi_host_test ftalloc_test_redistributed_plugin ftalloc_test_broken_plugin)
gtest_discover_tests(c_abi_host_test TEST_PREFIX "c_abi." DISCOVERY_TIMEOUT 60)
