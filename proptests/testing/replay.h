// `<test program> --replay FILE`: a kept counterexample solved again by the allocators under test.
#pragma once

#include <string>
#include <vector>

namespace ftalloc::proptest {

// Solves the problem (or sequence, on one instance per allocator) in `file` with each of
// `allocators`, printing each answer as solution JSON and then any plugin defect. 0, 3 when a
// plugin answered out of contract, 2 when the file cannot be read or an allocator is unknown.
int ReplayCounterexample(const std::string& file, const std::vector<std::string>& allocators);

}  // namespace ftalloc::proptest
