// Each actuator kind's column of B against entries computed by hand (docs/vehicles.md).
#include <gtest/gtest.h>

#include <cmath>

#include "ftalloc/reference/vehicle.h"

namespace ftalloc::reference {
namespace {

Actuator Rotor(const Eigen::Vector3d& position, double ct, double km) {
  Actuator a;
  a.type = ActuatorType::kRotor;
  a.position = position;
  a.direction = Eigen::Vector3d(0, 0, -1);  // up in PX4's FRD frame
  a.thrust_coefficient = ct;
  a.moment_coefficient = km;
  a.upper = 1.0;
  return a;
}

// PX4's quadrotor X: 1 front right CCW, 2 rear left CCW, 3 front left CW, 4 rear right CW.
Vehicle QuadrotorX() {
  Vehicle v;
  v.axes = {Axis::kX, Axis::kY, Axis::kZ, Axis::kK, Axis::kM, Axis::kN};
  const double d = 0.2, ct = 5.0, km = 0.05;
  v.actuators = {Rotor({d, d, 0}, ct, km), Rotor({-d, -d, 0}, ct, km), Rotor({d, -d, 0}, ct, -km),
                 Rotor({-d, d, 0}, ct, -km)};
  return v;
}

TEST(ActuatorKinds, QuadrotorXRotorsGiveThrustRollPitchAndSignedYaw) {
  const Eigen::MatrixXd B = QuadrotorX().Effectiveness();
  const int X = 0, Y = 1, Z = 2, K = 3, M = 4, N = 5;
  // Column = [CT·a; CT·(r × a) − CT·KM·a], a = (0, 0, −1): r × a = (−r_y, r_x, 0).
  const double thrust = -5.0, lever = 5.0 * 0.2, yaw = 5.0 * 0.05;
  const double expected_K[] = {-lever, lever, lever, -lever};
  const double expected_M[] = {lever, -lever, lever, -lever};
  const double expected_N[] = {yaw, yaw, -yaw, -yaw};  // CCW rotors (KM > 0) yaw the body clockwise: +N
  for (int j = 0; j < 4; ++j) {
    EXPECT_DOUBLE_EQ(B(X, j), 0.0);
    EXPECT_DOUBLE_EQ(B(Y, j), 0.0);
    EXPECT_DOUBLE_EQ(B(Z, j), thrust) << j;
    EXPECT_DOUBLE_EQ(B(K, j), expected_K[j]) << j;
    EXPECT_DOUBLE_EQ(B(M, j), expected_M[j]) << j;
    EXPECT_DOUBLE_EQ(B(N, j), expected_N[j]) << j;
  }
  EXPECT_GT(B.row(N).norm(), 0.0);  // the quadrotor had no yaw authority at all
}

TEST(ActuatorKinds, TiltedRotorCarriesForceMomentAndReactionTorqueAlongItsAxis) {
  Vehicle v;
  v.axes = {Axis::kX, Axis::kY, Axis::kZ, Axis::kK, Axis::kM, Axis::kN};
  Actuator a = Rotor({0.0, 0.3, -0.1}, 2.0, 0.1);
  a.direction = Eigen::Vector3d(1, 0, -1) / std::sqrt(2.0);
  v.actuators = {a};
  const Eigen::MatrixXd B = v.Effectiveness();
  const double s = 2.0 / std::sqrt(2.0);  // CT·a = (s, 0, −s)
  // r × a = (0.3·(−1) − (−0.1)·0, (−0.1)·1 − 0·(−1), 0·0 − 0.3·1)/√2 = (−0.3, −0.1, −0.3)/√2
  const double expected[] = {s, 0.0, -s, s * -0.3 - 0.1 * s, s * -0.1, s * -0.3 + 0.1 * s};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(B(i, 0), expected[i], 1e-15) << i;
}

TEST(ActuatorKinds, ControlSurfaceColumnIsItsForceAndTorqueAtEverySpeed) {
  Vehicle v;
  v.axes = {Axis::kZ, Axis::kK, Axis::kM, Axis::kN};
  Actuator elevator;
  elevator.type = ActuatorType::kFixedColumn;
  elevator.column << 0, 0, -4, 0, 3, 0;
  v.actuators = {elevator};
  for (double speed : {0.0, 1.0, 20.0}) {
    const Eigen::MatrixXd B = v.Effectiveness(speed);
    EXPECT_DOUBLE_EQ(B(0, 0), -4.0);
    EXPECT_DOUBLE_EQ(B(1, 0), 0.0);
    EXPECT_DOUBLE_EQ(B(2, 0), 3.0);
    EXPECT_DOUBLE_EQ(B(3, 0), 0.0);
  }
}

}  // namespace
}  // namespace ftalloc::reference
