#include "ftalloc/status.h"

#include <algorithm>
#include <cstdarg>

#include "message_format.h"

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
  message_[0] = '\0';
  std::va_list args;
  va_start(args, format);
  message_format::Appender(message_.data(), message_.size()).Formatted(format, args);
  va_end(args);
}

void Solution::AppendMessage(const char* format, ...) noexcept {
  std::va_list args;
  va_start(args, format);
  message_format::Appender(message_.data(), message_.size()).Formatted(format, args);
  va_end(args);
}

void Solution::AppendText(std::string_view text) noexcept {
  message_format::Appender(message_.data(), message_.size()).Text(text);
}

void Solution::AppendInteger(long value) noexcept {
  message_format::Appender(message_.data(), message_.size()).Integer(value);
}

void Solution::AppendGeneral(double value, int precision) noexcept {
  message_format::Appender(message_.data(), message_.size()).General(value, precision);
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
