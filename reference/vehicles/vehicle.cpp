#include "ftalloc/reference/vehicle.h"

#include <Eigen/Geometry>

namespace ftalloc::reference {

const char* AxisName(Axis axis) {
  static const char* const kNames[] = {"X", "Y", "Z", "K", "M", "N"};
  return kNames[static_cast<int>(axis)];
}

std::optional<Axis> ParseAxis(const std::string& name) {
  for (int i = 0; i < 6; ++i) {
    if (name == AxisName(static_cast<Axis>(i))) return static_cast<Axis>(i);
  }
  return std::nullopt;
}

namespace {

// The wrench [X Y Z K M N] of one unit of command at forward speed `speed`.
Eigen::Matrix<double, 6, 1> UnitWrench(const Actuator& a, double speed) {
  if (a.type == ActuatorType::kFixedColumn) return a.column;
  Eigen::Matrix<double, 6, 1> wrench;
  if (a.type == ActuatorType::kRotor) {
    const double ct = a.thrust_coefficient;
    // PX4's rotor column: thrust CT·axis, moment CT·(r × axis) − CT·KM·axis (reaction torque).
    wrench << ct * a.direction, ct * a.position.cross(a.direction) - ct * a.moment_coefficient * a.direction;
    return wrench;
  }
  // Force per unit command, N/N (thruster) or N/rad (fin: lift ∝ speed², Prestero's Y_uuδ).
  const Eigen::Vector3d force =
      a.type == ActuatorType::kFin ? Eigen::Vector3d(a.lift_coefficient * speed * speed * a.direction)
                                   : a.direction;
  wrench << force, a.position.cross(force);  // [f; r × f]
  return wrench;
}

}  // namespace

Eigen::MatrixXd Vehicle::Effectiveness(double speed) const {
  Eigen::MatrixXd B(axis_count(), actuator_count());
  for (int j = 0; j < actuator_count(); ++j) {
    const Actuator& a = actuators[static_cast<std::size_t>(j)];
    const Eigen::Matrix<double, 6, 1> wrench = UnitWrench(a, speed);
    for (int i = 0; i < axis_count(); ++i) {
      B(i, j) = wrench[static_cast<int>(axes[static_cast<std::size_t>(i)])];
    }
  }
  return B;
}

Eigen::VectorXd Vehicle::Lower() const {
  Eigen::VectorXd v(actuator_count());
  for (int j = 0; j < actuator_count(); ++j) v[j] = actuators[static_cast<std::size_t>(j)].lower;
  return v;
}

Eigen::VectorXd Vehicle::Upper() const {
  Eigen::VectorXd v(actuator_count());
  for (int j = 0; j < actuator_count(); ++j) v[j] = actuators[static_cast<std::size_t>(j)].upper;
  return v;
}

int Vehicle::ActuatorIndex(const std::string& actuator_name) const {
  for (int j = 0; j < actuator_count(); ++j) {
    if (actuators[static_cast<std::size_t>(j)].name == actuator_name) return j;
  }
  return -1;
}

}  // namespace ftalloc::reference
