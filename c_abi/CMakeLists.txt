# ftalloc::c — the C interface (include/ftalloc/ftalloc.h) as a shared library that exports the
# ftalloc_* functions only, so a C program links it alone and its Eigen and C++ runtime stay
# inside; ftalloc_plugin_host — loading plugin allocators (include/ftalloc/plugin.h), for the
# command, the benchmarks and ftalloc_load_plugin.
add_library(ftalloc_plugin_host STATIC
  src/plugin_allocator.cpp
  src/plugin_defects.cpp
  src/plugin_loader.cpp
  src/plugin_problem_json.cpp
  src/remote_protocol.cpp
  src/remote_server.cpp
)
add_library(ftalloc::plugin_host ALIAS ftalloc_plugin_host)
set_target_properties(ftalloc_plugin_host PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(ftalloc_plugin_host PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>)
target_link_libraries(ftalloc_plugin_host PUBLIC ftalloc::algorithms ${CMAKE_DL_LIBS})

# The headers a plugin needs (ftalloc/plugin.h, ftalloc/ftalloc.h), without linking anything.
add_library(ftalloc_plugin_api INTERFACE)
add_library(ftalloc::plugin_api ALIAS ftalloc_plugin_api)
set_target_properties(ftalloc_plugin_api PROPERTIES EXPORT_NAME plugin_api)
target_include_directories(ftalloc_plugin_api INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)

add_library(ftalloc_c SHARED src/c_allocator.cpp src/c_allocator_sizing.cpp)
add_library(ftalloc::c ALIAS ftalloc_c)
set_target_properties(ftalloc_c PROPERTIES EXPORT_NAME c OUTPUT_NAME ftalloc_c
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/ftalloc_c.map)
target_include_directories(ftalloc_c PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(ftalloc_c PRIVATE ftalloc_plugin_host)
target_link_options(ftalloc_c PRIVATE "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/ftalloc_c.map")

# A plugin whose allocators live in another process (remote_protocol.h): ftalloc.verify loads
# it into property_suites to judge Python classes.
add_library(ftalloc_remote_plugin MODULE src/remote_plugin.cpp src/remote_protocol.cpp)
set_target_properties(ftalloc_remote_plugin PROPERTIES OUTPUT_NAME ftalloc_remote_plugin CXX_VISIBILITY_PRESET hidden)
target_include_directories(ftalloc_remote_plugin PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src)

if(FTALLOC_BUILD_TESTS)
  add_subdirectory(tests)
endif()
