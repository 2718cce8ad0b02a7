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
  described_ = false;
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

namespace {

// printf's "%.<precision>g" for 1e-4 ≤ |value| < 1 and precision ≤ 6 (the shortened
// pseudo-inverses' step fractions) in ~40 instructions where to_chars takes ~500. Returns the
// length written to `out` (≥ 12 bytes), or 0 outside that range or within 1e-6 of a rounding tie.
// Exact: p = |value|·10^(P−1−X), X = ⌊log10 |value|⌋, has < 1e-9 error, so rounding p gives
// printf's P digits unless p is that close to a tie; %g writes them fixed (−4 ≤ X < P).
std::size_t FormatSmallGeneral(double value, int precision, char* out) {
  const double a = std::abs(value);
  if (!(precision >= 1 && precision <= 6 && a >= 1e-4 && a < 1.0)) return 0;
  static constexpr double kPower[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10};
  static constexpr long kIntegerPower[] = {1, 10, 100, 1000, 10000, 100000, 1000000};
  int exponent = a >= 0.1 ? -1 : a >= 0.01 ? -2 : a >= 0.001 ? -3 : -4;  // X
  const double p = a * kPower[precision - 1 - exponent];
  const double whole = std::floor(p);
  const double fraction = p - whole;  // exact: p < 1e6
  if (std::abs(fraction - 0.5) < 1e-6) return 0;
  long digits = static_cast<long>(whole) + (fraction > 0.5 ? 1 : 0);
  if (digits < kIntegerPower[precision - 1] || digits > kIntegerPower[precision]) return 0;  // cannot happen
  if (digits == kIntegerPower[precision]) {  // rounded up to the next power of ten
    digits = kIntegerPower[precision - 1];
    ++exponent;
  }
  std::size_t length = 0;
  if (std::signbit(value)) out[length++] = '-';
  if (exponent == 0) {  // |value| rounded to 1: "1.000…" without its zeros
    out[length++] = '1';
    return length;
  }
  out[length++] = '0';
  out[length++] = '.';
  for (int k = 0; k < -exponent - 1; ++k) out[length++] = '0';
  char significant[8];
  for (int k = precision - 1; k >= 0; --k) {
    significant[k] = static_cast<char>('0' + digits % 10);
    digits /= 10;
  }
  int kept = precision;
  while (kept > 0 && significant[kept - 1] == '0') --kept;  // %g drops trailing zeros
  for (int k = 0; k < kept; ++k) out[length++] = significant[k];
  return length;
}

}  // namespace

void Solution::AppendGeneral(double value, int precision) noexcept {
  char small[16];
  if (const std::size_t length = FormatSmallGeneral(value, precision, small); length > 0) {
    AppendText(std::string_view(small, length));
    return;
  }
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

namespace {

// Starts the next clause: "; " unless the message is empty (message() returns the text so far:
// described_ is set before the words are written).
void NextClause(Solution& s) {
  if (!s.message().empty()) s.AppendText("; ");
}

// " i j …" for the set bits of `axes` below `count`.
void AppendAxes(Solution& s, std::uint64_t axes, long count) {
  for (long i = 0; i < std::min(count, 64L); ++i) {
    if ((axes >> i) & 1u) {
      s.AppendText(" ");
      s.AppendInteger(i);
    }
  }
}

void AppendPseudoInverseDiagnostics(Solution& s) {
  const Diagnostics& d = s.diagnostics;
  const long axes = s.tau_achieved.size();
  if (d.step_fraction < 1.0) {
    NextClause(s);
    s.AppendText("step shortened to ");
    s.AppendGeneral(d.step_fraction, 4);
    s.AppendText(" of the pseudo-inverse's");
  }
  if (d.clipped > 0) {
    NextClause(s);
    s.AppendInteger(d.clipped);
    s.AppendText(" actuator(s) clipped");
  }
  if (d.fixed_at_bound > 0) {
    NextClause(s);
    s.AppendInteger(d.fixed_at_bound);
    s.AppendText(" actuator(s) fixed at a bound in ");
    s.AppendInteger(s.iterations);
    s.AppendText(" pass(es)");
  }
  if (s.rank >= 0 && s.rank < axes) {
    NextClause(s);
    s.AppendText("rank ");
    s.AppendInteger(s.rank);
    s.AppendText(" < ");
    s.AppendInteger(axes);
    s.AppendText(" axes after faults");
    if (s.unreachable_axes != 0) {
      s.AppendText(" (unreachable axes:");
      AppendAxes(s, s.unreachable_axes, axes);
      s.AppendText(")");
    }
  }
  if (d.dropped_axes != 0) {
    NextClause(s);
    s.AppendText("dropped axes (sigma <= ");
    s.AppendGeneral(d.drop_threshold, 2);
    s.AppendText(" sigma_max):");
    AppendAxes(s, d.dropped_axes, axes);
  }
}

void AppendActiveSetDiagnostics(Solution& s) {
  const Diagnostics& d = s.diagnostics;
  if (d.penalty_stage) {
    NextClause(s);
    s.AppendText("penalty-stage answer (the exact stage failed): the effort only approximately least");
  }
  if (d.closest_attainable) {
    NextClause(s);
    s.AppendText("tau unattainable: closest attainable tau, least weighted norm (SLS)");
  }
  if (d.effort_polish_changes >= 0) {
    NextClause(s);
    s.AppendText("effort finished along B's null space by MIN-NORM (");
    s.AppendInteger(d.effort_polish_changes);
    s.AppendText(" working-set changes)");
  }
  if (d.clamped_demand_axis >= 0) {
    NextClause(s);
    s.AppendText("tau[");
    s.AppendInteger(d.clamped_demand_axis);
    s.AppendText("] clamped to ");
    s.AppendGeneral(d.clamped_demand, 3);
    s.AppendText(": gamma (w_v tau)^2 overflows");
  }
}

}  // namespace

std::string_view Solution::message() const noexcept {
  if (!described_) {
    described_ = true;
    const_cast<Solution*>(this)->DescribeDiagnostics();  // writes only the mutable message_
  }
  return message_.data();
}

void Solution::DescribeDiagnostics() noexcept {
  AppendPseudoInverseDiagnostics(*this);
  AppendActiveSetDiagnostics(*this);
  if (diagnostics.rate_pinned > 0) {
    NextClause(*this);
    AppendText("rate box misses the position box for ");
    AppendInteger(diagnostics.rate_pinned);
    AppendText(" actuator(s) (first ");
    AppendInteger(diagnostics.first_rate_pinned);
    AppendText("): at the nearest bound");
  }
}

}  // namespace ftalloc
