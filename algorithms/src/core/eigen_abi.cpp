#include "ftalloc/eigen_abi.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace ftalloc {

EigenAbi LibraryEigenAbi() noexcept { return kEigenAbiHere; }

bool LinkedEigenAllocatorIsLibrarys() noexcept {
  // Through pointers, so that the linked copies run rather than this file's inlined bodies.
  void* (*volatile allocate)(std::size_t) = &Eigen::internal::aligned_malloc;
  void (*volatile release)(void*) = &Eigen::internal::aligned_free;
  // A copy with another alignment returns std::malloc's 16-byte blocks: one in four of them
  // 64-aligned by chance, so 16 blocks all aligned leave a 4⁻¹⁶ chance of a wrong yes. With no
  // alignment (the Cortex-M build) every copy is std::malloc: nothing to tell apart.
  if constexpr (EIGEN_DEFAULT_ALIGN_BYTES == 0) return true;
  constexpr int kBlocks = 16;
  void* blocks[kBlocks];
  bool aligned = true;
  for (void*& block : blocks) {
    block = allocate(4);
    aligned = aligned && reinterpret_cast<std::uintptr_t>(block) % std::max(EIGEN_DEFAULT_ALIGN_BYTES, 1) == 0;
  }
  for (void* block : blocks) release(block);
  return aligned;
}

}  // namespace ftalloc
