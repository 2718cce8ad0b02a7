// Outcome of one allocation, and the solution it produced.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace ftalloc {

enum class Status {
  kNotRun,            // allocate() has not written this solution yet
  kExact,             // the allocator's problem was solved; B·u = τ within tolerance
  kBestEffort,        // τ is unattainable (or the heuristic could not meet it); u is feasible
  kMaxIterations,     // iteration cap reached; u is the best feasible iterate
  kInvalidInput,      // the problem was rejected; message names the field; u unchanged
  kNumericalFailure,  // an internal computation failed (non-finite result, out of memory)
};

// "exact", "best-effort", "max-iterations", "invalid-input", "numerical-failure", "not-run".
std::string_view ToString(Status status) noexcept;
std::optional<Status> ParseStatus(std::string_view text) noexcept;

// What happened in a solve beyond its status, as fields; allocate() resets it, each allocator
// sets what applies to it, and Solution::message() says the same in words.
struct Diagnostics {
  bool penalty_stage = false;       // MIN-NORM / SLS / the two-stage QP: the exact stage failed and
                                    // the penalty stage answered (effort only approximately least)
  bool closest_attainable = false;  // τ unattainable: the SLS answer, the closest attainable τ*
  int effort_polish_changes = -1;   // WLS: working-set changes of the kept effort polish; −1 none
  int clipped = 0;                  // pseudo-inverses: actuators clipped to a bound (eq. 38)
  int fixed_at_bound = 0;           // redistributed pseudo-inverse: actuators fixed at a bound
  double step_fraction = 1.0;       // shortened pseudo-inverses: fraction of the step taken
  std::uint64_t dropped_axes = 0;   // factored pseudo-inverses: bit i, direction i dropped (σ small)
  double drop_threshold = 0.0;      // ... those with σ ≤ drop_threshold·σ_max
  int rate_pinned = 0;              // free actuators whose rate box misses their position box
  int first_rate_pinned = -1;       // the lowest of them
  int clamped_demand_axis = -1;     // WLS: the first axis whose γ(w_v τ)² overflowed, clamped
  double clamped_demand = 0.0;      // ... to this τ
};

// A solution owns its storage; reusing one Solution across cycles is what makes allocate()
// allocation-free after the first call.
struct Solution {
  Eigen::VectorXd u;             // n commands, within the (fault-adjusted) bounds; a stuck
                                 // actuator's is its stuck value, a failed one's 0 clamped
  Eigen::VectorXd tau_achieved;  // m, the generalized force u produces under the fault model
  Status status = Status::kNotRun;
  // Exact solvers only (empty otherwise), in the ½-scaled objective of BoxActiveSet:
  // demand_multiplier λ (m): MIN-NORM's multiplier of Bu = τ; for WLS λ = γW_v²(τ − Bu).
  // bound_multiplier g (n) = W(u − u_p) − Bᵀλ with W = W_u²·diag(w) (problem.h), i.e. half
  // the WLS gradient: 0 where u is strictly inside, ≥ 0 at u̲, ≤ 0 at ū; 0 for actuators that
  // cannot move (removed, u̲ = ū, or an inverse weight of 0), and all 0 on max-iterations.
  Eigen::VectorXd demand_multiplier;
  Eigen::VectorXd bound_multiplier;
  int iterations = 0;            // allocator-specific: active-set changes (WLS: of the WLS method;
                                 // an effort polish's are in the message), redistribution passes
  int rank = -1;                 // rank of the effectiveness the allocator used; -1 if not computed
  std::uint64_t unreachable_axes = 0;  // bit i: no free actuator acts on axis i
  Diagnostics diagnostics;

  // True when u may be sent to the actuators.
  bool IsUsable() const noexcept {
    return status == Status::kExact || status == Status::kBestEffort ||
           status == Status::kMaxIterations;
  }
  // The allocator's own text (why it failed, a Ceres termination), then the words for every field
  // of `diagnostics` that is set and for rank < axes, "; "-separated. Written on the first call
  // after the solve, into the solution's own buffer: a loop that never reads it pays nothing.
  std::string_view message() const noexcept;
  // printf's text for %d %i %u %c %s %g %% (lengths hh h l ll z, a precision ".N" or ".*"),
  // written without the printf family; from any other conversion on, the format is copied as
  // text. Truncates to the buffer as vsnprintf. Never allocates.
  void SetMessage(const char* format, ...) noexcept __attribute__((format(printf, 2, 3)));
  void ClearMessage() noexcept {
    message_[0] = '\0';
    described_ = false;
  }
  // Appends to the current message.
  void AppendMessage(const char* format, ...) noexcept __attribute__((format(printf, 2, 3)));
  // The pieces of a message written every cycle (a shortened step, clipped actuators, rank
  // loss), without parsing a format: the bytes AppendMessage writes for "%s", "%ld" and
  // "%.<precision>g", truncated the same way. Never allocate.
  void AppendText(std::string_view text) noexcept;
  void AppendInteger(long value) noexcept;
  void AppendGeneral(double value, int precision) noexcept;  // "%.<precision>g"

 private:
  void DescribeDiagnostics() noexcept;  // appends the diagnostics' words (message())
  // mutable: message() writes the diagnostics' words on first read, also of a const Solution.
  mutable std::array<char, 256> message_{};
  mutable bool described_ = false;
};

}  // namespace ftalloc
