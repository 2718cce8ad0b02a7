# ftalloc::peers (FTALLOC_PEERS=ON) — DAQP, qpmad, qpOASES and OSQP behind ftalloc's Allocator
# interface, so that the property suites, compare, recommend and the benchmarks apply to them.
# Their sources come through FetchContent, pinned to the commits below; on a machine without
# network, -DFETCHCONTENT_SOURCE_DIR_<NAME>=<local tree> (DAQP, QPMAD, QPOASES, OSQP, QDLDL)
# uses a local copy instead. Nothing of theirs is in this repository (peers/README.md).
include(FetchContent)

FetchContent_Declare(daqp GIT_REPOSITORY https://github.com/darnstrom/daqp.git
  GIT_TAG 11e0fd8e690af8e000cb189136406fb8a8cdf067  # v0.9.1-1
  SOURCE_SUBDIR ftalloc-builds-its-own-target)     # its CMake also builds a shared library
FetchContent_Declare(qpmad GIT_REPOSITORY https://github.com/asherikov/qpmad.git
  GIT_TAG a39cd7067824b915cf939e63eded7f9e3afc8c2e  # 1.4.0-1, header-only
  SOURCE_SUBDIR ftalloc-builds-its-own-target)
FetchContent_Declare(qpoases GIT_REPOSITORY https://github.com/coin-or/qpOASES.git
  GIT_TAG 9e40af7d170f440b7887fc4f9cf162f3f3ae24e8  # releases/3.2.2-10
  SOURCE_SUBDIR ftalloc-builds-its-own-target)     # its CMake sets the directory's flags and builds examples
# OSQP's own CMake fetches qdldl under this name: the first declaration wins, so it gets this pin.
FetchContent_Declare(qdldl GIT_REPOSITORY https://github.com/osqp/qdldl.git
  GIT_TAG 138fdac58b9cd1c4137ff1b99152c8108a6cff5b)  # v0.1.8
FetchContent_Declare(osqp GIT_REPOSITORY https://github.com/osqp/osqp.git
  GIT_TAG 1572ae068e9ce9ca723cf8223548ade1ff7acc29)  # v1.0.0-22

# OSQP through its own CMake: double, 64-bit indices, the static library only, no printing,
# timing, interrupts or code generation.
set(OSQP_BUILD_SHARED_LIB OFF CACHE BOOL "" FORCE)
set(OSQP_BUILD_DEMO_EXE OFF CACHE BOOL "" FORCE)
set(OSQP_BUILD_UNITTESTS OFF CACHE BOOL "" FORCE)
set(OSQP_ENABLE_PRINTING OFF CACHE BOOL "" FORCE)
set(OSQP_ENABLE_PROFILING OFF CACHE BOOL "" FORCE)
set(OSQP_ENABLE_INTERRUPT OFF CACHE BOOL "" FORCE)
set(OSQP_CODEGEN OFF CACHE BOOL "" FORCE)
FetchContent_MakeAvailable(daqp qpmad qpoases osqp)  # osqp makes qdldl available
foreach(peer_target OSQPLIB osqpstatic qdldlobject)  # their code, not ours: no -Wall -Wextra
  if(TARGET ${peer_target})
    target_compile_options(${peer_target} PRIVATE -w)
  endif()
endforeach()

# DAQP: its C sources as one static library (PROFILING off: no timers in the solve).
file(GLOB ftalloc_daqp_sources CONFIGURE_DEPENDS ${daqp_SOURCE_DIR}/src/*.c)
add_library(ftalloc_peer_daqp STATIC ${ftalloc_daqp_sources})
target_include_directories(ftalloc_peer_daqp SYSTEM PUBLIC ${daqp_SOURCE_DIR}/include)
target_compile_options(ftalloc_peer_daqp PRIVATE -w -O3 -fassociative-math -fno-signed-zeros -fno-trapping-math)
target_link_libraries(ftalloc_peer_daqp PUBLIC m)

# qpmad: header-only; its config.h (every option off) is written into the build tree.
set(ftalloc_qpmad_config ${CMAKE_CURRENT_BINARY_DIR}/qpmad_config)
configure_file(${qpmad_SOURCE_DIR}/include/qpmad/config.h.in ${ftalloc_qpmad_config}/config.h)
add_library(ftalloc_peer_qpmad INTERFACE)
target_include_directories(ftalloc_peer_qpmad SYSTEM INTERFACE ${qpmad_SOURCE_DIR}/include ${ftalloc_qpmad_config})
target_link_libraries(ftalloc_peer_qpmad INTERFACE Eigen3::Eigen)

# qpOASES: its sources as one static library, with the definitions its CMake sets on Linux.
file(GLOB ftalloc_qpoases_sources CONFIGURE_DEPENDS ${qpoases_SOURCE_DIR}/src/*.cpp)
add_library(ftalloc_peer_qpoases STATIC ${ftalloc_qpoases_sources})
target_include_directories(ftalloc_peer_qpoases SYSTEM PUBLIC ${qpoases_SOURCE_DIR}/include)
# __AVOID_LA_NAMING_CONFLICTS__: its BLAS/LAPACK stand-ins get qpOASES-own names, so that CSDP
# (the reference library's LMI design) still links the real dgemm_, dpotrf_, ...
target_compile_definitions(ftalloc_peer_qpoases PUBLIC __NO_COPYRIGHT__ LINUX __AVOID_LA_NAMING_CONFLICTS__)
target_compile_options(ftalloc_peer_qpoases PRIVATE -w -O3 -finline-functions)
set_target_properties(ftalloc_peer_qpoases PROPERTIES CXX_STANDARD 11 CXX_EXTENSIONS OFF)

# The adapters. FTALLOC_HAVE_PEERS tells the registration hook and the answer digest they exist.
set(FTALLOC_PEER_ALLOCATORS daqp-wls warm-daqp-wls qpmad-wls qpoases-wls warm-qpoases-wls osqp-wls warm-osqp-wls)
set(FTALLOC_PEER_ALLOCATOR_LIST ${PROJECT_BINARY_DIR}/peers/peer_allocators.txt)
list(JOIN FTALLOC_PEER_ALLOCATORS "\n" ftalloc_peer_lines)
file(WRITE ${FTALLOC_PEER_ALLOCATOR_LIST} "${ftalloc_peer_lines}\n")  # read by bench/regression_gate.py

add_library(ftalloc_peers
  src/peer_wls.cpp
  src/daqp_wls_allocator.cpp
  src/qpmad_wls_allocator.cpp
  src/qpoases_wls_allocator.cpp
  src/osqp_wls_allocator.cpp
  src/register_peers.cpp)
add_library(ftalloc::peers ALIAS ftalloc_peers)
target_include_directories(ftalloc_peers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ftalloc_peers PUBLIC ftalloc::algorithms
  PRIVATE ftalloc::algorithms_internal ftalloc_peer_daqp ftalloc_peer_qpmad ftalloc_peer_qpoases osqpstatic)
target_compile_definitions(ftalloc_peers INTERFACE FTALLOC_HAVE_PEERS=1)

if(FTALLOC_BUILD_TESTS)
  add_executable(peer_allocators_test tests/peer_allocators_test.cpp)
  target_link_libraries(peer_allocators_test PRIVATE ftalloc::peers GTest::gtest_main)
  target_compile_definitions(peer_allocators_test PRIVATE FTALLOC_PEER_ALLOCATOR_LIST="${FTALLOC_PEER_ALLOCATOR_LIST}")
  gtest_discover_tests(peer_allocators_test DISCOVERY_TIMEOUT 60)
  # The exact-WLS properties proptests/ checks on active-set-wls by name, on every peer; the
  # same cases and seed as proptests/ (ftalloc_proptest_main and the supports are defined there).
  if(DEFINED FTALLOC_PROPERTY_CASES)
    set(ftalloc_peer_cases ${FTALLOC_PROPERTY_CASES})
  else()
    set(ftalloc_peer_cases 300)
  endif()
  add_executable(peer_exact_properties tests/peer_exact_properties.cpp)
  target_link_libraries(peer_exact_properties PRIVATE ftalloc_proptest_main ftalloc::reference ftalloc::peers
                        rapidcheck rapidcheck_gtest GTest::gtest)
  target_include_directories(peer_exact_properties PRIVATE ${PROJECT_SOURCE_DIR}/proptests/support
                             ${PROJECT_SOURCE_DIR}/algorithms/tests/support ${PROJECT_SOURCE_DIR}/reference/tests)
  target_compile_definitions(peer_exact_properties PRIVATE
                             FTALLOC_COUNTEREXAMPLE_DIR="${CMAKE_CURRENT_BINARY_DIR}/counterexamples")
  gtest_discover_tests(peer_exact_properties DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "RC_PARAMS=max_success=${ftalloc_peer_cases} seed=20261213")
endif()
