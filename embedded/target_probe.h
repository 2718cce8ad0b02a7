// What the per-allocator images measure on the target, and how they report it:
// - instructions: SysTick counting the core clock, which under QEMU's `-icount shift=0` advances
//   one nanosecond per instruction (calibrated against a loop of known length);
// - heap: newlib's malloc family wrapped (--wrap): calls, and live bytes (usable size + the 8-byte
//   chunk header) of the blocks allocated since ResetHeapPeak() outside the harness, each block
//   tagged with its owner;
// - stack: the region below the caller's stack pointer painted before a call, scanned after;
// - output: lines written through semihosting.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace ftalloc::embedded {

struct HeapCounters {
  long calls = 0;             // malloc, calloc, realloc since start-up
  std::size_t live = 0;       // bytes held by the counted blocks
  std::size_t peak = 0;       // the largest `live` since ResetHeapPeak()
  std::size_t at_reset = 0;   // `live` at ResetHeapPeak()
};
const HeapCounters& Heap();
void ResetHeapPeak();
// While set, blocks allocated are the harness's (the problem read from flash), not the allocator's.
void SetHarnessAllocating(bool harness);

void StartClock();
std::uint32_t ClockNow();  // a down-counter of core clock ticks (24 bits)
std::uint32_t TicksBetween(std::uint32_t start, std::uint32_t end);
// Ticks taken by `iterations` turns of a two-instruction loop: instructions per tick follow.
std::uint32_t CalibrationTicks(std::uint32_t iterations);

// The stack region [sp − bytes, sp) filled with a pattern, and how deep below sp it was written.
constexpr std::size_t kPaintedStackBytes = 64 * 1024;
void PaintStackBelow(const void* stack_pointer);
std::size_t StackUsedBelow(const void* stack_pointer);

// A line of text on the host's standard output (semihosting).
class Line {
 public:
  Line& Text(std::string_view text);
  Line& Int(long value);
  Line& Hex(double value);  // the 16 hex digits of its bits
  void End();               // writes the line and a newline

 private:
  char buffer_[512];
  std::size_t length_ = 0;
  void Put(char c);
  void Flush();
};

}  // namespace ftalloc::embedded
