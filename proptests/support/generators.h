// rapidcheck generators of allocation problems for the property suites. Each draws dimensions
// first, then values, so that rapidcheck's shrinking reduces the size of a counterexample
// before its entries. Every draw is a `*rc::gen::...` pick inside the running property.
//
// Families (issue 4): B random dense, rank-deficient (rank r < m, exactly: copied rows),
// ill-conditioned (U diag(σ) Vᵀ, condition 10^0 … 10^8), a shipped vehicle's B, or — when
// GeneratorLimits::mixed_units — mixed units (rows or columns of a dense or vehicle B scaled by
// 10^k, k ∈ [−6, 12], or one entry ±10^k, k ∈ [6, 12]); bounds
// symmetric, asymmetric, push-only (lower > 0), degenerate (lower = upper) or a mix; faults
// none, one, several, an axis removed (every actuator acting on it failed), stuck; demands
// attainable, on the boundary of the attainable set, or unattainable, each in a sixth of the
// cases shrunk to nothing (τ = 0, 10^-300 τ, 10^-12 τ).
//
// The demand is built from the Problem alone with the test support's independent fault model
// (ModelB, AdjustedBounds in algorithms/tests/support/random_problems.h), never from the
// library's EffectiveProblem.
#pragma once

#include <rapidcheck.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "ftalloc/problem.h"
#include "ftalloc/reference/vehicle_json.h"
#include "random_problems.h"
#include "ftalloc/reference/build_info.h"

namespace ftalloc::proptest {

enum class MatrixFamily { kDense, kRankDeficient, kIllConditioned, kVehicle, kMixedUnits };
enum class DemandKind { kAttainable, kBoundary, kUnattainable };

inline const char* ToString(MatrixFamily family) {
  switch (family) {
    case MatrixFamily::kDense: return "dense";
    case MatrixFamily::kRankDeficient: return "rank-deficient";
    case MatrixFamily::kIllConditioned: return "ill-conditioned";
    case MatrixFamily::kVehicle: return "vehicle";
    case MatrixFamily::kMixedUnits: return "mixed-units";
  }
  return "?";
}
inline const char* ToString(DemandKind kind) {
  switch (kind) {
    case DemandKind::kAttainable: return "attainable";
    case DemandKind::kBoundary: return "boundary";
    case DemandKind::kUnattainable: return "unattainable";
  }
  return "?";
}

struct GeneratedProblem {
  Problem problem;
  MatrixFamily family = MatrixFamily::kDense;
  DemandKind demand = DemandKind::kAttainable;
  std::string origin;  // e.g. "ill-conditioned 4x9 cond 1e6", "vehicle bluerov2_heavy"
};

// What a generator may produce.
struct GeneratorLimits {
  int max_axes = kMaxAxes;  // m ∈ [1, max_axes]
  int max_actuators = 32;   // n ∈ [m, max_actuators]
  bool faults = true;       // health records (failures, degradation, stuck, congestion)
  bool vehicles = true;     // the MatrixFamily::kVehicle family
  bool weights = true;      // actuator/demand weights, preferred commands, γ
  // The MatrixFamily::kMixedUnits family: entries 1e-6…1e12 apart, which suites whose
  // tolerances follow the global force scale cannot judge.
  bool mixed_units = false;
};

// An integer in [low, high), uniform whatever rapidcheck's size (gen::inRange scales its range
// with the size, which starts at 0: every early case would pick `low`); shrinks towards low.
// Dimensions use gen::inRange itself, so that early cases are small.
inline int Pick(int low, int high) { return *rc::gen::resize(100, rc::gen::inRange(low, high)); }

// A number in [low, high] on a grid of 1/1000 of the range; shrinks towards low.
inline double Number(double low, double high) {
  const int step = Pick(0, 1001);
  // Clamped: low + (high − low)·1 can round one ulp above high (a stuck value outside its box).
  return std::min(high, low + (high - low) * step / 1000.0);
}

// An actuator the exact allocators may move: not removed (failed or stuck) and of finite
// priority weight. Its effort weight w_u²·exp(1/f − 1) (eq. 32) exceeds 1e100 for f below ~0.0043
// (f = 1e-300, 0.0014, 0.00144): using it costs more than any attainable saving, so the
// demands below treat it as held at its preferred command, as the allocators do.
inline bool Mobile(const Problem& p, int j) {
  if (test::IsRemoved(p, j)) return false;
  const double f = test::HealthOf(p, j).effectiveness;
  const double user = p.actuator_weight.size() == 0 ? 1.0 : p.actuator_weight[j];
  return 1.0 / f - 1.0 + 2.0 * std::log(user) < 230.0;  // log(1e100) ≈ 230
}

// The command an immobile actuator holds: its stuck value, 0 for a failed one, else u_p; each
// clamped into the fault-adjusted bounds.
inline double HeldCommand(const Problem& p, int j, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  const double preferred = p.preferred.size() == 0 || test::IsRemoved(p, j) ? 0.0 : p.preferred[j];
  return std::clamp(preferred, lower[j], upper[j]);
}

namespace internal {

// An orthonormal basis of `columns` columns in ℝ^rows (rows ≥ columns), from a grid matrix.
inline Eigen::MatrixXd Orthonormal(int rows, int columns) {
  Eigen::MatrixXd a(rows, columns);
  for (int j = 0; j < columns; ++j)
    for (int i = 0; i < rows; ++i) a(i, j) = Number(-1.0, 1.0) + (i == j ? 1.5 : 0.0);  // never singular
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  return qr.householderQ() * Eigen::MatrixXd::Identity(rows, columns);
}

inline Eigen::MatrixXd DenseMatrix(int m, int n) {
  Eigen::MatrixXd B(m, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < m; ++i) B(i, j) = Number(-1.0, 1.0);
  return B;
}

// Rank exactly `rank` < m in floating point too: `rank` dense rows, each further row a copy of
// an earlier one times ±2^k (exact) or zero — so that τ = B u* is exactly consistent, unlike a
// product L·R whose rounding leaves singular values of 1e-17.
inline Eigen::MatrixXd RankDeficientMatrix(int m, int n, int rank) {
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(m, n);
  if (rank > 0) B.topRows(rank) = DenseMatrix(rank, n);
  for (int i = rank; i < m; ++i) {
    if (rank == 0) continue;
    const int source = Pick(0, rank);
    const double factor = std::ldexp(Pick(0, 2) == 0 ? 1.0 : -1.0, Pick(-2, 3));
    B.row(i) = factor * B.row(source);
  }
  // Rows shuffled so that the copies are not always last.
  for (int i = m - 1; i > 0; --i) B.row(i).swap(B.row(Pick(0, i + 1)));
  return B;
}

inline const std::vector<reference::Vehicle>& ShippedVehicles() {
  static const std::vector<reference::Vehicle> vehicles = [] {
    std::vector<reference::Vehicle> loaded;
    std::string error;
    if (!reference::LoadVehicles(reference::DataDirectory() + "/vehicles", &loaded, &error)) loaded.clear();
    return loaded;
  }();
  return vehicles;
}

inline void GenerateBounds(int n, double command_scale, Eigen::VectorXd* lower, Eigen::VectorXd* upper) {
  lower->resize(n);
  upper->resize(n);
  const int style = Pick(0, 5);  // 0 symmetric, 1 asymmetric, 2 push only, 3-4 mixed
  for (int j = 0; j < n; ++j) {
    const int kind = style <= 2 ? style : Pick(0, 4);
    double lo = -1.0, hi = 1.0;
    switch (kind) {
      case 0: break;                                                       // symmetric
      case 1: lo = -Number(0.05, 1.0); hi = Number(0.1, 2.0); break;       // asymmetric
      case 2: lo = Number(0.05, 0.5); hi = Number(0.6, 1.0); break;        // push only (0 excluded)
      default: lo = hi = Number(-0.5, 0.5); break;                         // degenerate
    }
    (*lower)[j] = command_scale * lo;
    (*upper)[j] = command_scale * hi;
  }
}

// Health records: none, one or several actuators faulted, an axis removed, stuck ones.
inline void GenerateFaults(Problem& p) {
  const int n = p.actuators(), m = p.axes();
  const int mode = Pick(0, 6);  // 0 healthy, 1 one, 2 several, 3 axis removed, 4 stuck, 5 mixed
  if (mode == 0) return;
  p.health.assign(static_cast<std::size_t>(n), ActuatorHealth{});
  auto fault = [&](int j) {
    ActuatorHealth& h = p.health[static_cast<std::size_t>(j)];
    h.effectiveness = *rc::gen::element(0.0, 1e-300, 0.0014, 0.00144, 0.5, 1.0);
    if (Pick(0, 4) == 0) h.range = *rc::gen::element(0.25, 0.5, 0.9);
  };
  auto stick = [&](int j) {
    ActuatorHealth& h = p.health[static_cast<std::size_t>(j)];
    h.stuck = Number(p.lower[j], p.upper[j]);
  };
  switch (mode) {
    case 1: fault(Pick(0, n)); break;
    case 2: {
      const int count = Pick(1, n + 1);
      for (int k = 0; k < count; ++k) fault(Pick(0, n));
      break;
    }
    case 3: {
      // Axis i loses every actuator acting on it: the generated (non-vehicle) B keeps row i only
      // on a random subset S (n ≥ 2) and every actuator of S fails, so τ_i is unattainable.
      const int axis = Pick(0, m);
      for (int j = 0; j < n; ++j) {
        const bool acts = p.B(axis, j) != 0.0 && (n == 1 || Pick(0, 3) == 0);
        if (acts) {
          p.health[static_cast<std::size_t>(j)].effectiveness = 0.0;
        } else if (n > 1) {
          p.B(axis, j) = 0.0;
        }
      }
      break;
    }
    case 4: stick(Pick(0, n)); break;
    default:
      for (int j = 0; j < n; ++j) {
        const int what = Pick(0, 6);
        if (what == 0) fault(j);
        if (what == 1) stick(j);
      }
      break;
  }
}

// Mixed units on B (m×n): each row (an axis in N, kN or mN·m) or each column (a command in
// other units) times 10^k, k ∈ [−6, 12], or one entry set to ±10^k, k ∈ [6, 12]. Returns what
// was done, for the case's origin.
inline std::string MixUnits(Eigen::MatrixXd& B) {
  const int mode = Pick(0, 3);
  if (mode == 2) {
    const int i = Pick(0, static_cast<int>(B.rows())), j = Pick(0, static_cast<int>(B.cols()));
    const int k = Pick(6, 13);
    B(i, j) = (Pick(0, 2) == 0 ? 1.0 : -1.0) * std::pow(10.0, k);
    return " entry (" + std::to_string(i) + "," + std::to_string(j) + ") 1e" + std::to_string(k);
  }
  std::string what = mode == 0 ? " rows 1e" : " columns 1e";
  const Eigen::Index count = mode == 0 ? B.rows() : B.cols();
  for (Eigen::Index k = 0; k < count; ++k) {
    const int decade = Pick(-6, 13);
    if (mode == 0) B.row(k) *= std::pow(10.0, decade);
    if (mode == 1) B.col(k) *= std::pow(10.0, decade);
    what += (k == 0 ? "" : ",") + std::to_string(decade);
  }
  return what;
}

}  // namespace internal

// Sets p.tau for the requested kind. Attainable: τ = B_model u* with u* inside the faulted
// box for mobile actuators and at the held command for the others. Boundary: u* maximises
// dᵀ B_model u over the box for a random direction d, so τ is on a face (often a vertex) of the
// attainable set. Unattainable: that boundary τ pushed outwards along d, by 5 % to 100 % of the
// force the box can reach.
//
// Then, in a sixth of the cases, τ ← c·τ with c ∈ {0, 1e-300, 1e-12}. c·τ is known attainable
// when the point u₀ (mobile actuators at 0, immobile ones at their held command) is in the box
// and produces exactly 0, and τ was attainable or c = 0; the kind returned says so, else it is
// kUnattainable (not known attainable). Returns the kind of the demand set.
inline DemandKind GenerateDemand(Problem& p, DemandKind kind) {
  const int m = p.axes(), n = p.actuators();
  const Eigen::MatrixXd model = test::ModelB(p);
  Eigen::VectorXd lower, upper;
  test::AdjustedBounds(p, &lower, &upper);
  Eigen::VectorXd direction(m);
  if (kind != DemandKind::kAttainable) {
    for (int i = 0; i < m; ++i) direction[i] = Number(-1.0, 1.0);
    if (direction.squaredNorm() == 0.0) direction[0] = 1.0;
  }
  const Eigen::VectorXd slope = model.transpose() * direction;
  Eigen::VectorXd u(n);
  double reach = 0.0;  // Σ_j ‖b_j‖∞ max(|u̲_j|, |ū_j|)
  for (int j = 0; j < n; ++j) {
    reach += model.col(j).lpNorm<Eigen::Infinity>() * std::max(std::abs(lower[j]), std::abs(upper[j]));
    if (!Mobile(p, j)) {
      u[j] = HeldCommand(p, j, lower, upper);
    } else if (kind == DemandKind::kAttainable) {
      u[j] = Number(lower[j], upper[j]);
    } else {
      u[j] = slope[j] > 0.0 ? upper[j] : slope[j] < 0.0 ? lower[j] : 0.5 * (lower[j] + upper[j]);
    }
  }
  p.tau = model * u;
  if (kind == DemandKind::kUnattainable) {
    p.tau += Number(0.05, 1.0) * (reach + 1e-3) * direction / direction.norm();
  }
  if (Pick(0, 6) != 0) return kind;
  const double shrink = *rc::gen::element(0.0, 1e-300, 1e-12);
  p.tau = shrink * p.tau;
  Eigen::VectorXd origin(n);
  bool inside = true;
  for (int j = 0; j < n; ++j) {
    origin[j] = Mobile(p, j) ? 0.0 : HeldCommand(p, j, lower, upper);
    inside = inside && lower[j] <= origin[j] && origin[j] <= upper[j];
  }
  const bool origin_attains_zero = inside && ((model * origin).array() == 0.0).all();
  const bool attainable = kind != DemandKind::kUnattainable || shrink == 0.0;
  return origin_attains_zero && attainable ? DemandKind::kAttainable : DemandKind::kUnattainable;
}

// A whole problem: dimensions, family, B, bounds, faults, weights, then the demand.
inline GeneratedProblem GenerateProblem(const GeneratorLimits& limits = {}) {
  GeneratedProblem g;
  Problem& p = g.problem;
  const auto& vehicles = internal::ShippedVehicles();
  const int families = limits.vehicles && !vehicles.empty() ? 4 : 3;
  g.family = static_cast<MatrixFamily>(Pick(0, families));
  if (limits.mixed_units && Pick(0, 4) == 0) g.family = MatrixFamily::kMixedUnits;
  const bool vehicle_base = g.family == MatrixFamily::kMixedUnits && limits.vehicles && !vehicles.empty() &&
                            Pick(0, 2) == 0;
  if (g.family == MatrixFamily::kVehicle || vehicle_base) {
    const reference::Vehicle& v = vehicles[static_cast<std::size_t>(Pick(0, static_cast<int>(vehicles.size())))];
    const double speed = v.nominal_speed * *rc::gen::element(1.0, 0.5, 2.0);
    p.B = v.Effectiveness(speed);
    p.lower = v.Lower();
    p.upper = v.Upper();
    g.origin = std::string(vehicle_base ? "mixed-units " : "") + "vehicle " + v.name;
    if (limits.faults && !v.fault_cases.empty() && Pick(0, 2) == 1) {
      const auto& fault_case = v.fault_cases[static_cast<std::size_t>(Pick(0, static_cast<int>(v.fault_cases.size())))];
      p.health = fault_case.health;
      g.origin += ", " + fault_case.name;
    } else if (limits.faults) {
      internal::GenerateFaults(p);
    }
  } else {
    const int m = *rc::gen::inRange(1, limits.max_axes + 1);  // dimensions: size-scaled
    const int n = *rc::gen::inRange(m, limits.max_actuators + 1);
    const double force_scale = *rc::gen::element(1.0, 1.0, 1e-3, 1e3);
    const double command_scale = *rc::gen::element(1.0, 1.0, 1e-2, 1e2);
    g.origin = std::string(ToString(g.family)) + " " + std::to_string(m) + "x" + std::to_string(n);
    if (g.family == MatrixFamily::kRankDeficient) {
      const int rank = Pick(0, m);  // r < m
      p.B = internal::RankDeficientMatrix(m, n, rank);
      g.origin += " rank " + std::to_string(rank);
    } else if (g.family == MatrixFamily::kIllConditioned) {
      const int decades = Pick(0, 9);  // condition 10^decades
      Eigen::VectorXd sigma(m);
      for (int i = 0; i < m; ++i) sigma[i] = std::pow(10.0, -decades * (m == 1 ? 0.0 : double(i) / (m - 1)));
      p.B = internal::Orthonormal(m, m) * sigma.asDiagonal() * internal::Orthonormal(n, m).transpose();
      p.B *= std::sqrt(double(n));  // entries of order 1, like the dense family
      g.origin += " cond 1e" + std::to_string(decades);
    } else {
      p.B = internal::DenseMatrix(m, n);
    }
    p.B *= force_scale;
    if (g.family == MatrixFamily::kMixedUnits) g.origin += internal::MixUnits(p.B);
    internal::GenerateBounds(n, command_scale, &p.lower, &p.upper);
    if (limits.faults) internal::GenerateFaults(p);
  }
  const int m = p.axes(), n = p.actuators();
  if (limits.faults) p.fault_model = *rc::gen::element(FaultModel::kEffectivenessAware, FaultModel::kWeightOnly);
  if (limits.weights) {
    if (Pick(0, 3) == 0) {
      p.actuator_weight.resize(n);
      for (int j = 0; j < n; ++j) p.actuator_weight[j] = Number(0.1, 10.0);
    }
    if (Pick(0, 4) == 0) {
      p.demand_weight.resize(m);
      for (int i = 0; i < m; ++i) p.demand_weight[i] = Number(0.5, 2.0);
    }
    if (Pick(0, 4) == 0) {
      p.preferred.resize(n);
      for (int j = 0; j < n; ++j) p.preferred[j] = Number(p.lower[j], p.upper[j]);
    }
    p.gamma = *rc::gen::element(1e6, 1e3, 1e8);
  }
  if (vehicle_base) g.origin += internal::MixUnits(p.B);
  g.demand = *rc::gen::element(DemandKind::kAttainable, DemandKind::kBoundary, DemandKind::kUnattainable);
  g.demand = GenerateDemand(p, g.demand);
  return g;
}

// Every actuator failed: the problem is invalid (ValidateProblem rejects it).
inline bool AllFailed(const Problem& p) {
  if (p.health.empty()) return false;
  return std::all_of(p.health.begin(), p.health.end(), [](const ActuatorHealth& h) { return h.effectiveness == 0.0; });
}

inline bool AnyFailed(const Problem& p) {
  return std::any_of(p.health.begin(), p.health.end(), [](const ActuatorHealth& h) { return h.effectiveness == 0.0; });
}

// Numerical rank of the mobile actuators' columns of B_model (σ_i > 1e-10 σ_max): below m, some
// direction of τ cannot be produced.
inline int MobileRank(const Problem& p) {
  const Eigen::MatrixXd model = test::ModelB(p);
  Eigen::MatrixXd mobile = Eigen::MatrixXd::Zero(p.axes(), p.actuators());
  for (int j = 0; j < p.actuators(); ++j) {
    if (Mobile(p, j)) mobile.col(j) = model.col(j);
  }
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(mobile).singularValues();
  if (sigma.size() == 0 || sigma[0] == 0.0) return 0;
  return static_cast<int>((sigma.array() > 1e-10 * sigma[0]).count());
}

// Per axis, |τ_i| + Σ_j |B_model,ij|·max(|u̲_j|, |ū_j|) over the fault-adjusted box (a removed
// actuator at its fixed command): the most any command can produce on axis i, plus the demand.
// EffectiveProblem::axis_force_scale's definition, computed here from the test support's model.
inline Eigen::VectorXd AxisForceScale(const Problem& p) {
  const Eigen::MatrixXd model = test::ModelB(p);
  Eigen::VectorXd lower, upper;
  test::AdjustedBounds(p, &lower, &upper);
  const Eigen::VectorXd reach = lower.cwiseAbs().cwiseMax(upper.cwiseAbs());
  return p.tau.cwiseAbs() + model.cwiseAbs() * reach;
}

}  // namespace ftalloc::proptest
