#include "ftalloc/reference/auv_model.h"

#include <Eigen/LU>
#include <cmath>

namespace ftalloc::reference {
namespace {

// Applies `f` to every hydrodynamic coefficient of p.
template <typename F>
void ForEachHydrodynamic(AuvParameters& p, F f) {
  for (double* c : {&p.X_udot, &p.Y_vdot, &p.Y_rdot, &p.Z_wdot, &p.Z_qdot, &p.M_wdot, &p.M_qdot,
                    &p.N_vdot, &p.N_rdot, &p.X_uu, &p.Y_vv, &p.Y_rr, &p.Z_ww, &p.Z_qq, &p.M_ww,
                    &p.M_qq, &p.N_vv, &p.N_rr, &p.X_vr, &p.X_rr, &p.X_wq, &p.X_qq, &p.Y_ur,
                    &p.Y_uv, &p.Z_uq, &p.Z_uw, &p.M_uq, &p.M_uw, &p.N_ur, &p.N_uv}) {
    *c = f(*c);
  }
}

}  // namespace

AuvParameters AuvParameters::ScaledHydrodynamics(double factor) const {
  AuvParameters p = *this;
  ForEachHydrodynamic(p, [factor](double c) { return factor * c; });
  return p;
}

AuvParameters AuvParameters::RigidBodyOnly() const {
  AuvParameters p = *this;
  ForEachHydrodynamic(p, [](double) { return 0.0; });
  p.buoyancy = p.weight;
  return p;
}

AuvModel::AuvModel(const AuvParameters& parameters) : parameters_(parameters) {
  const AuvParameters& p = parameters_;
  const double mzg = p.mass * p.cg_z;
  // Rigid body (Prestero eq. 3.x with x_g = y_g = 0, p = 0) plus added mass moved to the left.
  mass_ << p.mass - p.X_udot, 0, 0, mzg, 0,
           0, p.mass - p.Y_vdot, 0, 0, -p.Y_rdot,
           0, 0, p.mass - p.Z_wdot, -p.Z_qdot, 0,
           mzg, 0, -p.M_wdot, p.inertia_yy - p.M_qdot, 0,
           0, -p.N_vdot, 0, 0, p.inertia_zz - p.N_rdot;
  mass_inverse_ = mass_.inverse();
}

Wrench5 AuvModel::NonActuatorForces(const Velocity5& velocity, const Velocity5& relative,
                                    double pitch) const {
  const AuvParameters& p = parameters_;
  const double u = velocity[0], v = velocity[1], w = velocity[2], q = velocity[3], r = velocity[4];
  const double ur = relative[0], vr = relative[1], wr = relative[2];
  const double m = p.mass, zg = p.cg_z;
  const double s = std::sin(pitch), c = std::cos(pitch);
  Wrench5 f;
  // Rigid-body Coriolis and centripetal terms (the left side of Prestero's eqs., p = 0).
  f[0] = m * (v * r - w * q);
  f[1] = -m * (u * r + zg * q * r);
  f[2] = m * (u * q + zg * q * q);
  f[3] = m * zg * (v * r - w * q);
  f[4] = 0.0;
  // Hydrostatics (eq. 1's g(η), φ = 0): net weight along body axes and the CG's righting moment.
  f[0] += -(p.weight - p.buoyancy) * s;
  f[2] += (p.weight - p.buoyancy) * c;
  f[3] += -p.cg_z * p.weight * s;
  // Damping (eq. 6) and lift / added-mass cross terms (eq. 7) on the water-relative velocity.
  f[0] += p.X_uu * ur * std::abs(ur) + p.X_wq * wr * q + p.X_qq * q * q + p.X_vr * vr * r + p.X_rr * r * r;
  f[1] += p.Y_vv * vr * std::abs(vr) + p.Y_rr * r * std::abs(r) + p.Y_ur * ur * r + p.Y_uv * ur * vr;
  f[2] += p.Z_ww * wr * std::abs(wr) + p.Z_qq * q * std::abs(q) + p.Z_uq * ur * q + p.Z_uw * ur * wr;
  f[3] += p.M_ww * wr * std::abs(wr) + p.M_qq * q * std::abs(q) + p.M_uq * ur * q + p.M_uw * ur * wr;
  f[4] += p.N_vv * vr * std::abs(vr) + p.N_rr * r * std::abs(r) + p.N_ur * ur * r + p.N_uv * ur * vr;
  return f;
}

Matrix5 AuvModel::ForceJacobian(const Velocity5& nu) const {
  const AuvParameters& p = parameters_;
  const double u = nu[0], v = nu[1], w = nu[2], q = nu[3], r = nu[4];
  const double m = p.mass, zg = p.cg_z;
  const double au = std::abs(u), av = std::abs(v), aw = std::abs(w), aq = std::abs(q), ar = std::abs(r);
  Matrix5 J;
  // Columns ∂/∂u, ∂/∂v, ∂/∂w, ∂/∂q, ∂/∂r of each row of NonActuatorForces (d(x|x|)/dx = 2|x|).
  J.row(0) << 2 * p.X_uu * au, (m + p.X_vr) * r, (-m + p.X_wq) * q, (-m + p.X_wq) * w + 2 * p.X_qq * q,
      (m + p.X_vr) * v + 2 * p.X_rr * r;
  J.row(1) << (-m + p.Y_ur) * r + p.Y_uv * v, 2 * p.Y_vv * av + p.Y_uv * u, 0.0, -m * zg * r,
      (-m + p.Y_ur) * u - m * zg * q + 2 * p.Y_rr * ar;
  J.row(2) << (m + p.Z_uq) * q + p.Z_uw * w, 0.0, 2 * p.Z_ww * aw + p.Z_uw * u,
      (m + p.Z_uq) * u + 2 * m * zg * q + 2 * p.Z_qq * aq, 0.0;
  J.row(3) << p.M_uq * q + p.M_uw * w, m * zg * r, -m * zg * q + 2 * p.M_ww * aw + p.M_uw * u,
      -m * zg * w + 2 * p.M_qq * aq + p.M_uq * u, m * zg * v;
  J.row(4) << p.N_ur * r + p.N_uv * v, 2 * p.N_vv * av + p.N_uv * u, 0.0, 0.0, 2 * p.N_rr * ar + p.N_ur * u;
  return J;
}

Velocity5 AuvModel::CurrentInBody(const Eigen::Vector3d& current, double pitch, double yaw) {
  // ν_c = Rᵀ(θ, ψ) v_c with R = R_z(ψ) R_y(θ).
  const double cp = std::cos(pitch), sp = std::sin(pitch), cy = std::cos(yaw), sy = std::sin(yaw);
  const double n = current[0], e = current[1], d = current[2];
  const double horizontal = cy * n + sy * e;  // along the heading
  Velocity5 nu;
  nu << cp * horizontal - sp * d, -sy * n + cy * e, sp * horizontal + cp * d, 0.0, 0.0;
  return nu;
}

AuvState AuvModel::Derivative(const AuvState& x, const Wrench5& tau, const Eigen::Vector3d& current) const {
  const Velocity5 nu = x.head<5>();
  const double theta = x[kPitch], psi = x[kYaw];
  const Velocity5 relative = nu - CurrentInBody(current, theta, psi);
  AuvState dx;
  dx.head<5>() = mass_inverse_ * (NonActuatorForces(nu, relative, theta) + tau);
  // Kinematics, η̇ = J(η) ν with φ = 0 (Fossen's Euler-angle transform).
  const double u = nu[0], v = nu[1], w = nu[2], q = nu[3], r = nu[4];
  const double ct = std::cos(theta), st = std::sin(theta), cps = std::cos(psi), sps = std::sin(psi);
  dx[kNorth] = cps * ct * u - sps * v + cps * st * w;
  dx[kEast] = sps * ct * u + cps * v + sps * st * w;
  dx[kDepth] = -st * u + ct * w;
  dx[kPitch] = q;
  dx[kYaw] = r / ct;
  return dx;
}

double AuvModel::KineticEnergy(const AuvState& x) const {
  const Velocity5 nu = x.head<5>();
  return 0.5 * nu.dot(mass_ * nu);
}

}  // namespace ftalloc::reference
