#include "ftalloc/reference/actuators.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace ftalloc::reference {

bool ActuatorBank::Create(const Vehicle& vehicle, const ActuatorDynamics& dynamics, ActuatorBank* out,
                          std::string* error) {
  const std::vector<Axis> expected = {Axis::kX, Axis::kY, Axis::kZ, Axis::kM, Axis::kN};
  if (vehicle.axes != expected) {
    *error = "vehicle '" + vehicle.name + "': axes must be [X, Y, Z, M, N] for the 5-DOF AUV plant";
    return false;
  }
  if (!(dynamics.thrust_coefficient > 0) || !(dynamics.thruster_time_constant > 0) ||
      !(dynamics.fin_time_constant > 0) || !(dynamics.thruster_rate_limit > 0) ||
      !(dynamics.fin_rate_limit > 0)) {
    *error = "actuator_dynamics: every coefficient, time constant and rate limit must be > 0";
    return false;
  }
  for (const Actuator& a : vehicle.actuators) {
    if (a.type != ActuatorType::kThruster && a.type != ActuatorType::kFin) {
      *error = "vehicle '" + vehicle.name + "': actuator '" + a.name +
               "': the AUV plant simulates thrusters and fins only";
      return false;
    }
  }
  out->vehicle_ = vehicle;
  out->dynamics_ = dynamics;
  return true;
}

Eigen::VectorXd ActuatorBank::Setpoints(const Eigen::VectorXd& commands) const {
  Eigen::VectorXd sp(size());
  for (int j = 0; j < size(); ++j) {
    const Actuator& a = vehicle_.actuators[static_cast<std::size_t>(j)];
    const double c = std::clamp(commands[j], a.lower, a.upper);  // eq. 38
    // Thruster: n = sgn(T) √(|T| / T_n|n|), the nominal inverse of eq. 3.
    sp[j] = a.type == ActuatorType::kThruster
                ? std::copysign(std::sqrt(std::abs(c) / dynamics_.thrust_coefficient), c)
                : c;
  }
  return sp;
}

Eigen::VectorXd ActuatorBank::CommandRateLimits(const Eigen::VectorXd& previous_commands, double period) const {
  Eigen::VectorXd rate(size());
  for (int j = 0; j < size(); ++j) {
    const Actuator& a = vehicle_.actuators[static_cast<std::size_t>(j)];
    if (a.type != ActuatorType::kThruster) {
      rate[j] = dynamics_.fin_rate_limit;  // rad/s, the command's own unit
      continue;
    }
    const double k = dynamics_.thrust_coefficient;
    const double shaft = std::sqrt(std::abs(std::clamp(previous_commands[j], a.lower, a.upper)) / k);  // n₀, rad/s
    const double step = dynamics_.thruster_rate_limit * period;  // a, rad/s
    const double change = shaft >= step ? k * step * (2.0 * shaft - step)                // |T| shrinking
                                        : k * (shaft * shaft + (step - shaft) * (step - shaft));  // through 0
    rate[j] = change / period;  // N/s
  }
  return rate;
}

Eigen::VectorXd ActuatorBank::Derivative(const Eigen::VectorXd& state, const Eigen::VectorXd& setpoints) const {
  Eigen::VectorXd d(size());
  for (int j = 0; j < size(); ++j) {
    const bool thruster = vehicle_.actuators[static_cast<std::size_t>(j)].type == ActuatorType::kThruster;
    const double time_constant = thruster ? dynamics_.thruster_time_constant : dynamics_.fin_time_constant;
    const double rate = thruster ? dynamics_.thruster_rate_limit : dynamics_.fin_rate_limit;
    d[j] = std::clamp((setpoints[j] - state[j]) / time_constant, -rate, rate);
  }
  return d;
}

Eigen::VectorXd ActuatorBank::Outputs(const Eigen::VectorXd& state, const ActuatorCondition& condition) const {
  Eigen::VectorXd y(size());
  for (int j = 0; j < size(); ++j) {
    const Actuator& a = vehicle_.actuators[static_cast<std::size_t>(j)];
    const double f = condition.effectiveness[j], b = condition.bias[j];
    if (a.type == ActuatorType::kThruster) {
      // eq. 3 with b_n = −(1 − f) T_n|n|: T = f T_n|n| n|n| (+ a thrust bias).
      y[j] = f * dynamics_.thrust_coefficient * state[j] * std::abs(state[j]) + b;
    } else {
      // eq. 4's (δ + b_δ), the servo reaching only f of the deflection; the fin stops at its limits.
      y[j] = std::clamp(f * state[j] + b, a.lower, a.upper);
    }
  }
  return y;
}

Wrench5 ActuatorBank::Wrench(const Eigen::VectorXd& state, const ActuatorCondition& condition, double speed) const {
  const Eigen::VectorXd y = Outputs(state, condition);
  Eigen::Matrix<double, 6, 1> total = Eigen::Matrix<double, 6, 1>::Zero();
  for (int j = 0; j < size(); ++j) {
    const Actuator& a = vehicle_.actuators[static_cast<std::size_t>(j)];
    // Thruster: its thrust along its axis. Fin: lift L_δ u² (δ + b_δ) (eq. 4, Prestero's Y_uuδr).
    const double magnitude = a.type == ActuatorType::kThruster ? y[j] : a.lift_coefficient * speed * speed * y[j];
    const Eigen::Vector3d force = magnitude * a.direction;
    total.head<3>() += force;
    total.tail<3>() += a.position.cross(force);  // moment about the centre of buoyancy
  }
  Wrench5 w;
  w << total[0], total[1], total[2], total[4], total[5];  // roll (K) is not modelled
  return w;
}

Eigen::MatrixXd ActuatorBank::TrueEffectiveness(const ActuatorCondition& condition, double speed) const {
  return vehicle_.Effectiveness(speed) * condition.effectiveness.asDiagonal();
}

ActuatorCondition ActuatorBank::Healthy() const {
  return {Eigen::VectorXd::Ones(size()), Eigen::VectorXd::Zero(size())};
}

}  // namespace ftalloc::reference
