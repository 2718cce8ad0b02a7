// The heap one allocator object holds (MeasureFootprint): measured for every registered
// allocator, and what the factor cache's entries cost, at (6,16).
#include <gtest/gtest.h>

#include "ftalloc/allocators.h"
#include "ftalloc/reference/all_allocators.h"
#include "ftalloc/reference/allocator_footprint.h"

namespace ftalloc::reference {
namespace {

RegisteredAllocator WlsWithCache(int entries) {
  ActiveSetWlsOptions options = ActiveSetWlsOptionsFor<double>();
  options.active_set.factor_cache_entries = entries;
  RegisteredAllocator entry;
  entry.name = "active-set-wls";
  entry.create = [options] { return MakeActiveSetWls<double>(WarmStart::kCold, options); };
  return entry;
}

TEST(AllocatorFootprint, EveryAllocatorIsMeasuredOnceSized) {
  for (const RegisteredAllocator& entry : AllAllocators().entries()) {
    const auto footprint = MeasureFootprint(entry, kFootprintAxes, kFootprintActuators);
    if (!footprint) GTEST_SKIP() << "the heap cannot be read in this build";
    EXPECT_GT(footprint->created_bytes, 0u) << entry.name;
    // Sizing for (6,16) takes at least B's 6·16 doubles (the allocator keeps some copy of it).
    EXPECT_GE(footprint->sized_bytes, footprint->created_bytes + 6 * 16 * sizeof(float)) << entry.name;
  }
}

// Each entry is the packed lower triangle of a Cholesky factor at the fixed capacity kMaxAxes
// (21 doubles) plus its key and flags: between 21 and 32 doubles. 256 entries against 8 is 248.
TEST(AllocatorFootprint, TheFactorCacheCostsWhatItsEntriesHold) {
  const auto small = MeasureFootprint(WlsWithCache(8), 6, 16);
  const auto large = MeasureFootprint(WlsWithCache(256), 6, 16);
  const auto none = MeasureFootprint(WlsWithCache(0), 6, 16);
  if (!small || !large || !none) GTEST_SKIP() << "the heap cannot be read in this build";
  const double per_entry = double(large->sized_bytes - small->sized_bytes) / 248.0;
  EXPECT_GE(per_entry, 21 * sizeof(double));
  EXPECT_LE(per_entry, 32 * sizeof(double));
  EXPECT_LT(none->sized_bytes, small->sized_bytes);
  // None of it is held before the workspace is sized: creation costs the same but for the
  // heap's rounding of a reused block (usable bytes), less than one entry's 21 doubles.
  const std::size_t created_apart = large->created_bytes > small->created_bytes
                                        ? large->created_bytes - small->created_bytes
                                        : small->created_bytes - large->created_bytes;
  EXPECT_LT(created_apart, 21 * sizeof(double));
}

// The embedded default keeps the exact WLS allocators within a bound a flight controller can
// afford (docs/library.md, "Memory footprint"): a factor cache sized for a host would not be.
TEST(AllocatorFootprint, TheDefaultWlsAllocatorHoldsLessThan32KiB) {
  for (const char* name : {"active-set-wls", "warm-active-set-wls", "active-set-wls-f32"}) {
    const auto footprint = MeasureFootprint(*AllAllocators().Find(name), kFootprintAxes, kFootprintActuators);
    if (!footprint) GTEST_SKIP() << "the heap cannot be read in this build";
    EXPECT_LE(footprint->sized_bytes, 32u * 1024u) << name;
  }
}

}  // namespace
}  // namespace ftalloc::reference
