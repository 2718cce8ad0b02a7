# cmake --install exports ftalloc::algorithms and ftalloc::c with an ftallocConfig.cmake, for
# find_package(ftalloc) in a consumer: the Eigen-only library, whose interface carries Eigen's
# alignment settings (algorithms/CMakeLists.txt) so that a consumer built with any -m flags
# compiles Eigen with the library's ABI; and the C interface (ftalloc/ftalloc.h, plugin.h), a
# shared library a C program links alone.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS ftalloc_algorithms ftalloc_c EXPORT ftallocTargets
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
