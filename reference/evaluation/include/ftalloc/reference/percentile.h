// The one percentile used by every latency summary of ftalloc::reference (compare, recommend).
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace ftalloc::reference {

// The value at index ⌊fraction · n⌋ (clamped to n − 1) of the sorted values — nearest rank from
// below, so Percentile(v, 0.5) of an even count is the upper median; 0 when there are none.
inline double Percentile(std::vector<double> values, double fraction) {
  if (values.empty()) return 0.0;
  const std::size_t index = std::min(values.size() - 1, static_cast<std::size_t>(fraction * values.size()));
  std::nth_element(values.begin(), values.begin() + static_cast<long>(index), values.end());
  return values[index];
}

}  // namespace ftalloc::reference
