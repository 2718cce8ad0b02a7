#include "target_probe.h"

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>

extern "C" {
void* __real_malloc(std::size_t size);
void* __real_realloc(void* block, std::size_t size);
void __real_free(void* block);
void* __wrap_malloc(std::size_t size);
void* __wrap_calloc(std::size_t count, std::size_t size);
void* __wrap_realloc(void* block, std::size_t size);
void __wrap_free(void* block);
void* __wrap_memalign(std::size_t alignment, std::size_t size);
void* __wrap_aligned_alloc(std::size_t alignment, std::size_t size);
}

namespace ftalloc::embedded {
namespace {

constexpr std::size_t kChunkHeader = 8;  // newlib's malloc, 32-bit

HeapCounters heap;
bool harness_allocating = false;
bool counting = false;  // set by ResetHeapPeak(): blocks allocated since, outside the harness, count

// Every block carries a header naming its owner, so that a free is charged to whoever allocated:
// the allocator (counted) or the start-up and the harness (the problem and solution objects it
// passes in). It sits right before the block returned (16 bytes: newlib's 8-byte alignment is
// kept); an over-aligned block (memalign, for the allocators' 64-byte-aligned members) starts
// further into its raw block, which the header points to.
enum class Owner : std::uint32_t { kOther = 0x0DD0B10Cu, kCounted = 0xC0C0A110u };
struct alignas(8) Header {
  Owner owner;
  std::uint32_t bytes;  // what the block costs without this header: usable size + chunk header − 16
  void* raw;            // what newlib's malloc returned
};
static_assert(sizeof(Header) == 16);

Header* HeaderOf(void* block) { return static_cast<Header*>(block) - 1; }

// The block at `offset` (≥ sizeof(Header)) into `raw`, its header before it.
void* Tag(void* raw, std::size_t offset = sizeof(Header)) {
  if (raw == nullptr) return nullptr;
  void* block = static_cast<char*>(raw) + offset;
  Header* header = HeaderOf(block);
  const bool counted = counting && !harness_allocating;
  header->owner = counted ? Owner::kCounted : Owner::kOther;
  header->bytes = static_cast<std::uint32_t>(malloc_usable_size(raw) + kChunkHeader - sizeof(Header));
  header->raw = raw;
  if (counted) {
    heap.live += header->bytes;
    heap.peak = std::max(heap.peak, heap.live);
  }
  return block;
}

// The raw block of `block`, its bytes no longer counted.
void* Untag(void* block) {
  Header* header = HeaderOf(block);
  if (header->owner == Owner::kCounted) heap.live -= header->bytes;
  return header->raw;
}

}  // namespace

const HeapCounters& Heap() { return heap; }
void ResetHeapPeak() {
  counting = true;
  heap.peak = heap.at_reset = heap.live;
}
void SetHarnessAllocating(bool harness) { harness_allocating = harness; }

namespace {
// SysTick (ARMv7-M): CSR enable | processor clock, reload the full 24 bits.
volatile std::uint32_t& SysTick(std::uintptr_t address) { return *reinterpret_cast<volatile std::uint32_t*>(address); }
}  // namespace
void StartClock() {
  SysTick(0xE000E014u) = 0x00FFFFFFu;  // RVR
  SysTick(0xE000E018u) = 0;            // CVR
  SysTick(0xE000E010u) = 5u;           // CSR
}
std::uint32_t ClockNow() { return SysTick(0xE000E018u); }
std::uint32_t TicksBetween(std::uint32_t start, std::uint32_t end) { return (start - end) & 0x00FFFFFFu; }

std::uint32_t CalibrationTicks(std::uint32_t iterations) {
  const std::uint32_t start = ClockNow();
  __asm volatile("1: subs %0, %0, #1\n bne 1b" : "+r"(iterations) : : "cc");
  return TicksBetween(start, ClockNow());
}

// The top 256 bytes stay unpainted: the painting function's own frame may lie there (a call
// reaching no deeper is reported as 256 bytes deep).
constexpr std::uint32_t kPaint = 0xA5C3E10Fu;
constexpr std::size_t kUnpaintedWords = 64;
void PaintStackBelow(const void* stack_pointer) {
  auto* top = static_cast<volatile std::uint32_t*>(const_cast<void*>(stack_pointer));
  for (std::size_t k = kUnpaintedWords + 1; k <= kPaintedStackBytes / 4; ++k) top[-static_cast<std::ptrdiff_t>(k)] = kPaint;
}
std::size_t StackUsedBelow(const void* stack_pointer) {
  const auto* top = static_cast<const volatile std::uint32_t*>(stack_pointer);
  std::size_t untouched = 0;
  while (untouched < kPaintedStackBytes / 4 &&
         top[-static_cast<std::ptrdiff_t>(kPaintedStackBytes / 4 - untouched)] == kPaint) {
    ++untouched;
  }
  return std::max(kPaintedStackBytes - 4 * untouched, 4 * kUnpaintedWords);
}

Line& Line::Text(std::string_view text) {
  for (const char c : text) Put(c);
  return *this;
}
Line& Line::Int(long value) {
  char digits[24];
  int count = 0;
  const bool negative = value < 0;
  unsigned long magnitude = negative ? 0ul - static_cast<unsigned long>(value) : static_cast<unsigned long>(value);
  do {
    digits[count++] = static_cast<char>('0' + magnitude % 10);
    magnitude /= 10;
  } while (magnitude != 0);
  if (negative) Put('-');
  while (count > 0) Put(digits[--count]);
  return *this;
}
Line& Line::Hex(double value) {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  for (int shift = 60; shift >= 0; shift -= 4) Put("0123456789abcdef"[(bits >> shift) & 0xF]);
  return *this;
}
void Line::End() {
  Put('\n');
  Flush();
}
void Line::Put(char c) {
  if (length_ == sizeof buffer_) Flush();
  buffer_[length_++] = c;
}
void Line::Flush() {
  if (length_ != 0) write(1, buffer_, length_);
  length_ = 0;
}

}  // namespace ftalloc::embedded

namespace probe = ftalloc::embedded;

extern "C" {
void* __wrap_malloc(std::size_t size) {
  ++probe::heap.calls;
  return probe::Tag(__real_malloc(size + sizeof(probe::Header)));
}
void* __wrap_calloc(std::size_t count, std::size_t size) {
  if (size != 0 && count > (SIZE_MAX - sizeof(probe::Header)) / size) return nullptr;
  void* block = __wrap_malloc(count * size);
  if (block != nullptr) std::memset(block, 0, count * size);
  return block;
}
void* __wrap_realloc(void* block, std::size_t size) {
  if (block == nullptr) return __wrap_malloc(size);
  probe::Header* header = probe::HeaderOf(block);
  if (header->raw != header) {  // over-aligned: a new block, the old one freed
    void* moved = __wrap_malloc(size);
    if (moved != nullptr) {
      const std::size_t held = malloc_usable_size(header->raw) -
                               static_cast<std::size_t>(static_cast<char*>(block) - static_cast<char*>(header->raw));
      std::memcpy(moved, block, std::min(size, held));
      __wrap_free(block);
    }
    return moved;
  }
  ++probe::heap.calls;
  const probe::Header kept = *header;
  probe::Untag(block);
  void* raw = __real_realloc(header, size + sizeof(probe::Header));
  if (raw == nullptr) {  // the old block stays, with its owner
    *header = kept;
    if (kept.owner == probe::Owner::kCounted) probe::heap.live += kept.bytes;
    return nullptr;
  }
  return probe::Tag(raw);
}
void* __wrap_memalign(std::size_t alignment, std::size_t size) {
  if (alignment <= alignof(probe::Header)) return __wrap_malloc(size);
  ++probe::heap.calls;
  void* raw = __real_malloc(size + alignment + sizeof(probe::Header));
  if (raw == nullptr) return nullptr;
  const std::uintptr_t first = reinterpret_cast<std::uintptr_t>(raw) + sizeof(probe::Header);
  const std::uintptr_t aligned = (first + alignment - 1) & ~(static_cast<std::uintptr_t>(alignment) - 1);
  return probe::Tag(raw, aligned - reinterpret_cast<std::uintptr_t>(raw));
}
void* __wrap_aligned_alloc(std::size_t alignment, std::size_t size) { return __wrap_memalign(alignment, size); }
void __wrap_free(void* block) {
  if (block != nullptr) __real_free(probe::Untag(block));
}
}
