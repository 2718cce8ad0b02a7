// Seeded random problems and independent reference computations shared by the algorithms
// tests. Everything here is computed from the Problem alone, never from the library's
// EffectiveProblem, so a test that compares against it checks the library.
#pragma once

#include <Eigen/Core>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "ftalloc/problem.h"
#include "ftalloc/registry.h"

namespace ftalloc::test {

using Rng = std::mt19937;

inline constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline double Uniform(Rng& rng, double low, double high) {
  return std::uniform_real_distribution<double>(low, high)(rng);
}
inline int UniformInt(Rng& rng, int low, int high) {  // inclusive
  return std::uniform_int_distribution<int>(low, high)(rng);
}
inline Eigen::MatrixXd RandomMatrix(Rng& rng, int rows, int cols, double low = -1, double high = 1) {
  Eigen::MatrixXd matrix(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) matrix(i, j) = Uniform(rng, low, high);
  return matrix;
}
inline Eigen::VectorXd RandomVector(Rng& rng, int size, double low, double high) {
  return RandomMatrix(rng, size, 1, low, high);
}

// Spectral condition number σ_max / σ_min of a matrix with at least as many columns as rows.
inline double ConditionNumber(const Eigen::MatrixXd& matrix) {
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(matrix).singularValues();
  return sigma[0] / sigma[sigma.size() - 1];
}

// Rows 2 and 3 (m ≥ 4) parallel up to 1e-12: condition ~1e12, numerically rank m − 1.
inline Eigen::MatrixXd NearlyParallelRows(Rng& rng, int m, int n) {
  Eigen::MatrixXd B = RandomMatrix(rng, m, n);
  B.row(3) = B.row(2) + 1e-12 * RandomMatrix(rng, 1, n);
  return B;
}

// DESIGN.md's cold family: B ∈ U[−1,1]^{m×n}, bounds [−1,1], τ = B u* with u* ∈ U[−1.3,1.3]ⁿ,
// W_u = W_v = I, all healthy.
inline Problem RandomProblem(Rng& rng, int m, int n) {
  Problem problem;
  problem.B = RandomMatrix(rng, m, n);
  problem.lower = Eigen::VectorXd::Constant(n, -1.0);
  problem.upper = Eigen::VectorXd::Constant(n, 1.0);
  problem.tau = problem.B * RandomVector(rng, n, -1.3, 1.3);
  return problem;
}

// Degradations short of failure: effectiveness ∈ U[min_effectiveness, 1], range ∈ U[min_range, 1].
inline std::vector<ActuatorHealth> RandomDegradation(Rng& rng, int n, double min_effectiveness,
                                                     double min_range) {
  std::vector<ActuatorHealth> health(static_cast<std::size_t>(n));
  for (ActuatorHealth& h : health) {
    h.effectiveness = Uniform(rng, min_effectiveness, 1.0);
    h.range = Uniform(rng, min_range, 1.0);
  }
  return health;
}

inline const ActuatorHealth& HealthOf(const Problem& problem, int j) {
  static const ActuatorHealth kHealthy;
  return problem.health.empty() ? kHealthy : problem.health[static_cast<std::size_t>(j)];
}
inline bool IsRemoved(const Problem& problem, int j) {
  const ActuatorHealth& h = HealthOf(problem, j);
  return h.effectiveness == 0.0 || h.stuck.has_value();
}

// The effect each actuator really has: B·diag(f) (effectiveness-aware) or B (weight-only),
// failed columns zero. τ_achieved must equal ModelB · u.
inline Eigen::MatrixXd ModelB(const Problem& problem) {
  Eigen::MatrixXd model = problem.B;
  for (int j = 0; j < problem.actuators(); ++j) {
    const double f = HealthOf(problem, j).effectiveness;
    const bool aware = problem.fault_model == FaultModel::kEffectivenessAware;
    model.col(j) *= f == 0.0 ? 0.0 : (aware ? f : 1.0);
  }
  return model;
}

// The B a free-actuator allocator works with: ModelB with the removed (failed or stuck) columns 0.
inline Eigen::MatrixXd FreeB(const Problem& problem) {
  Eigen::MatrixXd free_b = ModelB(problem);
  for (int j = 0; j < problem.actuators(); ++j)
    if (IsRemoved(problem, j)) free_b.col(j).setZero();
  return free_b;
}

// τ minus the stuck actuators' contribution: what the free actuators have to produce.
inline Eigen::VectorXd FreeDemand(const Problem& problem) {
  const Eigen::MatrixXd model = ModelB(problem);
  Eigen::VectorXd demand = problem.tau;
  for (int j = 0; j < problem.actuators(); ++j) {
    const ActuatorHealth& h = HealthOf(problem, j);
    if (h.effectiveness != 0.0 && h.stuck) demand -= model.col(j) * *h.stuck;
  }
  return demand;
}

// diag(W⁻¹) of eq. 37: 1 / (w_u² · exp(1/f − 1)), computed in the paper's direction (w, not ω);
// only valid where exp(1/f − 1) is finite (f ≳ 0.0015). 0 for removed actuators.
inline Eigen::VectorXd PaperInverseWeights(const Problem& problem) {
  Eigen::VectorXd inverse_weight(problem.actuators());
  for (int j = 0; j < problem.actuators(); ++j) {
    const double user = problem.actuator_weight.size() == 0 ? 1.0 : problem.actuator_weight[j];
    const double f = HealthOf(problem, j).effectiveness;
    inverse_weight[j] = IsRemoved(problem, j) ? 0.0 : 1.0 / (user * user * std::exp(1.0 / f - 1.0));
  }
  return inverse_weight;
}

// Fault-adjusted bounds range·[lower, upper] of free actuators; removed actuators' fixed command
// (stuck value, or 0 clamped into range·[lower, upper]) as both bounds.
inline void AdjustedBounds(const Problem& problem, Eigen::VectorXd* lower, Eigen::VectorXd* upper) {
  *lower = problem.lower;
  *upper = problem.upper;
  for (int j = 0; j < problem.actuators(); ++j) {
    const ActuatorHealth& h = HealthOf(problem, j);
    (*lower)[j] *= h.range;
    (*upper)[j] *= h.range;
    if (!IsRemoved(problem, j)) continue;
    const double fixed = h.effectiveness != 0.0 ? *h.stuck : std::clamp(0.0, (*lower)[j], (*upper)[j]);
    (*lower)[j] = (*upper)[j] = fixed;
  }
}

// A demand met by a u* so short that the plain and the weighted minimum-norm solutions both lie
// in half the (range-shrunk) box: ‖u‖₂ ≤ ‖u*‖₂ and, in the W-norm, |u_j| ≤ ‖u*‖_W / sqrt(W_min).
// Expects removed actuators to be absent or failed (no stuck ones) and bounds [−1, 1].
inline void SetInteriorDemand(Rng& rng, Problem* problem) {
  const int n = problem->actuators();
  const Eigen::VectorXd inverse_weight = PaperInverseWeights(*problem);
  Eigen::VectorXd target = RandomVector(rng, n, -1.0, 1.0);
  double min_range = 1.0, min_weight = kInf, weighted_norm2 = 0.0;
  for (int j = 0; j < n; ++j) {
    if (inverse_weight[j] == 0.0) {
      target[j] = 0.0;
      continue;
    }
    min_range = std::min(min_range, HealthOf(*problem, j).range);
    min_weight = std::min(min_weight, 1.0 / inverse_weight[j]);
    weighted_norm2 += target[j] * target[j] / inverse_weight[j];
  }
  const double reach = std::max(target.norm(), std::sqrt(weighted_norm2 / min_weight));
  target *= 0.5 * min_range / reach;
  problem->tau = ModelB(*problem) * target;
}

// A demand no command in the box reaches on any axis: |τ_i| > Σ_j |ModelB_ij| · max|bound_j|.
inline void SetUnattainableDemand(Rng& rng, Problem* problem) {
  const Eigen::MatrixXd model = ModelB(*problem);
  const Eigen::VectorXd reach = problem->lower.cwiseAbs().cwiseMax(problem->upper.cwiseAbs());
  for (int i = 0; i < problem->axes(); ++i) {
    const double sign = Uniform(rng, -1, 1) < 0 ? -1.0 : 1.0;
    problem->tau[i] = sign * (2.0 * model.row(i).cwiseAbs().dot(reach) + 1.0);
  }
}

// Condition number of the matrix the weighted pseudo-inverse really inverts: FreeB · W^{−1/2}
// (κ² is the condition of G = B W⁻¹ Bᵀ, eq. 37).
inline double WeightedCondition(const Problem& problem) {
  const Eigen::VectorXd root_inverse_weight = PaperInverseWeights(problem).cwiseSqrt();
  return ConditionNumber(FreeB(problem) * root_inverse_weight.asDiagonal());
}

// A problem with an interior demand (SetInteriorDemand) whose FreeB·W^{−1/2} has condition at
// most max_condition (B is redrawn until it has). With faults: effectiveness U[0.3, 1], range
// U[0.6, 1], actuator weights U[0.5, 2], and the last actuator failed when n ≥ m + 2.
inline Problem RandomInteriorProblem(Rng& rng, int m, int n, bool with_faults,
                                     double max_condition = 1e3) {
  while (true) {
    Problem problem = RandomProblem(rng, m, n);
    if (with_faults) {
      problem.health = RandomDegradation(rng, n, 0.3, 0.6);
      problem.actuator_weight = RandomVector(rng, n, 0.5, 2.0);
      if (n >= m + 2) problem.health.back().effectiveness = 0.0;
    }
    if (WeightedCondition(problem) > max_condition) continue;
    SetInteriorDemand(rng, &problem);
    return problem;
  }
}

// Scale of ‖B u − τ‖ for tolerances: ‖B‖_F ‖u‖ + ‖τ‖.
inline double ForceScale(const Eigen::MatrixXd& B, const Eigen::VectorXd& u, const Eigen::VectorXd& tau) {
  return B.norm() * u.norm() + tau.norm();
}

inline bool WithinBounds(const Eigen::VectorXd& u, const Eigen::VectorXd& lower,
                         const Eigen::VectorXd& upper) {
  return u.size() == lower.size() && (u.array() >= lower.array()).all() &&
         (u.array() <= upper.array()).all();
}

// The factored pseudo-inverses of pseudo_inverse.h (eq. 37 by SVD, COD,
// Cholesky, a precomputed matrix and the eigen-decomposition), in double and in float.
inline const std::vector<std::string> kFactoredPseudoInverses = {
    "svd-pseudo-inverse",          "cod-pseudo-inverse",     "cholesky-pseudo-inverse",
    "precomputed-pseudo-inverse",  "eigen-pseudo-inverse",   "svd-pseudo-inverse-f32",
    "cod-pseudo-inverse-f32",      "cholesky-pseudo-inverse-f32", "precomputed-pseudo-inverse-f32",
    "eigen-pseudo-inverse-f32"};

// The pseudo-inverse family of pseudo_inverse.h (eqs. 37–38, redistribution; plain, clipped and
// redistributed also in float — the plain one by kPrecomputed with W = I) and the
// factored ones.
inline const std::vector<std::string> kPseudoInverseFamily = [] {
  std::vector<std::string> names = {"pseudo-inverse", "weighted-pseudo-inverse", "clipped-pseudo-inverse",
                                    "redistributed-pseudo-inverse", "pseudo-inverse-f32", "clipped-pseudo-inverse-f32",
                                    "redistributed-pseudo-inverse-f32"};
  names.insert(names.end(), kFactoredPseudoInverses.begin(), kFactoredPseudoInverses.end());
  return names;
}();

// Machine epsilon of the scalar the registered allocator `name` computes in.
inline double AllocatorEpsilon(const std::string& name) {
  const RegisteredAllocator* entry = Registry::Global().Find(name);
  return entry != nullptr ? entry->traits.epsilon : kEpsilon;
}

// The plain pseudo-inverse (W = I, no fault priorities), in double and in float.
inline bool IsPlainPseudoInverse(const std::string& name) {
  return name == "pseudo-inverse" || name == "pseudo-inverse-f32";
}

inline std::vector<std::string> RegisteredNames() { return Registry::Global().names(); }

// "redistributed-pseudo-inverse" → "redistributed_pseudo_inverse", for gtest parameter names.
inline std::string ParamName(std::string name) {
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

}  // namespace ftalloc::test
