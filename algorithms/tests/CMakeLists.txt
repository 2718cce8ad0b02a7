# Unit tests of ftalloc::algorithms, and the test support the benchmarks reuse.
include(GoogleTest)

# Seeded random problems and independent reference computations (header only).
add_library(ftalloc_algorithms_test_support INTERFACE)
target_include_directories(ftalloc_algorithms_test_support INTERFACE
  ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(ftalloc_algorithms_test_support INTERFACE ftalloc::algorithms_internal)

# One executable per concept, in the folder of the src/ folder it tests:
# algorithms_<concept>_test from <folder>/<concept>_test.cpp.
function(ftalloc_algorithms_test folder concept)
  set(target algorithms_${concept}_test)
  add_executable(${target} ${folder}/${concept}_test.cpp)
  target_link_libraries(${target} PRIVATE ftalloc_algorithms_test_support ${ARGN}
    GTest::gmock GTest::gtest_main)
  gtest_discover_tests(${target} TEST_PREFIX "algorithms." DISCOVERY_TIMEOUT 60)
endfunction()

# core: the interface, validation, the fault model, diagnostics, the per-cycle contract
ftalloc_algorithms_test(core validation)
ftalloc_algorithms_test(core fault_model)
ftalloc_algorithms_test(core rate_limit)
ftalloc_algorithms_test(core diagnostics)
ftalloc_algorithms_test(core message_format)
ftalloc_algorithms_test(core registry)
ftalloc_algorithms_test(core per_cycle_path)
ftalloc_algorithms_test(core allocation_free ftalloc_allocation_counter)
ftalloc_algorithms_test(core per_cycle_interface ftalloc_allocation_counter)
# pseudo_inverse: eq. 37 by every method, rank loss
ftalloc_algorithms_test(pseudo_inverse pseudo_inverse)
ftalloc_algorithms_test(pseudo_inverse eigen_matrix_pseudo_inverse)
ftalloc_algorithms_test(pseudo_inverse factored_pseudo_inverse)
ftalloc_algorithms_test(pseudo_inverse rank_loss)
# active_set: the box method, its QR and factor cache, the WLS cycle shortcuts
ftalloc_algorithms_test(active_set free_column_qr)
ftalloc_algorithms_test(active_set wls_factor_cache)
ftalloc_algorithms_test(active_set wls_cold_start)
ftalloc_algorithms_test(active_set wls_cycle_shortcuts)
# kernels: the small dense kernels of the per-cycle path
ftalloc_algorithms_test(kernels small_cholesky)
ftalloc_algorithms_test(kernels small_kernels)
