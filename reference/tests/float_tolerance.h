// Tolerances for comparing a float32 allocator ("-f32") with its double counterpart, derived
// from float's ε and the problem's conditioning. Shared by the vehicle and regression suites.
#pragma once

#include <Eigen/SVD>
#include <cmath>
#include <limits>

#include "ftalloc/problem.h"

namespace ftalloc::reference {

inline constexpr double kFloatEpsilon = std::numeric_limits<float>::epsilon();
// Beyond this κ, float (κ ε_f > 1e-4, the float demand tolerance) is not expected to resolve
// the answer: such cases are compared in double only.
inline constexpr double kFloatResolvableCondition = 1e3;

// κ of B W^{-1/2} over the actuators that can move (the weighted B the float solve works on):
// a perturbation of ε relative in the data moves the unique MIN-NORM/WLS command by about κ ε
// of its range. An axis lost to a fault (σ below 1e-10 σ_max) is lost in both: κ of the rest.
inline double WeightedCondition(const EffectiveProblem& e) {
  Eigen::MatrixXd A(e.axes(), e.actuators());
  int columns = 0;
  for (int j = 0; j < e.actuators(); ++j) {
    if (!e.free[j] || !(e.inverse_weight[j] > 0.0) || e.lower[j] == e.upper[j]) continue;
    A.col(columns++) = e.B.col(j) * std::sqrt(e.inverse_weight[j]);
  }
  if (columns == 0) return 1.0;
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(A.leftCols(columns)).singularValues();
  double smallest = sigma[0];
  for (Eigen::Index i = 0; i < sigma.size(); ++i) {
    if (sigma[i] > 1e-10 * sigma[0]) smallest = sigma[i];
  }
  return sigma[0] > 0.0 ? sigma[0] / smallest : 1.0;
}

// Whether float is expected to resolve the problem at all: κ ≤ kFloatResolvableCondition, B over
// the movable actuators of full row rank (a dependent row is exact in double but rounded apart
// in float, which changes which faces of the attainable set exist), and command units within a
// factor 1e3 of each other (after normalisation by the largest bound, an actuator 1e3 times
// smaller sits in B'u' under the rounding of the others' terms: κ ε_f of the largest), and
// inverse weights of the movable actuators within 1e-19 (√FLT_MIN) of the largest (below it an
// actuator d'² underflows in float and cannot move, while double still moves it: SLS's first
// stage then finds a different closest attainable τ*).
inline bool FloatResolvable(const EffectiveProblem& e) {
  if (WeightedCondition(e) > kFloatResolvableCondition) return false;
  Eigen::MatrixXd A(e.axes(), e.actuators());
  int columns = 0;
  double largest = 0.0, smallest = std::numeric_limits<double>::infinity();
  const double heaviest = e.inverse_weight.maxCoeff();
  for (int j = 0; j < e.actuators(); ++j) {
    if (!e.free[j] || !(e.inverse_weight[j] > 0.0) || e.lower[j] == e.upper[j]) continue;
    if (e.inverse_weight[j] < 1e-19 * heaviest) return false;
    A.col(columns++) = e.B.col(j) * std::sqrt(e.inverse_weight[j]);
    const double size = std::max(std::abs(e.lower[j]), std::abs(e.upper[j]));
    largest = std::max(largest, size);
    smallest = std::min(smallest, size);
  }
  if (columns < e.axes()) return false;
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(A.leftCols(columns)).singularValues();
  return sigma[sigma.size() - 1] > 1e-10 * sigma[0] && largest <= 1e3 * smallest;
}

// The command tolerance, relative to each actuator's range: 1024 κ ε_f (the 1024 ε of the
// float demand tolerance — Higham's γ_{mn} at m = 6, n = 32 with a margin of 5 — carried to
// the command through κ).
inline double FloatCommandTolerance(double condition) { return 1024.0 * condition * kFloatEpsilon; }

}  // namespace ftalloc::reference
