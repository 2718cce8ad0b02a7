// The plant's eight actuators with their physics: thrusters T = (T_n|n| + b_n) n|n| (eq. 3),
// fins F = L_δ (δ + b_δ) u² (eq. 4), first-order lags with rate limits, saturation (eq. 38).
// The allocator commands thrust (N) and deflection (rad), the units of Vehicle::Effectiveness;
// the plant turns a thrust command into a shaft-speed setpoint by inverting eq. 3 nominally.
#pragma once

#include <Eigen/Core>
#include <string>

#include "ftalloc/reference/auv_model.h"
#include "ftalloc/reference/vehicle.h"

namespace ftalloc::reference {

// Our choices (the paper gives none); each is a scenario input.
struct ActuatorDynamics {
  // T_n|n| of eq. 3, N/(rad/s)²: Prestero's REMUS 100 propeller, T = 1.569759e-4 · n|n|.
  double thrust_coefficient = 1.569759e-4;
  double thruster_time_constant = 0.2;   // s, first-order lag of the shaft speed n
  double thruster_rate_limit = 500.0;    // rad/s², |ṅ| ≤ this
  double fin_time_constant = 0.1;        // s, first-order lag of the fin deflection δ
  double fin_rate_limit = 0.5236;        // rad/s (30°/s), |δ̇| ≤ this
};

// What a fault leaves of each actuator at one instant (from FaultTimeline).
struct ActuatorCondition {
  // Thrusters: b_n = −(1 − f) T_n|n| in eq. 3, so T = f T_n|n| n|n|. Fins: the servo moves the
  // fin only f of the way (torque loss), δ_eff = f δ in eq. 4. 1 = healthy, 0 = no effect.
  Eigen::VectorXd effectiveness;
  // b_δ of eq. 4 (fins, rad) or an additive thrust bias (thrusters, N); 0 when healthy.
  Eigen::VectorXd bias;
};

class ActuatorBank {
 public:
  // The vehicle must allocate the axes [X Y Z M N] (the plant's ν); *error says why not.
  static bool Create(const Vehicle& vehicle, const ActuatorDynamics& dynamics, ActuatorBank* out,
                     std::string* error);

  int size() const { return static_cast<int>(vehicle_.actuators.size()); }
  const Vehicle& vehicle() const { return vehicle_; }
  const ActuatorDynamics& dynamics() const { return dynamics_; }

  // Setpoint of each actuator's state (n in rad/s, δ in rad) for commands u (N, rad), with the
  // command saturated to the vehicle's bounds first (eq. 38).
  Eigen::VectorXd Setpoints(const Eigen::VectorXd& commands) const;
  // State that produces the commands exactly in steady state (Setpoints without saturation).
  Eigen::VectorXd SteadyState(const Eigen::VectorXd& commands) const { return Setpoints(commands); }
  // The allocator's rate limit ρ_j (command units per second, Problem::rate_limit) for one cycle
  // of `period` s from `previous_commands`: a fin's deflection rate (rad/s); for a thruster the
  // thrust change T = T_n|n| n|n| (eq. 3) allows in the slower direction when the shaft speed
  // changes by a = ṅ_max·period, i.e. T_n|n|·a(2n₀ − a)/period towards zero from n₀ ≥ a, and
  // T_n|n|(n₀² + (a − n₀)²)/period through zero — symmetric, so never more than the plant can do.
  Eigen::VectorXd CommandRateLimits(const Eigen::VectorXd& previous_commands, double period) const;
  // d(state)/dt: rate-limited first-order lag towards the setpoint.
  Eigen::VectorXd Derivative(const Eigen::VectorXd& state, const Eigen::VectorXd& setpoints) const;
  // Each actuator's output in command units (thrust N, effective deflection rad) under faults.
  Eigen::VectorXd Outputs(const Eigen::VectorXd& state, const ActuatorCondition& condition) const;
  // Generalized force [X Y Z M N] the actuators exert at water-relative surge speed `speed`.
  Wrench5 Wrench(const Eigen::VectorXd& state, const ActuatorCondition& condition, double speed) const;
  // The plant's true effectiveness B·diag(f) at `speed` (the allocation model's B when healthy).
  Eigen::MatrixXd TrueEffectiveness(const ActuatorCondition& condition, double speed) const;
  ActuatorCondition Healthy() const;

 private:
  Vehicle vehicle_;
  ActuatorDynamics dynamics_;
};

}  // namespace ftalloc::reference
