#include "ftalloc/reference/least_miss.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>

namespace ftalloc::reference {

// A = W_v B and b = W_v τ − Σ_fixed A_j u_j over the actuators that can move (lower < upper and
// a non-zero column); each starts at the point of its box nearest 0, free if that is inside.
void LeastMissSolver::Setup(const EffectiveProblem& e) {
  const int m = e.axes(), n = e.actuators();
  const LongVector weight = e.demand_weight.cast<long double>();
  b_ = weight.cwiseProduct(e.tau.cast<long double>());
  const long double scale = weight.cwiseProduct(e.axis_force_scale.cast<long double>()).norm();
  std::vector<int> movable;
  for (int j = 0; j < n; ++j) {
    const LongVector column = weight.cwiseProduct(e.B.col(j).cast<long double>());
    const bool moves = e.free[j] && e.lower[j] < e.upper[j] && column.squaredNorm() > 0.0L;
    if (moves) {
      movable.push_back(j);
    } else {
      b_ -= column * static_cast<long double>(e.free[j] ? e.lower[j] : 0.0);
    }
  }
  const int p = static_cast<int>(movable.size());
  A_.resize(m, p);
  lower_.resize(p);
  upper_.resize(p);
  x_.resize(p);
  column_scale_.resize(p);
  place_.assign(static_cast<std::size_t>(p), Place::kFree);
  for (int k = 0; k < p; ++k) {
    const int j = movable[static_cast<std::size_t>(k)];
    A_.col(k) = weight.cwiseProduct(e.B.col(j).cast<long double>());
    lower_[k] = e.lower[j];
    upper_[k] = e.upper[j];
    x_[k] = std::clamp(0.0L, lower_[k], upper_[k]);
    place_[k] = x_[k] == lower_[k] ? Place::kLower : x_[k] == upper_[k] ? Place::kUpper : Place::kFree;
    column_scale_[k] = std::max(A_.col(k).norm() * scale, std::numeric_limits<long double>::min());
  }
}

// The inner loop: the unconstrained least squares over the free set, z = argmin ‖A_F z − r‖
// (minimum norm, complete orthogonal decomposition); step from x toward z until a free actuator
// meets a bound, move it to the bound, repeat until z lies in the box. The objective never grows
// (a convex combination with the minimiser). False when the iteration limit is reached.
bool LeastMissSolver::SolveOnFree(int* iterations, int limit) {
  const int p = static_cast<int>(x_.size());
  std::vector<int> free;
  while (true) {
    free.clear();
    LongVector rest = b_;
    for (int k = 0; k < p; ++k) {
      if (place_[k] == Place::kFree) {
        free.push_back(k);
      } else {
        rest -= A_.col(k) * x_[k];
      }
    }
    if (free.empty()) return true;
    LongMatrix A_free(A_.rows(), static_cast<Eigen::Index>(free.size()));
    for (std::size_t a = 0; a < free.size(); ++a) A_free.col(static_cast<Eigen::Index>(a)) = A_.col(free[a]);
    const LongVector z = Eigen::CompleteOrthogonalDecomposition<LongMatrix>(A_free).solve(rest);
    long double alpha = 1.0L;
    int blocking = -1;
    for (std::size_t a = 0; a < free.size(); ++a) {
      const int k = free[a];
      const long double target = z[static_cast<Eigen::Index>(a)];
      const long double bound = target < lower_[k] ? lower_[k] : target > upper_[k] ? upper_[k] : target;
      if (bound == target) continue;
      const long double fraction = (bound - x_[k]) / (target - x_[k]);
      if (fraction < alpha) alpha = std::max(0.0L, fraction), blocking = k;
    }
    for (std::size_t a = 0; a < free.size(); ++a) {
      const int k = free[a];
      x_[k] = std::clamp(x_[k] + alpha * (z[static_cast<Eigen::Index>(a)] - x_[k]), lower_[k], upper_[k]);
    }
    if (blocking < 0) return true;
    // To its bound: the blocking actuator, and any other the step left on a bound z lies beyond
    // (one just freed at its bound, with z inside, stays free).
    for (std::size_t a = 0; a < free.size(); ++a) {
      const int k = free[a];
      const long double target = z[static_cast<Eigen::Index>(a)];
      const bool at_lower = k == blocking ? target < lower_[k] : x_[k] == lower_[k] && target < lower_[k];
      const bool at_upper = k == blocking ? !at_lower : x_[k] == upper_[k] && target > upper_[k];
      if (at_lower || at_upper) {
        x_[k] = at_lower ? lower_[k] : upper_[k];
        place_[k] = at_lower ? Place::kLower : Place::kUpper;
      }
    }
    if (++*iterations >= limit) return false;
  }
}

// The bound actuator whose gradient most points into its box (g_j < 0 at a lower bound, > 0 at
// an upper one), relative to its column scale; −1 when none does beyond the tolerance.
int LeastMissSolver::MostDescending(const std::vector<bool>& blocked) const {
  int best = -1;
  long double most = kLeastMissKktTolerance;
  for (int k = 0; k < static_cast<int>(x_.size()); ++k) {
    if (place_[k] == Place::kFree || blocked[k]) continue;
    const long double into = (place_[k] == Place::kLower ? -gradient_[k] : gradient_[k]) / column_scale_[k];
    if (into > most) most = into, best = k;
  }
  return best;
}

long double LeastMissSolver::Objective() const { return (A_ * x_ - b_).squaredNorm(); }

double LeastMissSolver::KktViolation() const {
  long double worst = 0.0L;
  for (int k = 0; k < static_cast<int>(x_.size()); ++k) {
    const long double g = gradient_[k] / column_scale_[k];
    const long double violation = place_[k] == Place::kFree ? std::abs(g) : place_[k] == Place::kLower ? -g : g;
    worst = std::max(worst, violation);
  }
  return static_cast<double>(worst);
}

// Stark–Parker's outer loop: free the most descending bound actuator, re-solve on the free set;
// one that returns to its bound without lowering the objective is blocked until something moves.
LeastMiss LeastMissSolver::Solve(const EffectiveProblem& faulted) {
  Setup(faulted);
  LeastMiss result;
  const int p = static_cast<int>(x_.size());
  const int limit = 10 * p + 20;
  std::vector<bool> blocked(static_cast<std::size_t>(p), false);
  bool converged = SolveOnFree(&result.iterations, limit);
  while (converged) {
    gradient_ = A_.transpose() * (A_ * x_ - b_);
    const int enter = MostDescending(blocked);
    if (enter < 0) break;
    const long double before = Objective();
    place_[enter] = Place::kFree;
    converged = SolveOnFree(&result.iterations, limit) && ++result.iterations < limit;
    if (Objective() < before) {
      std::fill(blocked.begin(), blocked.end(), false);
    } else if (place_[enter] != Place::kFree) {
      blocked[enter] = true;
    }
  }
  gradient_ = A_.transpose() * (A_ * x_ - b_);
  result.miss = static_cast<double>(std::sqrt(Objective()));
  result.kkt_violation = KktViolation();
  result.kkt_holds = converged && result.kkt_violation <= kLeastMissKktTolerance;
  return result;
}

}  // namespace ftalloc::reference
