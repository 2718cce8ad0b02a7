#include "ftalloc/validation.h"

#include <cmath>

#include "small_kernels.h"

namespace ftalloc {
namespace {

// Each check writes the reason into the solution's message and returns false.
bool CheckFinite(const Eigen::VectorXd& v, const char* field, Solution* s) {
  if (internal::AllFinite(v)) return true;  // the per-cycle case: one branch, not one per entry
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      s->SetMessage("%s[%ld] = %g: not a finite number", field, static_cast<long>(i), v[i]);
      return false;
    }
  }
  return true;
}

bool CheckSize(const Eigen::VectorXd& v, Eigen::Index expected, bool optional, const char* field,
               const char* expected_what, Solution* s) {
  if (v.size() == expected || (optional && v.size() == 0)) return true;
  s->SetMessage("%s: has %ld entries, expected %ld (%s)%s", field, static_cast<long>(v.size()),
                static_cast<long>(expected), expected_what, optional ? " or none" : "");
  return false;
}

// Weights are squared and inverted by the exact allocators (W_u², 1/(γW_v²)); outside
// [kSmallestWeight, kLargestWeight] that would overflow or underflow a double.
constexpr double kSmallestWeight = 1e-50, kLargestWeight = 1e50;

bool CheckPositive(const Eigen::VectorXd& v, const char* field, Solution* s) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!(v[i] > 0.0)) {
      s->SetMessage("%s[%ld] = %g: must be > 0", field, static_cast<long>(i), v[i]);
      return false;
    }
    if (v[i] < kSmallestWeight || v[i] > kLargestWeight) {
      s->SetMessage("%s[%ld] = %g: outside [%g, %g]", field, static_cast<long>(i), v[i], kSmallestWeight,
                    kLargestWeight);
      return false;
    }
  }
  return true;
}

bool CheckB(const Eigen::MatrixXd& B, Solution* s) {
  if (internal::AllFinite(Eigen::Map<const Eigen::VectorXd>(B.data(), B.size()))) return true;
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    for (Eigen::Index i = 0; i < B.rows(); ++i) {
      if (!std::isfinite(B(i, j))) {
        s->SetMessage("B[%ld][%ld] = %g: not a finite number", static_cast<long>(i), static_cast<long>(j), B(i, j));
        return false;
      }
    }
  }
  return true;
}

// health: empty, or n entries (n = lower.size(), the bounds already checked).
bool CheckHealth(const std::vector<ActuatorHealth>& health, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                 Solution* s) {
  const Eigen::Index n = lower.size();
  if (health.empty()) return true;
  if (static_cast<Eigen::Index>(health.size()) != n) {
    s->SetMessage("health: has %zu entries, expected %ld (columns of B) or none", health.size(),
                  static_cast<long>(n));
    return false;
  }
  int failed = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const ActuatorHealth& h = health[static_cast<std::size_t>(i)];
    const long li = static_cast<long>(i);
    if (!std::isfinite(h.effectiveness) || h.effectiveness < 0.0 || h.effectiveness > 1.0) {
      s->SetMessage("health[%ld].effectiveness = %g: outside [0, 1]", li, h.effectiveness);
      return false;
    }
    if (!std::isfinite(h.range) || h.range <= 0.0 || h.range > 1.0) {
      s->SetMessage("health[%ld].range = %g: outside (0, 1]", li, h.range);
      return false;
    }
    if (h.stuck) {
      if (!std::isfinite(*h.stuck)) {
        s->SetMessage("health[%ld].stuck = %g: not a finite number", li, *h.stuck);
        return false;
      }
      if (*h.stuck < lower[i] || *h.stuck > upper[i]) {
        s->SetMessage("health[%ld].stuck = %g: outside [lower, upper] = [%g, %g]", li, *h.stuck, lower[i], upper[i]);
        return false;
      }
    }
    if (h.effectiveness == 0.0) ++failed;
  }
  if (failed == n) {
    s->SetMessage("health: all %ld actuators failed (effectiveness 0)", static_cast<long>(n));
    return false;
  }
  return true;
}

bool CheckGamma(double gamma, Solution* s) {
  if (std::isfinite(gamma) && gamma > 0.0 && gamma <= 1e100) return true;
  s->SetMessage("gamma = %g: must be a number in (0, 1e100]", gamma);
  return false;
}

// Rate limits (Problem::rate_limit): ρ of size n, each ≥ 0 (+∞ allowed: unlimited), with u(k−1)
// of size n and finite, and Δt finite and > 0. Without ρ, neither u(k−1) nor Δt may be given.
bool CheckPreviousCommand(const Problem& p, Solution* s) {
  return CheckSize(p.previous_command, p.B.cols(), false, "previous_command", "columns of B, with rate_limit", s) &&
         CheckFinite(p.previous_command, "previous_command", s);
}

bool CheckRateLimits(const Problem& p, Solution* s) {
  if (!p.has_rate_limits()) {
    if (p.previous_command.size() != 0) {
      s->SetMessage("previous_command: given without rate_limit (both, with cycle_time, or neither)");
      return false;
    }
    if (p.cycle_time != 0.0) {
      s->SetMessage("cycle_time = %g: given without rate_limit (both, with previous_command, or neither)",
                    p.cycle_time);
      return false;
    }
    return true;
  }
  if (!CheckSize(p.rate_limit, p.B.cols(), false, "rate_limit", "columns of B", s)) return false;
  for (Eigen::Index i = 0; i < p.rate_limit.size(); ++i) {
    if (!(p.rate_limit[i] >= 0.0)) {  // NaN fails too
      s->SetMessage("rate_limit[%ld] = %g: must be >= 0 (command units per second; inf = unlimited)",
                    static_cast<long>(i), p.rate_limit[i]);
      return false;
    }
  }
  if (!(std::isfinite(p.cycle_time) && p.cycle_time > 0.0)) {
    s->SetMessage("cycle_time = %g: must be a finite number of seconds > 0 with rate_limit", p.cycle_time);
    return false;
  }
  return CheckPreviousCommand(p, s);
}

// ValidateProblem, with τ optional when tau_optional (ValidateVehicle).
bool ValidateFields(const Problem& p, bool tau_optional, Solution* s) {
  const Eigen::Index m = p.B.rows();
  const Eigen::Index n = p.B.cols();
  if (m == 0 || n == 0) {
    s->SetMessage("B: empty (%ld×%ld); need at least one axis and one actuator",
                  static_cast<long>(m), static_cast<long>(n));
    return false;
  }
  if (m > kMaxAxes) {
    s->SetMessage("B: has %ld rows; a generalized force has at most %d axes (X Y Z K M N)",
                  static_cast<long>(m), kMaxAxes);
    return false;
  }
  if (!CheckB(p.B, s)) return false;
  if (!CheckSize(p.tau, m, tau_optional, "tau", "rows of B", s) || !CheckFinite(p.tau, "tau", s)) return false;
  if (!CheckSize(p.lower, n, false, "lower", "columns of B", s) || !CheckFinite(p.lower, "lower", s))
    return false;
  if (!CheckSize(p.upper, n, false, "upper", "columns of B", s) || !CheckFinite(p.upper, "upper", s))
    return false;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (p.lower[i] > p.upper[i]) {
      s->SetMessage("lower[%ld] = %g > upper[%ld] = %g", static_cast<long>(i), p.lower[i],
                    static_cast<long>(i), p.upper[i]);
      return false;
    }
  }
  if (!CheckSize(p.preferred, n, true, "preferred", "columns of B", s) ||
      !CheckFinite(p.preferred, "preferred", s))
    return false;
  if (!CheckSize(p.actuator_weight, n, true, "actuator_weights", "columns of B", s) ||
      !CheckFinite(p.actuator_weight, "actuator_weights", s) ||
      !CheckPositive(p.actuator_weight, "actuator_weights", s))
    return false;
  if (!CheckSize(p.demand_weight, m, true, "demand_weights", "rows of B", s) ||
      !CheckFinite(p.demand_weight, "demand_weights", s) ||
      !CheckPositive(p.demand_weight, "demand_weights", s))
    return false;
  return CheckGamma(p.gamma, s) && CheckHealth(p.health, p.lower, p.upper, s) && CheckRateLimits(p, s);
}

}  // namespace

bool ValidateProblem(const Problem& p, Solution* s) noexcept { return ValidateFields(p, false, s); }

bool ValidateVehicle(const Problem& p, Solution* s) noexcept { return ValidateFields(p, true, s); }

bool ValidateDemand(const Problem& p, Solution* s) noexcept {
  const Eigen::Index m = p.B.rows();
  return CheckSize(p.tau, m, false, "tau", "rows of B", s) && CheckFinite(p.tau, "tau", s) &&
         CheckSize(p.demand_weight, m, true, "demand_weights", "rows of B", s) &&
         CheckFinite(p.demand_weight, "demand_weights", s) && CheckPositive(p.demand_weight, "demand_weights", s) &&
         CheckGamma(p.gamma, s) && (!p.has_rate_limits() || CheckPreviousCommand(p, s));
}

bool ValidateEffectiveness(const Eigen::MatrixXd& B, Solution* s) noexcept { return CheckB(B, s); }

bool ValidateHealth(const std::vector<ActuatorHealth>& health, const Eigen::VectorXd& lower,
                    const Eigen::VectorXd& upper, Solution* s) noexcept {
  return CheckHealth(health, lower, upper, s);
}

bool ValidateCycleDemand(const Eigen::VectorXd& tau, const Eigen::VectorXd* previous_command, Solution* s) noexcept {
  return CheckFinite(tau, "tau", s) && (previous_command == nullptr || CheckFinite(*previous_command, "previous_command", s));
}

}  // namespace ftalloc
