// Counts every heap allocation in the process, so a test or a benchmark can prove that a
// region of code (one allocation cycle) does not touch the heap, and the bytes in use, so that
// the footprint of an allocator object can be measured (reference::MeasureFootprint).
//
// Linking the static library `ftalloc_allocation_counter` is all it takes: in a normal build it
// interposes glibc's malloc, calloc, realloc, reallocarray, free, aligned_alloc, posix_memalign,
// memalign, valloc and pvalloc (forwarding to __libc_malloc & co.), which also catches
// operator new (it calls malloc) and Eigen's aligned_malloc (it calls std::malloc). Under
// AddressSanitizer (or another sanitizer that owns malloc) interposition would fight the
// sanitizer's allocator, so the counter installs __sanitizer_install_malloc_and_free_hooks
// instead. Either way the counter is process-wide and atomic: allocations on any thread count.
#pragma once

#include <cstdint>

namespace ftalloc::testing {

// Heap allocations since the process started: malloc, calloc, realloc and reallocarray to a
// non-zero size, aligned_alloc, posix_memalign, memalign, valloc, pvalloc (and everything built
// on them: operator new, Eigen, std containers).
std::uint64_t AllocationCount() noexcept;
// Calls of free() with a non-null pointer (and realloc to size 0) since the process started.
std::uint64_t DeallocationCount() noexcept;
// While CountHeapBytes(true): the usable bytes (malloc_usable_size, or the size asked of a
// sanitizer's allocator) of the blocks handed out less those freed, so that the difference of
// two readings is what the code between them came to hold. Off by default (no cost but a load).
std::uint64_t HeapBytesInUse() noexcept;
void CountHeapBytes(bool on) noexcept;
// "glibc interposition" or "sanitizer hooks": how this build counts.
const char* AllocationCountingMethod() noexcept;

// Counts the heap allocations made between its construction and each call of count().
// Construct it after the inputs are built and read it before any assertion, so that neither
// the test framework's nor the setup's allocations are counted.
class ScopedAllocationCounter {
 public:
  ScopedAllocationCounter() noexcept
      : allocations_at_start_(AllocationCount()), deallocations_at_start_(DeallocationCount()) {}
  ScopedAllocationCounter(const ScopedAllocationCounter&) = delete;
  ScopedAllocationCounter& operator=(const ScopedAllocationCounter&) = delete;

  std::uint64_t count() const noexcept { return AllocationCount() - allocations_at_start_; }
  std::uint64_t deallocations() const noexcept {
    return DeallocationCount() - deallocations_at_start_;
  }

 private:
  std::uint64_t allocations_at_start_;
  std::uint64_t deallocations_at_start_;
};

}  // namespace ftalloc::testing
