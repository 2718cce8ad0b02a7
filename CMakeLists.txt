cmake_minimum_required(VERSION 3.25)
project(ftalloc VERSION 0.1.0 DESCRIPTION "Fault-tolerant control allocation" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FTALLOC_BUILD_TESTS "Build the tests and property suites" ON)
option(FTALLOC_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(FTALLOC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FTALLOC_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang; the fuzz preset)" OFF)
# DAQP, qpmad, qpOASES and OSQP as allocators (peers/README.md); fetched at configure time.
option(FTALLOC_PEERS "Build the peer QP solvers as allocators (FetchContent; peers/README.md)" OFF)
# The cortex-m7 and cortex-m4 presets (cmake/toolchains/arm-none-eabi.cmake): ftalloc::algorithms
# alone, cross-compiled, and the bare-metal images that run it under QEMU (embedded/README.md).
option(FTALLOC_EMBEDDED "Build ftalloc::algorithms and its QEMU images only (the cortex-m presets)" OFF)
option(FTALLOC_SMALL_KERNELS "Embedded: the small kernels at run-time sizes, for flash (on in the cortex-m4 preset)" OFF)
if(FTALLOC_EMBEDDED)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  add_compile_options(-Wall -Wextra -Wpedantic)
  enable_testing()
  add_subdirectory(algorithms)
  add_subdirectory(embedded)
  return()
endif()

if(FTALLOC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

if(FTALLOC_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FTALLOC_BUILD_FUZZERS needs clang (libFuzzer): use the fuzz preset")
  endif()
  # Coverage instrumentation for libFuzzer and the sanitizers in every library; the fuzz
  # targets add -fsanitize=fuzzer (libFuzzer's main) when they link.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every dependency is a Debian package (scripts/setup.sh); nothing is downloaded at build time
# unless FTALLOC_PEERS fetches the peer solvers.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Ceres 2.1 REQUIRED)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
find_package(CSDP REQUIRED)    # libsdp-dev: the LMI design of the T-S fuzzy controller (reference/)
find_package(Threads REQUIRED)  # campaign --jobs
find_package(PkgConfig)        # libzstd-dev, optional: `ftalloc campaign --compress zstd`
if(PkgConfig_FOUND)
  pkg_check_modules(ZSTD IMPORTED_TARGET libzstd)
endif()
if(NOT TARGET PkgConfig::ZSTD)
  message(STATUS "libzstd not found: campaign files can only be written and read uncompressed")
endif()
if(FTALLOC_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(rapidcheck REQUIRED)
  include(GoogleTest)
  enable_testing()
endif()
if(FTALLOC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

set(FTALLOC_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

add_compile_options(-Wall -Wextra -Wpedantic)

add_subdirectory(algorithms)   # the allocators; Eigen only
if(FTALLOC_PEERS)
  enable_language(C)           # DAQP, OSQP and qdldl are C
  add_subdirectory(peers)      # ftalloc::peers, linked by the reference library's registry
endif()
add_subdirectory(c_abi)        # the C interface, ftalloc::c, and the plugin host
add_subdirectory(reference)    # vehicles, JSON formats; depends on algorithms
add_subdirectory(cli)          # the ftalloc command
if(NOT FTALLOC_BUILD_FUZZERS AND NOT FTALLOC_SANITIZE)  # an instrumented module needs an instrumented Python
  # pybind11 picks the interpreter: the system one, whose numpy and pytest Debian installs.
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  add_subdirectory(python)     # import ftalloc (when pybind11 is installed)
endif()
if(FTALLOC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
  if(FTALLOC_PEERS)  # the digest leaves the peers out (IsPeerAllocator); the latency times their solves alone
    target_link_libraries(answer_digest PRIVATE ftalloc::peers)
    target_link_libraries(allocator_latency PRIVATE ftalloc::peers)
  endif()
endif()
if(FTALLOC_BUILD_TESTS)
  add_subdirectory(proptests)
endif()
if(FTALLOC_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(fuzz)
endif()

include(cmake/install.cmake)

if(FTALLOC_BUILD_TESTS AND NOT FTALLOC_SANITIZE)
  # The installed package works for a consumer that only has find_package(ftalloc), built with
  # the default flags and with -march=native under ASan+UBSan.
  add_test(NAME install.consumer_finds_installed_package
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DWORK_DIR=${CMAKE_BINARY_DIR}/install_test
            -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/cmake/install_test/consumer
            -DC_CONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/cmake/install_test/c_consumer
            -DEXAMPLE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/examples/my_allocator -DKIT=${FTALLOC_BUILD_BENCHMARKS}
            "-DGENERATOR=${CMAKE_GENERATOR}" "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
            "-DC_COMPILER=${CMAKE_C_COMPILER}" "-DPLUGIN=$<TARGET_FILE:ftalloc_test_redistributed_plugin>"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/install_test/run.cmake)
  set_tests_properties(install.consumer_finds_installed_package PROPERTIES TIMEOUT 900)
endif()
