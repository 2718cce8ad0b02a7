# ftalloc::ceres — the Ceres-based reference allocator, apart from ftalloc::algorithms so that
# a deployment links no Ceres.
#
# Ceres itself (Debian's static libceres.a, compiled with Eigen's default alignment) is linked
# only into ftalloc_ceres_bridge, a shared library compiled as Ceres is, exporting one function
# over plain arrays (bridge/ceres_bridge.h) and hiding every other symbol, Ceres' copies of
# Eigen's inline functions included: linked beside ftalloc's EIGEN_MAX_ALIGN_BYTES=64 code, the
# linker would keep one copy of each for both (an aligned_malloc of one setting, the matching
# free of the other).
add_library(ftalloc_ceres_bridge SHARED bridge/ceres_bridge.cpp)
target_include_directories(ftalloc_ceres_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/bridge)
target_compile_definitions(ftalloc_ceres_bridge PRIVATE FTALLOC_CERES_BRIDGE_BUILDING)
target_compile_features(ftalloc_ceres_bridge PRIVATE cxx_std_20)
set_target_properties(ftalloc_ceres_bridge PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(ftalloc_ceres_bridge PRIVATE Ceres::ceres)
target_link_options(ftalloc_ceres_bridge PRIVATE "LINKER:--exclude-libs,ALL" "LINKER:-Bsymbolic")

add_library(ftalloc_ceres src/ceres_wls_allocator.cpp)
add_library(ftalloc::ceres ALIAS ftalloc_ceres)
set_target_properties(ftalloc_ceres PROPERTIES POSITION_INDEPENDENT_CODE ON)  # linked into the Python module
target_include_directories(ftalloc_ceres PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ftalloc_ceres PUBLIC ftalloc::algorithms PRIVATE ftalloc::algorithms_internal ftalloc_ceres_bridge)
