// The plant: a torpedo AUV on REMUS 100 coefficients, five degrees of freedom without roll
// (the paper's state x = [u v w q r], eqs. 1 and 5–7) plus kinematics for position and attitude.
//
// Source: Prestero, T. (2001), "Verification of a six-degree of freedom simulation model for the
// REMUS autonomous underwater vehicle", MIT/WHOI M.S. thesis, tables of Chapter 4, as transcribed
// in shared/VEHICLES.md. Where the public transcriptions disagree (Y_v|v|, N_r|r|, M_q|q|,
// Z_w|w|) we take Y_v|v| = −1310, N_r|r| = −94.0, M_q|q| = −188 (the C++ transcription, which
// agrees with the thesis' tables) and Z_w|w| = −131 (three of the four transcriptions).
// Z_q|q| = −0.632 and M_w|w| = +3.18 are not in VEHICLES.md; they follow from the hull's
// axial symmetry (y → z mirrors Y_r|r| and N_v|v|), as in Prestero's tables.
//
// Frames: body x forward, y starboard, z down, origin at the centre of buoyancy; earth frame
// north-east-down. Roll is not modelled (p = φ = 0): the paper's vehicle is roll-stable by its
// metacentric height and its actuators' roll moments cancel pairwise.
#pragma once

#include <Eigen/Core>

namespace ftalloc::reference {

// Index of each state in AuvState.
enum AuvStateIndex {
  kSurge = 0,  // u, m/s
  kSway,       // v, m/s
  kHeave,      // w, m/s
  kPitchRate,  // q, rad/s
  kYawRate,    // r, rad/s
  kNorth,      // x, m (earth)
  kEast,       // y, m (earth)
  kDepth,      // z, m (earth, down positive)
  kPitch,      // θ, rad
  kYaw,        // ψ, rad
  kAuvStateSize
};
using AuvState = Eigen::Matrix<double, kAuvStateSize, 1>;
// Body velocities ν = [u v w q r] and a generalized force on them [X Y Z M N] (N, N·m).
using Velocity5 = Eigen::Matrix<double, 5, 1>;
using Wrench5 = Eigen::Matrix<double, 5, 1>;
using Matrix5 = Eigen::Matrix<double, 5, 5>;

// Prestero's REMUS 100 coefficients (SI units; kg, m, s, rad). Hydrodynamic coefficients are
// grouped so that a robustness case can scale them all (AuvParameters::ScaledHydrodynamics).
struct AuvParameters {
  double mass = 30.48;        // m, kg
  double weight = 299.0;      // W, N
  double buoyancy = 306.0;    // B, N (Prestero's 306 N; transcriptions give 306–310 N)
  double inertia_yy = 3.45;   // I_yy, kg·m²
  double inertia_zz = 3.45;   // I_zz, kg·m²
  double cg_z = 0.0196;       // z_g, m: centre of gravity below the centre of buoyancy

  // Added mass (eq. 5).
  double X_udot = -0.93, Y_vdot = -35.5, Y_rdot = 1.93, Z_wdot = -35.5, Z_qdot = -1.93;
  double M_wdot = -1.93, M_qdot = -4.88, N_vdot = 1.93, N_rdot = -4.88;
  // Quadratic damping (eq. 6).
  double X_uu = -1.62, Y_vv = -1310.0, Y_rr = 0.632, Z_ww = -131.0, Z_qq = -0.632;
  double M_ww = 3.18, M_qq = -188.0, N_vv = -3.18, N_rr = -94.0;
  // Combined added-mass cross terms and body/fin lift (eq. 7; Prestero's X_vr … N_uv).
  double X_vr = 35.5, X_rr = -1.93, X_wq = -35.5, X_qq = -1.93;
  double Y_ur = 5.22, Y_uv = -28.6;
  double Z_uq = -5.22, Z_uw = -28.6;
  double M_uq = -2.0, M_uw = 24.0;
  double N_ur = -2.0, N_uv = -24.0;

  // Every hydrodynamic coefficient (added mass, damping, lift) multiplied by `factor`.
  AuvParameters ScaledHydrodynamics(double factor) const;
  // Rigid body only: every hydrodynamic coefficient 0 and W = B (for energy checks).
  AuvParameters RigidBodyOnly() const;
};

class AuvModel {
 public:
  explicit AuvModel(const AuvParameters& parameters = {});

  const AuvParameters& parameters() const { return parameters_; }
  // M = M_RB + M_A in ν = [u v w q r] (symmetric positive definite).
  const Matrix5& MassMatrix() const { return mass_; }

  // Every force on ν except the actuators' and the added-mass inertia: rigid-body Coriolis,
  // damping, lift and hydrostatics, so that M ν̇ = n(ν_r, θ) + τ. `relative` is ν − ν_current
  // (the hydrodynamic terms see the water-relative velocity); `velocity` is ν itself.
  Wrench5 NonActuatorForces(const Velocity5& velocity, const Velocity5& relative, double pitch) const;

  // ẋ for state x under actuator wrench τ and a constant water current (earth frame, m/s,
  // north-east-down).
  AuvState Derivative(const AuvState& x, const Wrench5& tau,
                      const Eigen::Vector3d& current = Eigen::Vector3d::Zero()) const;

  // ∂n/∂ν of NonActuatorForces at ν (no current: ν_r = ν), analytic. The linear models of the
  // T-S controller are ν̇ ≈ M⁻¹ (∂n/∂ν) δν + M⁻¹ δτ (A_i and B_i of eq. 9).
  Matrix5 ForceJacobian(const Velocity5& velocity) const;

  // Body-frame velocity of the water current at attitude (θ, ψ), as [u v w 0 0].
  static Velocity5 CurrentInBody(const Eigen::Vector3d& current, double pitch, double yaw);

  // Kinetic energy ½ νᵀ M ν, J.
  double KineticEnergy(const AuvState& x) const;

 private:
  AuvParameters parameters_;
  Matrix5 mass_;
  Matrix5 mass_inverse_;
};

}  // namespace ftalloc::reference
