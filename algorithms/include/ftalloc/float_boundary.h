// The boundary of the "-f32" active-set allocators: the problem normalised so that its entries
// are O(1), converted to float; the float answer converted back into the double box.
#pragma once

#include <Eigen/Core>

#include "ftalloc/problem.h"
#include "ftalloc/scalar_types.h"
#include "ftalloc/status.h"

namespace ftalloc {

// With s_B = max|B_ij|, s_u = max_j max(|u̲_j|, |ū_j|, |u_p,j|) and d_max = max d_j (each 1 when
// 0), the change of variables u = s_u u', B = s_B B', τ = s_B s_u τ' maps
//   ½(u − u_p)ᵀ diag(1/d)(u − u_p) + ½(Bu − τ)ᵀ diag(1/c)(Bu − τ)
// to s_u²/d_max times the same objective in (B', u', τ') with d' = d/d_max and
// c' = c/(s_B² d_max) (BoxActiveSet's form; MIN-NORM has c = 0). Every entry of B', u̲', ū', u_p'
// is then in [−1, 1] and d' in [0, 1] — a positive inverse weight below float's smallest normal
// after normalisation (1e-38 of the largest) is raised to FLT_MIN, not flushed to 0: the actuator
// stays mobile where it must move (SLS's weight-free stage 1), and nowhere else does float
// resolve the difference (float_boundary.cpp). The multipliers of
// the stated problem are λ = λ'·s_u/(s_B d_max) and g = g'·s_u/d_max.
// A demand beyond kFarDemand = 1e12 × what the normalised box can reach is scaled down to it in
// double before the conversion: the minimiser then depends only on τ's direction, to within
// reach/‖τ‖ = 1e-12 relative, below float's rounding (MIN-NORM/SLS: τ* of an unattainable τ;
// WLS: the effort term's share), and τ' cannot overflow. c' is clamped into [1e-20, 1e30] and
// W_v' = W_v / max W_v to ≥ 1e-18, bounds beyond which the answer no longer changes in float
// (derivations in float_boundary.cpp), so every valid double problem has a float image; Load()
// still refuses a non-finite converted entry, naming the field. Allocation-free after the first
// Load() of a size.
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
