// The heap an allocator object holds: measured, not declared, as the usable bytes of the blocks
// it holds (the allocation counter's malloc, malloc_usable_size) after Registry::Create and
// after it has solved problems of a given size — the RAM a flight controller sets aside for it.
#pragma once

#include <cstddef>
#include <optional>

#include "ftalloc/registry.h"

namespace ftalloc::reference {

struct AllocatorFootprint {
  int axes = 0, actuators = 0;  // the size it was measured at (m, n)
  std::size_t created_bytes = 0;  // held after Create(), before any problem
  std::size_t sized_bytes = 0;    // held after solving every probe problem of size (m, n)
};

// Creates `allocator` and solves a fixed set of (m, n) probe problems with it (attainable,
// unattainable, one actuator failed, one stuck, rate-limited; each twice, so that warm paths
// and caches fill), reading the heap in use after each. Returns nullopt where the heap cannot be
// read (the counter's sanitizer hooks not installed). Not thread-safe: another thread
// allocating meanwhile is counted.
std::optional<AllocatorFootprint> MeasureFootprint(const RegisteredAllocator& allocator, int axes, int actuators);

// The size `list --json` and the report state the footprint at: m = 6, n = 16, the largest
// vehicle the embedded target (issue: ≤ 16 KB per allocator object) is set for.
inline constexpr int kFootprintAxes = 6;
inline constexpr int kFootprintActuators = 16;

}  // namespace ftalloc::reference
