// The Eigen settings that must be the same in ftalloc::algorithms and in every file that uses
// it: the alignment of fixed-size Eigen members (struct layout), what dynamic-size code may
// assume of a pointer, and how Eigen's heap blocks are allocated and freed (a Solution's
// vectors are resized in the library and freed in the caller). The installed target exports
// the library's values (cmake/install.cmake), so an application built with -march=native or
// any other -m flags agrees; docs/library.md says why 64.
#pragma once

#include <Eigen/Core>

namespace ftalloc {

struct EigenAbi {
  int max_align_bytes;         // EIGEN_MAX_ALIGN_BYTES
  int max_static_align_bytes;  // EIGEN_MAX_STATIC_ALIGN_BYTES
  int default_align_bytes;     // EIGEN_DEFAULT_ALIGN_BYTES: of Eigen's heap blocks
  bool malloc_already_aligned;  // EIGEN_MALLOC_ALREADY_ALIGNED: std::malloc, not Eigen's own

  friend bool operator==(const EigenAbi&, const EigenAbi&) = default;
};

// The settings ftalloc::algorithms was compiled with.
EigenAbi LibraryEigenAbi() noexcept;

// Whether the out-of-line Eigen::internal::aligned_malloc and aligned_free this program links
// are the library's: the linker keeps one copy of each inline function for every file, so a file
// compiled with other Eigen settings (a prebuilt static library with Eigen's default alignment,
// say) can supply the copy the library's own calls then use. Allocates and frees 16 blocks.
bool LinkedEigenAllocatorIsLibrarys() noexcept;

// The settings of the file that includes this header (constexpr: internal linkage, one per
// file, so comparing it with LibraryEigenAbi() checks this file against the library).
constexpr EigenAbi kEigenAbiHere{EIGEN_MAX_ALIGN_BYTES, EIGEN_MAX_STATIC_ALIGN_BYTES,
                                 EIGEN_DEFAULT_ALIGN_BYTES, EIGEN_MALLOC_ALREADY_ALIGNED != 0};

}  // namespace ftalloc
