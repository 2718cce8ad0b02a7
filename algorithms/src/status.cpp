#include "ftalloc/status.h"

#include <cstdarg>
#include <cstdio>
#include <cstring>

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

}  // namespace ftalloc
