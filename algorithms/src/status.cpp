#include "ftalloc/status.h"

#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <algorithm>

namespace ftalloc {

std::string_view ToString(Status status) noexcept {
  switch (status) {
    case Status::kNotRun: return "not-run";
    case Status::kExact: return "exact";
    case Status::kBestEffort: return "best-effort";
    case Status::kMaxIterations: return "max-iterations";
    case Status::kInvalidInput: return "invalid-input";
    case Status::kNumericalFailure: return "numerical-failure";
  }
  return "unknown";
}

std::optional<Status> ParseStatus(std::string_view text) noexcept {
  for (Status s : {Status::kNotRun, Status::kExact, Status::kBestEffort, Status::kMaxIterations,
                   Status::kInvalidInput, Status::kNumericalFailure}) {
    if (ToString(s) == text) return s;
  }
  return std::nullopt;
}

void Solution::SetMessage(const char* format, ...) noexcept {
  va_list args;
  va_start(args, format);
  std::vsnprintf(message_.data(), message_.size(), format, args);
  va_end(args);
}

void Solution::AppendMessage(const char* format, ...) noexcept {
  const std::size_t used = std::strlen(message_.data());
  if (used + 1 >= message_.size()) return;
  va_list args;
  va_start(args, format);
  std::vsnprintf(message_.data() + used, message_.size() - used, format, args);
  va_end(args);
}

void Solution::AppendText(std::string_view text) noexcept {
  const std::size_t used = std::strlen(message_.data());
  if (used + 1 >= message_.size()) return;
  // As vsnprintf: at most size − used − 1 characters, then the terminator.
  const std::size_t count = std::min(text.size(), message_.size() - used - 1);
  std::memcpy(message_.data() + used, text.data(), count);
  message_[used + count] = '\0';
}

void Solution::AppendInteger(long value) noexcept {
  char digits[24];
  const std::to_chars_result end = std::to_chars(digits, digits + sizeof digits, value);
  AppendText(std::string_view(digits, static_cast<std::size_t>(end.ptr - digits)));
}

void Solution::AppendGeneral(double value, int precision) noexcept {
  if (!std::isfinite(value)) {  // printf's spelling of inf and nan, rare: not worth matching by hand
    AppendMessage("%.*g", precision, value);
    return;
  }
  char digits[40];
  const std::to_chars_result end =
      std::to_chars(digits, digits + sizeof digits, value, std::chars_format::general, precision);
  if (end.ec != std::errc()) {
    AppendMessage("%.*g", precision, value);
    return;
  }
  AppendText(std::string_view(digits, static_cast<std::size_t>(end.ptr - digits)));
}

}  // namespace ftalloc
