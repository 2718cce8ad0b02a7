// A vehicle as geometry plus limits; its effectiveness matrix B is computed from the actuators'
// geometry, or given column by column (a raw matrix, a control surface's torque per deflection).
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ftalloc/health.h"

namespace ftalloc::reference {

// Rows of the body-frame generalized force [X Y Z K M N]: forces in N along x, y, z and
// moments in N·m about x (roll), y (pitch), z (yaw), all about the vehicle's reference point.
enum class Axis { kX = 0, kY, kZ, kK, kM, kN };
const char* AxisName(Axis axis);  // "X", "Y", ...
std::optional<Axis> ParseAxis(const std::string& name);

enum class ActuatorType {
  kThruster,  // command u = thrust in N along `direction`
  kFin,       // command u = deflection in rad; force = lift_coefficient · speed² · u along `direction`
  // PX4's CA_ROTORn_*: u = normalized thrust; force CT·u along `direction` (the rotor axis),
  // moment CT·(r × axis) − CT·KM·axis per unit u (KM > 0: counter-clockwise rotor).
  kRotor,
  kFixedColumn,  // u = any command; `column` is its wrench [X Y Z K M N] per unit u, at every speed
};

struct Actuator {
  std::string name;
  ActuatorType type = ActuatorType::kThruster;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();   // m, body frame, from the reference point
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX(); // unit: force direction per positive u
  // Fins only: N/((m/s)²·rad). For a fin pair sharing one coefficient in Prestero's tables
  // (e.g. Y_uuδr), each fin carries half of it.
  double lift_coefficient = 1.0;
  double thrust_coefficient = 0.0;  // rotors only: CT, N per unit command
  double moment_coefficient = 0.0;  // rotors only: KM, m (reaction torque / thrust)
  Eigen::Matrix<double, 6, 1> column = Eigen::Matrix<double, 6, 1>::Zero();  // kFixedColumn only
  double lower = 0.0, upper = 0.0;  // command bounds (N or rad)
  const char* unit = "N";           // "N", "rad", or "1" (normalized commands)
  // The physical actuator this column is one command of (an azimuth thruster's name on each of
  // its commands: they fail together); empty: the column is an actuator of its own.
  std::string physical_actuator;
};

struct FaultCase {
  std::string name;
  std::vector<ActuatorHealth> health;  // one per actuator
};

struct Vehicle {
  std::string name;
  std::string description;
  std::vector<std::string> sources;
  std::vector<Axis> axes;            // the rows of the wrench allocated, in order
  // One priority level per axis, lower met first (the prioritized allocators'); empty: none given.
  std::vector<int> axis_priority;
  std::vector<Actuator> actuators;   // the columns of B, in order
  double nominal_speed = 0.0;        // m/s, the forward speed at which fin columns are evaluated
  std::vector<FaultCase> fault_cases;
  // A matrix published for the vehicle (rows = axes), kept to check the geometry against.
  std::optional<Eigen::MatrixXd> published_effectiveness;

  int axis_count() const { return static_cast<int>(axes.size()); }
  int actuator_count() const { return static_cast<int>(actuators.size()); }
  // m×n: column j = the selected rows of actuator j's wrench per unit command: [f; r × f] with
  // f = direction (thruster) or lift_coefficient · speed² · direction (fin: grows with speed²);
  // a rotor's and a fixed column's as in ActuatorType.
  Eigen::MatrixXd Effectiveness(double speed) const;
  Eigen::MatrixXd Effectiveness() const { return Effectiveness(nominal_speed); }
  Eigen::VectorXd Lower() const;
  Eigen::VectorXd Upper() const;
  // Index of the actuator with that name, or -1.
  int ActuatorIndex(const std::string& actuator_name) const;
};

}  // namespace ftalloc::reference
