// Physics sanity of the REMUS 100 plant: energy, symmetry, linearisation, RK4's order.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "ftalloc/reference/auv_model.h"
#include "ftalloc/reference/simulator.h"

namespace ftalloc::reference {
namespace {

AuvState Moving() {
  AuvState x = AuvState::Zero();
  x << 1.0, 0.1, -0.05, 0.08, -0.12, 0, 0, 5.0, 0.1, 0.3;
  return x;
}

AuvState Integrate(const AuvModel& model, AuvState x, double duration, double h,
                   const Wrench5& tau = Wrench5::Zero()) {
  const auto f = [&](double, const AuvState& s) { return model.Derivative(s, tau); };
  const int steps = static_cast<int>(std::lround(duration / h));
  for (int k = 0; k < steps; ++k) x = Rk4Step(f, k * h, x, h);
  return x;
}

TEST(AuvModel, MassMatrixIsSymmetricPositiveDefinite) {
  const AuvModel model;
  const Matrix5 M = model.MassMatrix();
  EXPECT_LT((M - M.transpose()).norm(), 1e-12);
  Eigen::SelfAdjointEigenSolver<Matrix5> eig(M);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
}

// Rigid body without water (W = B, no hydrodynamic terms): the Coriolis forces do no work, so
// ½νᵀMν + z_g W (1 − cos θ) is conserved.
TEST(AuvModel, RigidBodyConservesEnergy) {
  const AuvModel model(AuvParameters{}.RigidBodyOnly());
  const auto energy = [&](const AuvState& x) {
    return model.KineticEnergy(x) + model.parameters().cg_z * model.parameters().weight * (1 - std::cos(x[kPitch]));
  };
  const AuvState x0 = Moving();
  const AuvState x1 = Integrate(model, x0, 20.0, 0.01);
  EXPECT_NEAR(energy(x1), energy(x0), 1e-8 * energy(x0));
  EXPECT_GT((x1 - x0).head<5>().norm(), 1e-3);  // it did move
}

// With damping and no thrust, the kinetic energy only falls (sampled every second).
TEST(AuvModel, UnforcedVehicleLosesEnergy) {
  AuvParameters p;
  p.buoyancy = p.weight;  // no net buoyancy feeding energy in
  const AuvModel model(p);
  AuvState x = Moving();
  x[kPitch] = 0.0;
  double previous = model.KineticEnergy(x);
  for (int second = 0; second < 30; ++second) {
    x = Integrate(model, x, 1.0, 0.01);
    const double e = model.KineticEnergy(x) + p.cg_z * p.weight * (1 - std::cos(x[kPitch]));
    EXPECT_LT(e, previous) << "at t = " << second + 1 << " s";
    previous = e;
  }
  EXPECT_LT(x[kSurge], 0.5);
}

// Port-starboard mirror: (v, r, y, ψ) → −(v, r, y, ψ) gives the mirrored trajectory.
TEST(AuvModel, MirrorSymmetryInTheHorizontalPlane) {
  const AuvModel model;
  const AuvState x = Moving();
  AuvState mirrored = x;
  for (int i : {kSway, kYawRate, kEast, kYaw}) mirrored[i] = -mirrored[i];
  Wrench5 tau;
  tau << 2.0, 0.5, 1.0, 0.2, -0.3;
  Wrench5 tau_mirrored = tau;
  tau_mirrored[1] = -tau[1];
  tau_mirrored[4] = -tau[4];
  AuvState a = Integrate(model, x, 10.0, 0.01, tau), b = Integrate(model, mirrored, 10.0, 0.01, tau_mirrored);
  for (int i : {kSway, kYawRate, kEast, kYaw}) b[i] = -b[i];
  EXPECT_LT((a - b).norm(), 1e-10 * a.norm());
}

TEST(AuvModel, ForceJacobianMatchesFiniteDifferences) {
  const AuvModel model;
  for (const Velocity5& nu : {Velocity5((Velocity5() << 1.0, 0.0, 0.0, 0.0, 0.1).finished()),
                             Velocity5((Velocity5() << 0.5, 0.05, -0.03, 0.02, -0.1).finished()),
                             Velocity5((Velocity5() << 1.3, -0.1, 0.07, -0.05, 0.2).finished())}) {
    const Matrix5 J = model.ForceJacobian(nu);
    Matrix5 fd;
    // Central differences; h small because x|x| is not twice differentiable at 0 (the rule
    // points have v = w = q = 0), where the difference quotient errs by |coefficient|·h.
    const double h = 1e-7;
    for (int j = 0; j < 5; ++j) {
      Velocity5 plus = nu, minus = nu;
      plus[j] += h;
      minus[j] -= h;
      fd.col(j) = (model.NonActuatorForces(plus, plus, 0.1) - model.NonActuatorForces(minus, minus, 0.1)) / (2 * h);
    }
    EXPECT_LT((J - fd).cwiseAbs().maxCoeff(), 1e-5 * (1 + J.cwiseAbs().maxCoeff())) << "J\n" << J << "\nfd\n" << fd;
  }
}

// RK4 is fourth order: halving h divides the error at a fixed time by about 16. On the rigid
// body (smooth: the hydrodynamic x|x| terms would lower the order where a velocity crosses 0).
TEST(Rk4, ConvergesWithOrderFour) {
  const AuvModel model(AuvParameters{}.RigidBodyOnly());
  Wrench5 tau;
  tau << 3.0, 0.0, 7.0, 0.1, 0.2;
  const AuvState x0 = Moving();
  const AuvState reference = Integrate(model, x0, 4.0, 0.0025, tau);
  const double e1 = (Integrate(model, x0, 4.0, 0.08, tau) - reference).norm();
  const double e2 = (Integrate(model, x0, 4.0, 0.04, tau) - reference).norm();
  const double e3 = (Integrate(model, x0, 4.0, 0.02, tau) - reference).norm();
  const double order1 = std::log2(e1 / e2), order2 = std::log2(e2 / e3);
  EXPECT_NEAR(order1, 4.0, 0.5) << e1 << " " << e2;
  EXPECT_NEAR(order2, 4.0, 0.5) << e2 << " " << e3;
}

TEST(AuvModel, CurrentOnlyChangesTheWaterRelativeVelocity) {
  const AuvModel model;
  AuvState x = AuvState::Zero();
  x[kYaw] = 0.7;
  const Eigen::Vector3d current(0.3, -0.2, 0.0);
  // A vehicle drifting with the current has no relative velocity: no hydrodynamic force.
  x.head<5>() = AuvModel::CurrentInBody(current, x[kPitch], x[kYaw]);
  AuvParameters p;
  p.buoyancy = p.weight;
  const AuvModel neutral(p);
  const AuvState d = neutral.Derivative(x, Wrench5::Zero(), current);
  EXPECT_LT(d.head<5>().norm(), 1e-12);
  EXPECT_NEAR(d[kNorth], 0.3, 1e-12);
  EXPECT_NEAR(d[kEast], -0.2, 1e-12);
}

}  // namespace
}  // namespace ftalloc::reference
