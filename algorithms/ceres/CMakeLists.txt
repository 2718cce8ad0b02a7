# ftalloc::ceres — the Ceres-based reference allocator, apart from ftalloc::algorithms so that
# a deployment links no Ceres.
add_library(ftalloc_ceres src/ceres_wls_allocator.cpp)
add_library(ftalloc::ceres ALIAS ftalloc_ceres)
target_include_directories(ftalloc_ceres PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ftalloc_ceres PUBLIC ftalloc::algorithms PRIVATE ftalloc::algorithms_internal Ceres::ceres)
