#include "allocation_counter.h"

#include <malloc.h>

#include <atomic>
#include <cerrno>
#include <cstddef>

// Sanitizers that replace malloc themselves: interposing it too would bypass their allocator.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || defined(__SANITIZE_HWADDRESS__)
#define FTALLOC_COUNT_WITH_SANITIZER_HOOKS 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer) || __has_feature(hwaddress_sanitizer)
#define FTALLOC_COUNT_WITH_SANITIZER_HOOKS 1
#endif
#endif

namespace {

// Constant-initialized, so it is usable by the first malloc of the process, before any
// dynamic initializer has run.
constinit std::atomic<std::uint64_t> allocations{0};
constinit std::atomic<std::uint64_t> deallocations{0};
// While counting_bytes: usable bytes handed out less those freed (unsigned: differences wrap
// to the true value). Off by default, so that a program pays one load per call for it.
constinit std::atomic<std::uint64_t> bytes_in_use{0};
constinit std::atomic<bool> counting_bytes{false};

inline void CountAllocation() noexcept { allocations.fetch_add(1, std::memory_order_relaxed); }
inline void CountDeallocation() noexcept { deallocations.fetch_add(1, std::memory_order_relaxed); }
inline bool CountingBytes() noexcept { return counting_bytes.load(std::memory_order_relaxed); }
inline void AddBytes(std::size_t bytes) noexcept { bytes_in_use.fetch_add(bytes, std::memory_order_relaxed); }
inline void RemoveBytes(std::size_t bytes) noexcept { bytes_in_use.fetch_sub(bytes, std::memory_order_relaxed); }

}  // namespace

// Referenced through the linker flag -u of the CMake target, so the archive member holding the
// interposed functions is linked even into a program that calls nothing of this file.
extern "C" {
int ftalloc_allocation_counter_anchor = 0;
}

namespace ftalloc::testing {

std::uint64_t AllocationCount() noexcept { return allocations.load(std::memory_order_relaxed); }
std::uint64_t DeallocationCount() noexcept {
  return deallocations.load(std::memory_order_relaxed);
}
std::uint64_t HeapBytesInUse() noexcept { return bytes_in_use.load(std::memory_order_relaxed); }
void CountHeapBytes(bool on) noexcept { counting_bytes.store(on, std::memory_order_relaxed); }

}  // namespace ftalloc::testing

#ifdef FTALLOC_COUNT_WITH_SANITIZER_HOOKS

#if __has_include(<sanitizer/allocator_interface.h>)
#include <sanitizer/allocator_interface.h>
#else
// GCC ships no allocator_interface.h, but its sanitizer runtimes export the function.
extern "C" int __sanitizer_install_malloc_and_free_hooks(
    void (*malloc_hook)(const volatile void* pointer, std::size_t size),
    void (*free_hook)(const volatile void* pointer));
extern "C" std::size_t __sanitizer_get_allocated_size(const volatile void* pointer);
#endif

namespace {

void OnMalloc(const volatile void* /*pointer*/, std::size_t size) {
  CountAllocation();
  if (CountingBytes()) AddBytes(size);
}
void OnFree(const volatile void* pointer) {
  if (pointer == nullptr) return;
  CountDeallocation();
  if (CountingBytes()) RemoveBytes(__sanitizer_get_allocated_size(pointer));
}

// Installed before main(); the runtime accepts a handful of hook pairs per process.
const bool hooks_installed = __sanitizer_install_malloc_and_free_hooks(OnMalloc, OnFree) != 0;

}  // namespace

namespace ftalloc::testing {
const char* AllocationCountingMethod() noexcept {
  return hooks_installed ? "sanitizer hooks" : "sanitizer hooks (installation failed)";
}
}  // namespace ftalloc::testing

#else  // glibc interposition

// glibc's own entry points, which its malloc/free wrap; not declared in any header.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void __libc_free(void* pointer);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void* __libc_valloc(std::size_t size);
void* __libc_pvalloc(std::size_t size);
}

namespace ftalloc::testing {
const char* AllocationCountingMethod() noexcept { return "glibc interposition"; }
}  // namespace ftalloc::testing

namespace {

// Adds a new block's usable size to the bytes in use; passes the pointer through.
void* Held(void* pointer) noexcept {
  if (pointer != nullptr && CountingBytes()) AddBytes(malloc_usable_size(pointer));
  return pointer;
}

}  // namespace

// Definitions in the executable take precedence over libc.so's for every caller in the process
// (libstdc++'s operator new included). The noexcept matches glibc's __THROW declarations.
extern "C" {

void* malloc(std::size_t size) noexcept {
  CountAllocation();
  return Held(__libc_malloc(size));
}

void* calloc(std::size_t count, std::size_t size) noexcept {
  CountAllocation();
  return Held(__libc_calloc(count, size));
}

void* realloc(void* pointer, std::size_t size) noexcept {
  if (size == 0 && pointer != nullptr) {
    CountDeallocation();  // glibc: realloc(p, 0) frees p
  } else {
    CountAllocation();
  }
  const std::size_t old_bytes = pointer != nullptr && CountingBytes() ? malloc_usable_size(pointer) : 0;
  void* moved = __libc_realloc(pointer, size);
  if (moved != nullptr || size == 0) {  // else p is untouched
    RemoveBytes(old_bytes);
    Held(moved);
  }
  return moved;
}

void* reallocarray(void* pointer, std::size_t count, std::size_t size) noexcept {
  std::size_t bytes = 0;
  if (__builtin_mul_overflow(count, size, &bytes)) {
    errno = ENOMEM;
    return nullptr;
  }
  return realloc(pointer, bytes);
}

void free(void* pointer) noexcept {
  if (pointer != nullptr) {
    CountDeallocation();
    if (CountingBytes()) RemoveBytes(malloc_usable_size(pointer));
  }
  __libc_free(pointer);
}

void* memalign(std::size_t alignment, std::size_t size) noexcept {
  CountAllocation();
  return Held(__libc_memalign(alignment, size));
}

void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  CountAllocation();
  return Held(__libc_memalign(alignment, size));
}

int posix_memalign(void** result, std::size_t alignment, std::size_t size) noexcept {
  const bool power_of_two = alignment != 0 && (alignment & (alignment - 1)) == 0;
  if (!power_of_two || alignment % sizeof(void*) != 0) return EINVAL;
  CountAllocation();
  void* pointer = Held(__libc_memalign(alignment, size));
  if (pointer == nullptr) return ENOMEM;
  *result = pointer;
  return 0;
}

void* valloc(std::size_t size) noexcept {
  CountAllocation();
  return Held(__libc_valloc(size));
}

void* pvalloc(std::size_t size) noexcept {
  CountAllocation();
  return Held(__libc_pvalloc(size));
}

}  // extern "C"

#endif  // FTALLOC_COUNT_WITH_SANITIZER_HOOKS
