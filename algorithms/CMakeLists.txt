# ftalloc::algorithms — every allocator behind the one interface. Depends on Eigen only, so a
# deployment links nothing else.
add_library(ftalloc_algorithms
  # core: the interface, registry, validation, the fault model, what `exact` means
  src/core/allocator.cpp
  src/core/builtin_allocators.cpp
  src/core/demand_met.cpp
  src/core/effective_problem_builder.cpp
  src/core/health.cpp
  src/core/registry.cpp
  src/core/status.cpp
  src/core/validation.cpp
  # pseudo_inverse: eq. 37 and its variants, the paper's two-stage method
  src/pseudo_inverse/clipped_pseudo_inverse_allocator.cpp
  src/pseudo_inverse/factored_pseudo_inverse.cpp
  src/pseudo_inverse/factored_pseudo_inverse_allocator.cpp
  src/pseudo_inverse/fault_weighted_pseudo_inverse.cpp
  src/pseudo_inverse/pseudo_inverse_allocator.cpp
  src/pseudo_inverse/pseudo_inverse_qp_allocator.cpp
  src/pseudo_inverse/pseudo_inverse_steps.cpp
  src/pseudo_inverse/redistributed_pseudo_inverse_allocator.cpp
  src/pseudo_inverse/weighted_pseudo_inverse.cpp
  src/pseudo_inverse/weighted_pseudo_inverse_allocator.cpp
  # active_set: the box active set (WLS), MIN-NORM / SLS, their QR and weights
  src/active_set/active_set_sls_allocator.cpp
  src/active_set/active_set_wls_allocator.cpp
  src/active_set/box_active_set.cpp
  src/active_set/box_multipliers.cpp
  src/active_set/box_subproblem.cpp
  src/active_set/closest_attainable_polish.cpp
  src/active_set/cycle_guard.cpp
  src/active_set/free_column_qr.cpp
  src/active_set/sls_solver.cpp
  src/active_set/wls_weights.cpp
  # float32: the float allocators and the boundary that normalises for them
  src/float32/active_set_sls_f32.cpp
  src/float32/active_set_wls_f32.cpp
  src/float32/float_boundary.cpp
  src/float32/pseudo_inverse_qp_f32.cpp
  # prioritized: axis groups met in priority order (lexicographic), then least effort
  src/prioritized/prioritized_allocator.cpp
  # heuristics: the autopilots' allocators (PX4's sequential desaturation)
  src/heuristics/px4_sequential_desaturation.cpp
)
add_library(ftalloc::algorithms ALIAS ftalloc_algorithms)
set_target_properties(ftalloc_algorithms PROPERTIES EXPORT_NAME algorithms OUTPUT_NAME ftalloc_algorithms
  POSITION_INDEPENDENT_CODE ON)
target_include_directories(ftalloc_algorithms PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# The internal headers (kernels, shared steps) are found by name from every folder of src/.
target_include_directories(ftalloc_algorithms PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/kernels ${CMAKE_CURRENT_SOURCE_DIR}/src/pseudo_inverse
  ${CMAKE_CURRENT_SOURCE_DIR}/src/active_set ${CMAKE_CURRENT_SOURCE_DIR}/src/prioritized
  ${CMAKE_CURRENT_SOURCE_DIR}/src/heuristics)
target_link_libraries(ftalloc_algorithms PUBLIC Eigen3::Eigen)
target_compile_features(ftalloc_algorithms PUBLIC cxx_std_20)

add_subdirectory(ceres)

if(FTALLOC_BUILD_TESTS)
  add_subdirectory(tests)
endif()
