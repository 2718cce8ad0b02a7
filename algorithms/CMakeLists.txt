# ftalloc::algorithms — every allocator behind the one interface. Depends on Eigen only, so a
# deployment links nothing else.
add_library(ftalloc_algorithms
  # core: the interface, registry, validation, the fault model, what `exact` means
  src/core/allocator.cpp
  src/core/allocator_vehicle.cpp
  src/core/allocator_factories.cpp
  src/core/builtin_allocators.cpp
  src/core/decimal_digits.cpp
  src/core/demand_met.cpp
  src/core/effective_problem_builder.cpp
  src/core/eigen_abi.cpp
  src/core/health.cpp
  src/core/message_format.cpp
  src/core/registry.cpp
  src/core/status.cpp
  src/core/validation.cpp
  # pseudo_inverse: eq. 37 and its variants, the paper's two-stage method
  src/pseudo_inverse/clipped_pseudo_inverse_allocator.cpp
  src/pseudo_inverse/eigen_matrix_pseudo_inverse.cpp
  src/pseudo_inverse/factored_pseudo_inverse.cpp
  src/pseudo_inverse/pseudo_inverse_allocator.cpp
  src/pseudo_inverse/pseudo_inverse_decompositions.cpp
  src/pseudo_inverse/pseudo_inverse_qp_allocator.cpp
  src/pseudo_inverse/pseudo_inverse_steps.cpp
  src/pseudo_inverse/redistributed_pseudo_inverse_allocator.cpp
  # active_set: the box-constrained active-set method (paper eqs. 43–49), its QR and factor cache
  src/active_set/box_active_set.cpp
  src/active_set/box_multipliers.cpp
  src/active_set/box_subproblem.cpp
  src/active_set/cycle_guard.cpp
  src/active_set/free_column_qr.cpp
  # exact: the WLS, MIN-NORM and SLS allocators on it, the SLS solver and the WLS weights
  src/exact/active_set_sls_allocator.cpp
  src/exact/active_set_wls_allocator.cpp
  src/exact/closest_attainable_polish.cpp
  src/exact/sls_solver.cpp
  src/exact/wls_weights.cpp
  # float32: the float allocators and the boundary that normalises for them
  src/float32/active_set_sls_f32.cpp
  src/float32/active_set_wls_f32.cpp
  src/float32/float_boundary.cpp
  src/float32/pseudo_inverse_qp_f32.cpp
  # compact: WLS by a plain primal active set, small code for flash-limited targets
  src/compact/compact_wls_allocator.cpp
  src/compact/compact_wls_solver.cpp
  # prioritized: axis groups met in priority order (lexicographic), then least effort
  src/prioritized/prioritized_allocator.cpp
  # heuristics: the autopilots' allocators (PX4's sequential desaturation)
  src/heuristics/px4_sequential_desaturation.cpp
)
add_library(ftalloc::algorithms ALIAS ftalloc_algorithms)
set_target_properties(ftalloc_algorithms PROPERTIES EXPORT_NAME algorithms OUTPUT_NAME ftalloc_algorithms
  POSITION_INDEPENDENT_CODE ON)
# Public: algorithms/include/ftalloc (installed). Internal: the headers beside their sources in
# src/<folder>/, found by name; in-tree tests, benchmarks and the reference library see them
# through ftalloc::algorithms_internal, which is not installed.
target_include_directories(ftalloc_algorithms PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
set(FTALLOC_ALGORITHMS_INTERNAL_INCLUDES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/core ${CMAKE_CURRENT_SOURCE_DIR}/src/kernels
  ${CMAKE_CURRENT_SOURCE_DIR}/src/pseudo_inverse ${CMAKE_CURRENT_SOURCE_DIR}/src/active_set
  ${CMAKE_CURRENT_SOURCE_DIR}/src/exact ${CMAKE_CURRENT_SOURCE_DIR}/src/float32
  ${CMAKE_CURRENT_SOURCE_DIR}/src/compact ${CMAKE_CURRENT_SOURCE_DIR}/src/prioritized
  ${CMAKE_CURRENT_SOURCE_DIR}/src/heuristics)
target_include_directories(ftalloc_algorithms PRIVATE ${FTALLOC_ALGORITHMS_INTERNAL_INCLUDES})
target_link_libraries(ftalloc_algorithms PUBLIC Eigen3::Eigen)
# Eigen's ABI, the same in the library and in every target linking it (exported with the
# package), whatever the -m flags: 64 is the largest alignment any SIMD level picks, so fixed-size
# layouts and Eigen's heap allocator (EIGEN_DEFAULT_ALIGN_BYTES) agree too (docs/library.md).
# A Cortex-M has no SIMD Eigen uses: no alignment, which would pad every heap block by up to 64
# bytes and every fixed-size member to 64 for nothing.
if(FTALLOC_EMBEDDED)
  target_compile_definitions(ftalloc_algorithms PUBLIC EIGEN_DONT_VECTORIZE EIGEN_MAX_ALIGN_BYTES=0
                                                       EIGEN_MAX_STATIC_ALIGN_BYTES=0)
else()
  target_compile_definitions(ftalloc_algorithms PUBLIC EIGEN_MAX_ALIGN_BYTES=64 EIGEN_MAX_STATIC_ALIGN_BYTES=64)
endif()
target_compile_features(ftalloc_algorithms PUBLIC cxx_std_20)

add_library(ftalloc_algorithms_internal INTERFACE)
add_library(ftalloc::algorithms_internal ALIAS ftalloc_algorithms_internal)
target_include_directories(ftalloc_algorithms_internal INTERFACE ${FTALLOC_ALGORITHMS_INTERNAL_INCLUDES})
target_link_libraries(ftalloc_algorithms_internal INTERFACE ftalloc_algorithms)

if(FTALLOC_EMBEDDED)  # the cross build: the library alone (embedded/ holds its images)
  # Eigen takes its products' temporaries from alloca where it recognises one (Linux, macOS)
  # and from the heap otherwise, on every call; newlib's it does not recognise. The stack, then.
  target_compile_definitions(ftalloc_algorithms PUBLIC EIGEN_ALLOCA=__builtin_alloca)
  # compact-wls exists for small code: -O3's unrolling and peeling of its short loops made it
  # 0.4 KB larger on the Cortex-M7 and 1 % slower than -O2.
  set_source_files_properties(src/compact/compact_wls_allocator.cpp src/compact/compact_wls_solver.cpp
    PROPERTIES COMPILE_OPTIONS -O2)
  # FTALLOC_SMALL_KERNELS: the small kernels at their run-time sizes, one copy each instead of one
  # per m (kernels/static_size.h). Where double is software (Cortex-M4F) unrolling buys little
  # and costs flash; where it is hardware (Cortex-M7) it buys 4–28 % of a solve.
  if(FTALLOC_SMALL_KERNELS)
    target_compile_definitions(ftalloc_algorithms PUBLIC FTALLOC_SMALL_KERNELS=1)
  endif()
  return()
endif()

# Counts the heap allocations and bytes of the process (tests/support/allocation_counter.h): the
# tests' allocation-free checks and the footprint the CLI reports. STATIC, and pulled into every
# program that links it (-u), so the interposed malloc family is always in.
add_library(ftalloc_allocation_counter STATIC tests/support/allocation_counter.cpp)
add_library(ftalloc::allocation_counter ALIAS ftalloc_allocation_counter)
set_target_properties(ftalloc_allocation_counter PROPERTIES POSITION_INDEPENDENT_CODE ON)  # the Python module links it
target_include_directories(ftalloc_allocation_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tests/support)
target_compile_features(ftalloc_allocation_counter PUBLIC cxx_std_20)
target_link_options(ftalloc_allocation_counter INTERFACE "LINKER:--undefined=ftalloc_allocation_counter_anchor")

add_subdirectory(ceres)

if(FTALLOC_BUILD_TESTS)
  add_subdirectory(tests)
endif()
