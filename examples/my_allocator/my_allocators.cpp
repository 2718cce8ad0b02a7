// Two allocators in a plugin (ftalloc/plugin.h), written in this team's own style with Eigen:
//   my-redistributed-allocation  u = clamp(u_p) + W⁻¹B_Fᵀ(B_F W⁻¹ B_Fᵀ)⁺ r over the movable
//                                actuators F; those pushed past a bound are fixed there and the
//                                rest solve again (at most n passes);
//   my-broken-allocation         the same, but it forgets to clip when an actuator has failed.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ftalloc/plugin.h"

namespace {

struct Workspace {  // one per allocator object: no allocation per call once sized
  Eigen::MatrixXd weighted;
  Eigen::VectorXd u, residual;
  Eigen::Matrix<bool, Eigen::Dynamic, 1> movable;
};

Eigen::Map<const Eigen::MatrixXd> EffectivenessOf(const ftalloc_plugin_problem& p) {
  return {p.B, p.axes, p.actuators};
}

// Exact when every axis meets τ within 1e-9 of what its own terms can reach.
int StatusOf(const ftalloc_plugin_problem& p, const Eigen::VectorXd& u) {
  const auto B = EffectivenessOf(p);
  const Eigen::Map<const Eigen::VectorXd> tau(p.tau, p.axes), lower(p.lower, p.actuators), upper(p.upper, p.actuators);
  const Eigen::VectorXd reach = tau.cwiseAbs() + B.cwiseAbs() * lower.cwiseAbs().cwiseMax(upper.cwiseAbs());
  return ((B * u - tau).cwiseAbs().array() <= 1e-9 * reach.array()).all() ? FTALLOC_EXACT : FTALLOC_BEST_EFFORT;
}

// One least-norm step of the movable actuators towards τ: u_j += (w_j / t)·B_jᵀx with
// (M/t)x = r, M = B_F W⁻¹ B_Fᵀ of trace t. Scaled to trace 1 and solved by a rank-revealing
// factorization, rank loss gives a bounded step, and tiny weights neither overflow x nor u.
bool Step(const ftalloc_plugin_problem& p, Workspace& w) {
  const auto B = EffectivenessOf(p);
  const Eigen::Map<const Eigen::VectorXd> tau(p.tau, p.axes), inverse_weight(p.inverse_weight, p.actuators);
  w.residual = tau - B * w.u;
  w.weighted.setZero(p.axes, p.actuators);
  for (int j = 0; j < p.actuators; ++j)
    if (w.movable[j]) w.weighted.col(j) = B.col(j) * inverse_weight[j];
  Eigen::MatrixXd normal = w.weighted * B.transpose();
  const double trace = normal.trace();
  if (!(trace > 0.0) || !std::isfinite(trace)) return true;  // nothing can move
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> solver;
  solver.setThreshold(1e-10);
  solver.compute(normal / trace);
  const Eigen::VectorXd x = solver.solve(w.residual);
  for (int j = 0; j < p.actuators; ++j)
    if (w.movable[j]) w.u[j] += inverse_weight[j] / trace * B.col(j).dot(x);
  return w.u.allFinite();
}

int Allocate(const ftalloc_plugin_problem& p, double* out, bool clip_after_failure, int* passes) {
  Workspace w;
  const int n = p.actuators;
  const Eigen::Map<const Eigen::VectorXd> lower(p.lower, n), upper(p.upper, n), preferred(p.preferred, n);
  bool failed = false;
  w.movable.resize(n);
  for (int j = 0; j < n; ++j) {
    w.movable[j] = p.free[j] && std::isnormal(p.inverse_weight[j]) && lower[j] < upper[j];
    failed = failed || !p.free[j];
  }
  w.u = preferred.cwiseMax(lower).cwiseMin(upper);
  const bool clip = clip_after_failure || !failed;
  for (*passes = 1; *passes <= n; ++*passes) {
    if (!Step(p, w)) return FTALLOC_NUMERICAL_FAILURE;
    int fixed = 0;
    for (int j = 0; j < n; ++j) {
      if (!w.movable[j]) continue;
      const double slack = 1e-12 * (upper[j] - lower[j]);  // rounding past a bound does not fix it
      if (w.u[j] < lower[j] - slack || w.u[j] > upper[j] + slack) {
        w.movable[j] = false;
        ++fixed;
      }
      if (clip) w.u[j] = std::clamp(w.u[j], lower[j], upper[j]);
    }
    if (fixed == 0) break;
  }
  std::copy(w.u.data(), w.u.data() + n, out);
  return StatusOf(p, w.u);
}

void* Create(void*) { return new int(0); }
void Destroy(void* instance) { delete static_cast<int*>(instance); }

int AllocateSound(void*, const ftalloc_plugin_problem* p, double* u, ftalloc_plugin_result* result) {
  return Allocate(*p, u, true, &result->iterations);
}

int AllocateBroken(void*, const ftalloc_plugin_problem* p, double* u, ftalloc_plugin_result* result) {
  return Allocate(*p, u, false, &result->iterations);
}

}  // namespace

extern "C" int ftalloc_plugin_register(int abi_version, ftalloc_plugin_host* host) {
  if (abi_version != FTALLOC_PLUGIN_ABI_VERSION) return FTALLOC_PLUGIN_ABI_VERSION;
  // A workspace per call: not allocation-free, and it says so.
  const ftalloc_traits traits{FTALLOC_HEURISTIC, 0, 0, 1e-9, 2.220446049250313e-16};
  static const ftalloc_plugin_allocator sound{"my-redistributed-allocation",
                                              "redistributed weighted least-norm allocation (an example plugin)",
                                              traits, nullptr, Create, Destroy, AllocateSound, nullptr};
  static const ftalloc_plugin_allocator broken{"my-broken-allocation",
                                               "the same, leaving its bounds when an actuator has failed",
                                               traits, nullptr, Create, Destroy, AllocateBroken, nullptr};
  host->add(host, &sound);
  host->add(host, &broken);
  return FTALLOC_PLUGIN_ABI_VERSION;
}
