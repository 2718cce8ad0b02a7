// The boundary of the "-f32" active-set allocators: the problem normalised so that its entries
// are O(1), converted to float; the float answer converted back into the double box.
#pragma once

#include <Eigen/Core>

#include "ftalloc/problem.h"
#include "scalar_types.h"
#include "ftalloc/status.h"

namespace ftalloc {

// u = s_u u', B = s_B B', τ = s_B s_u τ' (s_B = max|B_ij|, s_u = max_j max(|u̲_j|, |ū_j|, |u_p,j|),
// d_max = max d_j; each 1 when 0) maps BoxActiveSet's objective to s_u²/d_max times the same in
// (B', u', τ') with d' = d/d_max, c' = c/(s_B² d_max); back: λ = λ'·s_u/(s_B d_max), g = g'·s_u/d_max.
// d' below FLT_MIN is raised to FLT_MIN (stays mobile); τ beyond kFarDemand × reach is scaled down;
// c' and W_v' are clamped where float's answer no longer changes (float_boundary.cpp), so every
// valid double problem has a float image. See docs/float32.md, 'The boundary of the active sets'.
class FloatBoundary {
 public:
  using Matrix = ScalarTypes<float>::Matrix;
  using Vector = ScalarTypes<float>::Vector;
  using AxisVector = ScalarTypes<float>::AxisVector;

  static constexpr double kFarDemand = 1e12;

  // c: inverse demand weights (m) of WLS, or nullptr (MIN-NORM/SLS). demand_weight: W_v (m),
  // normalised by its largest entry. force_scale: EffectiveProblem::force_scale of the problem.
  // False (with solution's message set, naming the field) if a converted entry is not finite.
  bool Load(const Eigen::MatrixXd& B, const Eigen::VectorXd& tau, const Eigen::VectorXd& lower,
            const Eigen::VectorXd& upper, const Eigen::VectorXd& preferred, const Eigen::VectorXd& d,
            const Eigen::VectorXd* c, const Eigen::VectorXd& demand_weight, Solution* solution);

  // Sizes every buffer for m×n, so that a first Load() of that size later allocates nothing.
  void Reserve(Eigen::Index axes, Eigen::Index actuators);

  // u' = u/s_u (a warm start, double → float).
  void ToScaled(const Eigen::VectorXd& u, Vector& scaled) const;
  // u = s_u u', clamped into [lower, upper] (a float rounding of a bound can lie outside the
  // double box by an ulp of float); exactly the bound or u_p where u' is exactly their float
  // image or the actuator cannot move in float. lower/upper: those of the last Load().
  void FromScaled(const Vector& scaled, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                  Eigen::VectorXd& u) const;
  // λ, g of the stated problem from those of the normalised one (divided by `extra`, the
  // solver's own normalisation of d, if any).
  void Multipliers(const AxisVector& lambda, const Vector& g, double extra, ftalloc::AxisVector& lambda_out,
                   Eigen::VectorXd& g_out) const;

  const Matrix& B() const { return B_; }
  const Vector& tau() const { return tau_; }
  const Vector& lower() const { return lower_; }
  const Vector& upper() const { return upper_; }
  const Vector& preferred() const { return preferred_; }
  const Vector& d() const { return d_; }
  const Vector& c() const { return c_; }
  const Vector& demand_weight() const { return demand_weight_; }
  // ‖τ'‖∞ + Σ_j ‖B'_j‖∞ max(|u̲'_j|, |ū'_j|): EffectiveProblem::force_scale of the normalised
  // problem (after the far-demand scaling).
  float force_scale() const { return force_scale_; }
  bool demand_scaled() const { return demand_scaled_; }  // τ was beyond kFarDemand × reach

 private:
  Matrix B_;
  Vector tau_, lower_, upper_, preferred_, d_, c_, demand_weight_;
  Eigen::VectorXd tau_double_;  // m, τ' before conversion (scratch)
  Eigen::VectorXd preferred_double_;  // n, u_p of the last Load()
  double force_unit_ = 1.0;     // s_B
  double command_unit_ = 1.0;   // s_u
  double weight_unit_ = 1.0;    // d_max
  float force_scale_ = 0.0f;
  bool demand_scaled_ = false;
};

}  // namespace ftalloc
