// The correctly rounded decimal digits of a double, computed exactly with a small fixed-size
// big integer (docs/library.md#messages): printf's %g without printf, and without the ~100 KB of tables
// std::to_chars links for a precision on a Cortex-M.
#pragma once

#include "cold.h"

namespace ftalloc::message_format {

// The first `count` (1..99) significant digits of |value| (finite, ≠ 0) into digits[0, count),
// rounded to nearest with ties to even, as glibc's printf. Returns X, the decimal exponent of
// the first digit after rounding: |value| ≈ d₀.d₁d₂… × 10^X.
FTALLOC_COLD int RoundedDigits(double value, int count, char* digits) noexcept;

}  // namespace ftalloc::message_format
