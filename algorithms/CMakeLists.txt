# ftalloc::algorithms — every allocator behind the one interface. Depends on Eigen only, so a
# deployment links nothing else.
add_library(ftalloc_algorithms
  src/active_set_sls_allocator.cpp
  src/active_set_sls_f32.cpp
  src/active_set_wls_allocator.cpp
  src/active_set_wls_f32.cpp
  src/allocator.cpp
  src/box_active_set.cpp
  src/builtin_allocators.cpp
  src/demand_met.cpp
  src/clipped_pseudo_inverse_allocator.cpp
  src/closest_attainable_polish.cpp
  src/effective_problem_builder.cpp
  src/free_column_qr.cpp
  src/factored_pseudo_inverse.cpp
  src/factored_pseudo_inverse_allocator.cpp
  src/fault_weighted_pseudo_inverse.cpp
  src/float_boundary.cpp
  src/health.cpp
  src/pseudo_inverse_qp_allocator.cpp
  src/pseudo_inverse_qp_f32.cpp
  src/pseudo_inverse_allocator.cpp
  src/pseudo_inverse_steps.cpp
  src/redistributed_pseudo_inverse_allocator.cpp
  src/registry.cpp
  src/sls_solver.cpp
  src/status.cpp
  src/validation.cpp
  src/weighted_pseudo_inverse.cpp
  src/weighted_pseudo_inverse_allocator.cpp
  src/wls_weights.cpp
)
add_library(ftalloc::algorithms ALIAS ftalloc_algorithms)
set_target_properties(ftalloc_algorithms PROPERTIES EXPORT_NAME algorithms OUTPUT_NAME ftalloc_algorithms
  POSITION_INDEPENDENT_CODE ON)
target_include_directories(ftalloc_algorithms PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(ftalloc_algorithms PUBLIC Eigen3::Eigen)
target_compile_features(ftalloc_algorithms PUBLIC cxx_std_20)

add_subdirectory(ceres)

if(FTALLOC_BUILD_TESTS)
  add_subdirectory(tests)
endif()
