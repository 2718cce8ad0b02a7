# The Python module `ftalloc` (pybind11, Debian's pybind11-dev), for the system interpreter
# /usr/bin/python3: built when pybind11 is found, tested with pytest through ctest.
find_package(pybind11 2.10 CONFIG)
if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found: the Python module is not built (scripts/setup.sh installs it)")
  return()
endif()
pybind11_add_module(ftalloc_python
  src/allocator_bindings.cpp
  src/ftalloc_module.cpp
  src/python_allocator.cpp
  src/reference_bindings.cpp
)
set_target_properties(ftalloc_python PROPERTIES OUTPUT_NAME ftalloc LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(ftalloc_python PRIVATE ftalloc::reference ftalloc::plugin_host)
if(FTALLOC_BUILD_TESTS)  # ftalloc.verify: property_suites (proptests/) with the remote plugin (c_abi/)
  target_sources(ftalloc_python PRIVATE src/python_verify.cpp)
  target_compile_definitions(ftalloc_python PRIVATE FTALLOC_PYTHON_VERIFY=1
    FTALLOC_PROPERTY_SUITES_IN_BUILD="$<TARGET_FILE:property_suites>"
    FTALLOC_REMOTE_PLUGIN_IN_BUILD="$<TARGET_FILE:ftalloc_remote_plugin>")
  add_dependencies(ftalloc_python property_suites ftalloc_remote_plugin)
endif()
set(FTALLOC_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages" CACHE STRING
    "Where cmake --install puts the Python module")
install(TARGETS ftalloc_python LIBRARY DESTINATION ${FTALLOC_PYTHON_INSTALL_DIR})

if(FTALLOC_BUILD_TESTS)
  add_test(NAME python.pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 300 ENVIRONMENT
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};FTALLOC_DATA_DIR=${FTALLOC_DATA_DIR};FTALLOC_TEST_PLUGIN=$<TARGET_FILE:ftalloc_test_redistributed_plugin>;FTALLOC_BROKEN_PLUGIN=$<TARGET_FILE:ftalloc_test_broken_plugin>")
endif()
