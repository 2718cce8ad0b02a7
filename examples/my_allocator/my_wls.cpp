// Two WLS allocators in a plugin (ftalloc/plugin.h) that claim the class (traits.solves =
// FTALLOC_WLS), so the test kit judges them against its long-double oracle as well:
//   my-wls              min ‖W^½(u − u_p)‖² + γ‖W_v(Bu − τ)‖² over the box, by a primal active
//                       set on the stacked least-squares form ‖A u − b‖², A = [√γ W_v B; W^½],
//                       b = [√γ W_v τ; W^½ u_p], each subproblem by column-pivoted QR on
//                       unit-norm columns;
//   my-wls-never-frees  the same, except that a bound once reached is never released (the
//                       multipliers' signs are not checked): feasible, often not optimal.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "ftalloc/plugin.h"

namespace {

enum class Held { kFree, kLower, kUpper, kFixed };

struct Stacked {  // ‖A u − b‖², the WLS objective up to a constant factor
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
};

Stacked StackedProblem(const ftalloc_plugin_problem& p, const std::vector<Held>& held) {
  const int m = p.axes, n = p.actuators;
  const Eigen::Map<const Eigen::MatrixXd> B(p.B, m, n);
  const Eigen::Map<const Eigen::VectorXd> tau(p.tau, m), demand_weight(p.demand_weight, m);
  Stacked s{Eigen::MatrixXd::Zero(m + n, n), Eigen::VectorXd::Zero(m + n)};
  const Eigen::VectorXd row_weight = std::sqrt(p.gamma) * demand_weight;
  s.A.topRows(m) = row_weight.asDiagonal() * B;
  s.b.head(m) = row_weight.cwiseProduct(tau);
  for (int j = 0; j < n; ++j) {
    if (held[j] == Held::kFixed) continue;  // its column of B still acts on τ, with u_j fixed
    const double root = 1.0 / std::sqrt(p.inverse_weight[j]);
    s.A(m + j, j) = root;
    s.b[m + j] = root * p.preferred[j];
  }
  return s;
}

// Half the objective's gradient, Aᵀ(Au − b): at an optimum 0 where u_j is free, ≥ 0 at u̲_j,
// ≤ 0 at ū_j. Returns the bound whose sign is most wrong beyond rounding, or −1. Rounding of
// g_j: about ε·Σ_i |a_ij|·(Σ_k |a_ik u_k| + |b_i|), from the rows actuator j is in only — an
// actuator of weight 1e150 has a row of its own and does not drown the others' signs.
int MostWrongBound(const Stacked& s, const Eigen::VectorXd& u, const std::vector<Held>& held) {
  const Eigen::VectorXd g = s.A.transpose() * (s.A * u - s.b);
  const Eigen::VectorXd row_scale = s.A.cwiseAbs() * u.cwiseAbs() + s.b.cwiseAbs();
  const Eigen::VectorXd tolerance = 1e3 * std::numeric_limits<double>::epsilon() * (s.A.cwiseAbs().transpose() * row_scale);
  int worst = -1;
  double worst_violation = 0.0;
  for (int j = 0; j < static_cast<int>(held.size()); ++j) {
    const double violation = held[j] == Held::kLower ? -g[j] : held[j] == Held::kUpper ? g[j] : 0.0;
    if (violation > tolerance[j] && violation > worst_violation) {
      worst = j;
      worst_violation = violation;
    }
  }
  return worst;
}

// Exact as ftalloc defines it: w_v,i·|(Bu − τ)_i| ≤ 1e-5 · axis_force_scale_i · max w_v (γ finite:
// the demand is met to about 1/γ, as the traits below declare).
int StatusOf(const ftalloc_plugin_problem& p, const Eigen::VectorXd& u) {
  const Eigen::Map<const Eigen::MatrixXd> B(p.B, p.axes, p.actuators);
  const Eigen::Map<const Eigen::VectorXd> tau(p.tau, p.axes), w(p.demand_weight, p.axes);
  const Eigen::Map<const Eigen::VectorXd> scale(p.axis_force_scale, p.axes);
  const Eigen::ArrayXd miss = w.cwiseProduct(B * u - tau).cwiseAbs().array();
  return (miss <= 1e-5 * scale.array() * w.maxCoeff()).all() ? FTALLOC_EXACT : FTALLOC_BEST_EFFORT;
}

// Moves the free actuators towards their subproblem's optimum with the held ones fixed; false
// when a bound blocks the step (that actuator is then held there).
bool StepFree(const Stacked& s, const ftalloc_plugin_problem& p, std::vector<Held>& held, Eigen::VectorXd& u) {
  std::vector<int> free;
  for (int j = 0; j < p.actuators; ++j)
    if (held[j] == Held::kFree) free.push_back(j);
  if (free.empty()) return true;
  // Columns scaled to unit norm: the QR's rank decision is then relative to each actuator's own
  // scale, and one with a weight of 1e150 does not make the others' columns look negligible.
  Eigen::MatrixXd A_free(s.A.rows(), static_cast<Eigen::Index>(free.size()));
  Eigen::VectorXd column_scale(static_cast<Eigen::Index>(free.size()));
  for (std::size_t k = 0; k < free.size(); ++k) {
    const auto c = static_cast<Eigen::Index>(k);
    column_scale[c] = 1.0 / s.A.col(free[k]).norm();
    A_free.col(c) = s.A.col(free[k]) * column_scale[c];
  }
  const Eigen::VectorXd step = column_scale.cwiseProduct(A_free.colPivHouseholderQr().solve(s.b - s.A * u));
  double fraction = 1.0;
  int blocking = -1;
  for (std::size_t k = 0; k < free.size(); ++k) {
    const int j = free[k];
    const double target = u[j] + step[static_cast<Eigen::Index>(k)];
    const double bound = target < p.lower[j] ? p.lower[j] : target > p.upper[j] ? p.upper[j] : target;
    if (bound == target) continue;
    const double reach = (bound - u[j]) / step[static_cast<Eigen::Index>(k)];
    if (reach < fraction) {
      fraction = std::max(0.0, reach);
      blocking = j;
    }
  }
  for (std::size_t k = 0; k < free.size(); ++k) {
    const int j = free[k];
    u[j] = std::clamp(u[j] + fraction * step[static_cast<Eigen::Index>(k)], p.lower[j], p.upper[j]);
  }
  if (blocking < 0) return true;
  const bool at_lower = step[std::find(free.begin(), free.end(), blocking) - free.begin()] < 0.0;
  u[blocking] = at_lower ? p.lower[blocking] : p.upper[blocking];
  held[blocking] = at_lower ? Held::kLower : Held::kUpper;
  return false;
}

int Allocate(const ftalloc_plugin_problem& p, double* out, bool frees_bounds, int* iterations) {
  const int n = p.actuators;
  std::vector<Held> held(static_cast<std::size_t>(n), Held::kFree);
  Eigen::VectorXd u(n);
  for (int j = 0; j < n; ++j) {
    u[j] = std::clamp(p.preferred[j], p.lower[j], p.upper[j]);
    // Removed, boxed to a point, or a weight beyond double's range: it stays where it is.
    if (!p.free[j] || !(p.lower[j] < p.upper[j]) || !std::isnormal(1.0 / std::sqrt(p.inverse_weight[j])) ||
        !std::isnormal(p.inverse_weight[j]))
      held[j] = Held::kFixed;
  }
  const Stacked s = StackedProblem(p, held);
  for (*iterations = 0; *iterations < 10 * n + 50; ++*iterations) {
    if (!StepFree(s, p, held, u)) continue;
    const int release = frees_bounds ? MostWrongBound(s, u, held) : -1;
    if (release < 0) {
      std::copy(u.data(), u.data() + n, out);
      return u.allFinite() ? StatusOf(p, u) : FTALLOC_NUMERICAL_FAILURE;
    }
    held[release] = Held::kFree;
  }
  std::copy(u.data(), u.data() + n, out);
  return FTALLOC_MAX_ITERATIONS;
}

void* Create(void*) { return new int(0); }
void Destroy(void* instance) { delete static_cast<int*>(instance); }

int AllocateWls(void*, const ftalloc_plugin_problem* p, double* u, ftalloc_plugin_result* result) {
  return Allocate(*p, u, true, &result->iterations);
}

int AllocateNeverFreeing(void*, const ftalloc_plugin_problem* p, double* u, ftalloc_plugin_result* result) {
  return Allocate(*p, u, false, &result->iterations);
}

}  // namespace

extern "C" int ftalloc_plugin_register(int abi_version, ftalloc_plugin_host* host) {
  if (abi_version != FTALLOC_PLUGIN_ABI_VERSION) return FTALLOC_PLUGIN_ABI_VERSION;
  // Exact in double; a demand met to about 1/γ; new matrices per call (not allocation-free).
  const ftalloc_traits traits{FTALLOC_WLS, 0, 0, 1e-5, 2.220446049250313e-16};
  static const ftalloc_plugin_allocator wls{"my-wls", "WLS by a primal active set on the stacked least squares (an example)",
                                            traits, nullptr, Create, Destroy, AllocateWls, nullptr};
  static const ftalloc_plugin_allocator never_frees{"my-wls-never-frees",
                                                    "the same, never releasing a bound it has reached",
                                                    traits, nullptr, Create, Destroy, AllocateNeverFreeing, nullptr};
  host->add(host, &wls);
  host->add(host, &never_frees);
  return FTALLOC_PLUGIN_ABI_VERSION;
}
