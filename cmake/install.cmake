# cmake --install exports ftalloc::algorithms and ftalloc::c with an ftallocConfig.cmake, for
# find_package(ftalloc) in a consumer: the Eigen-only library, whose interface carries Eigen's
# alignment settings (algorithms/CMakeLists.txt) so that a consumer built with any -m flags
# compiles Eigen with the library's ABI; and the C interface (ftalloc/ftalloc.h, plugin.h), a
# shared library a C program links alone.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS ftalloc_algorithms ftalloc_c ftalloc_plugin_api EXPORT ftallocTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY algorithms/include/ftalloc c_abi/include/ftalloc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT ftallocTargets NAMESPACE ftalloc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ftalloc)
configure_package_config_file(cmake/ftallocConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ftallocConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ftalloc)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ftallocConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ftallocConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/ftallocConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ftalloc)

# The test kit, the `testing` component (cmake/testing/ftallocTesting.cmake, docs/testing-kit.md):
# libftalloc_testing (the property suites, linked by a test program) and property_suites (the
# same for plugin allocators, FTALLOC_PLUGINS), the benchmark programs, the command that replays
# counterexamples, the gate's scripts and the shipped vehicles the generators draw from.
if(FTALLOC_BUILD_TESTS AND FTALLOC_BUILD_BENCHMARKS)
  set(FTALLOC_KIT_PROGRAM "${CMAKE_INSTALL_LIBEXECDIR}/ftalloc/property_suites")
  set(FTALLOC_KIT_BENCH_DIR "${CMAKE_INSTALL_LIBEXECDIR}/ftalloc")
  set(FTALLOC_KIT_DATA_DIR "${CMAKE_INSTALL_DATADIR}/ftalloc/data")
  set(FTALLOC_KIT_COMMAND "${CMAKE_INSTALL_BINDIR}/ftalloc")
  set(FTALLOC_KIT_GATE "${CMAKE_INSTALL_DATADIR}/ftalloc/bench/regression_gate.py")
  file(RELATIVE_PATH FTALLOC_KIT_PREFIX_FROM_CMAKE_DIR "/prefix/${CMAKE_INSTALL_LIBDIR}/cmake/ftalloc" "/prefix")
  set_target_properties(property_suites PROPERTIES INSTALL_RPATH "$ORIGIN/../../${CMAKE_INSTALL_LIBDIR}")
  set_target_properties(allocator_latency allocator_instructions PROPERTIES
    INSTALL_RPATH "$ORIGIN/../../../${CMAKE_INSTALL_LIBDIR}")
  set_target_properties(ftalloc PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  install(TARGETS property_suites RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/ftalloc)
  install(TARGETS ftalloc_remote_plugin LIBRARY DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/ftalloc)  # ftalloc.verify
  get_target_property(FTALLOC_KIT_ARCHIVE ftalloc_testing IMPORTED_LOCATION)
  install(FILES ${FTALLOC_KIT_ARCHIVE} DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(FILES proptests/include/ftalloc/testing.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ftalloc)
  set(FTALLOC_KIT_SYSTEM_LIBRARIES "sdp;${CMAKE_DL_LIBS}")
  if(TARGET PkgConfig::ZSTD)
    list(APPEND FTALLOC_KIT_SYSTEM_LIBRARIES zstd)
  endif()
  configure_file(cmake/testing/ftallocTestingTargets.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/ftallocTestingTargets.cmake @ONLY)
  install(TARGETS allocator_latency allocator_instructions RUNTIME DESTINATION ${FTALLOC_KIT_BENCH_DIR}/bench)
  install(TARGETS ftalloc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(TARGETS ftalloc_ceres_bridge LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(FILES bench/regression_gate.py bench/gate_runs.py bench/gate_measure.py
          DESTINATION ${CMAKE_INSTALL_DATADIR}/ftalloc/bench)
  install(DIRECTORY data/vehicles DESTINATION ${FTALLOC_KIT_DATA_DIR})
  configure_file(cmake/testing/ftallocTesting.cmake ${CMAKE_CURRENT_BINARY_DIR}/ftallocTesting.cmake @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ftallocTesting.cmake ${CMAKE_CURRENT_BINARY_DIR}/ftallocTestingTargets.cmake
          cmake/testing/expect_caught.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ftalloc)
endif()
