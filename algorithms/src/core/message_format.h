// printf's bytes for the conversions the allocators' messages use, written without the printf
// family: newlib's is ~20 KB of a Cortex-M image (more than an allocator's own code), and
// vsnprintf costs ~300 instructions for a "%d" and ~1000 for a "%.4g" on the per-cycle path.
#pragma once

#include <cstdarg>
#include <cstddef>
#include <string_view>

#include "cold.h"

namespace ftalloc::message_format {

// Appends to the C string held in buffer[0, capacity): at most capacity − length − 1 more
// characters, then the terminator, exactly as vsnprintf truncates. Never allocates.
class Appender {
 public:
  Appender(char* buffer, std::size_t capacity) noexcept;  // capacity ≥ 1, buffer terminated

  // Messages are written when a cycle fails or its message is read, not on every cycle: the
  // formatting is FTALLOC_COLD, compiled for size.
  FTALLOC_COLD void Text(std::string_view text) noexcept;
  FTALLOC_COLD void Integer(long long value) noexcept;              // "%lld"
  FTALLOC_COLD void General(double value, int precision) noexcept;  // "%.<precision>g", precision 0..99

  // `format` as vsnprintf would write it, for the conversions %d %i %u %c %s %g and %%, with
  // the length modifiers hh h l ll z and a precision (".N" or ".*"). A conversion outside that
  // set (a width, a flag, %f, %x…) is copied as its own text, so a message never reads an
  // argument it was not given the type of.
  FTALLOC_COLD void Formatted(const char* format, std::va_list args) noexcept;

 private:
  char* buffer_;
  std::size_t capacity_;
  std::size_t length_;  // characters before the terminator
};

}  // namespace ftalloc::message_format
