#include "actuator_json.h"

#include <cmath>
#include <cstdio>

#include "ftalloc/reference/json_reader.h"
#include "ftalloc/reference/vehicle_format.h"

namespace ftalloc::reference {
namespace {

using nlohmann::json;

bool ReadVector3(const json& value, const std::string& path, Eigen::Vector3d* out, std::string* error) {
  Eigen::VectorXd v;
  if (!ReadVector(value, path, &v, error)) return false;
  if (v.size() != 3) {
    *error = path + ": expected 3 numbers [x, y, z], got " + std::to_string(v.size());
    return false;
  }
  if (!v.allFinite()) {
    *error = path + ": every entry must be finite";
    return false;
  }
  *out = v;
  return true;
}

// A non-zero direction, scaled to unit length: files give directions to a few digits.
bool ReadDirection(const json& value, const std::string& path, Eigen::Vector3d* out, std::string* error) {
  if (!ReadVector3(value, path, out, error)) return false;
  const double length = out->norm();
  if (!(length > 0.0) || !std::isfinite(length)) {
    *error = path + ": must be a non-zero finite vector";
    return false;
  }
  *out /= length;
  return true;
}

bool ReadBounds(const json& value, const std::string& path, Actuator* a, std::string* error) {
  if (!ReadFiniteNumber(value["lower"], JsonPath(path, "lower"), &a->lower, error) ||
      !ReadFiniteNumber(value["upper"], JsonPath(path, "upper"), &a->upper, error)) {
    return false;
  }
  if (!(a->lower <= a->upper)) {
    *error = JsonPath(path, "lower") + ": lower > upper (" + std::to_string(a->lower) + " > " +
             std::to_string(a->upper) + ")";
    return false;
  }
  return true;
}

bool ReadPositive(const json& value, const std::string& path, double* out, std::string* error) {
  if (!ReadFiniteNumber(value, path, out, error)) return false;
  if (!(*out > 0.0)) {
    *error = path + ": must be > 0";
    return false;
  }
  return true;
}

bool ParseThrusterOrFin(const json& value, const std::string& path, bool fin, Actuator* a, std::string* error) {
  a->type = fin ? ActuatorType::kFin : ActuatorType::kThruster;
  a->unit = fin ? "rad" : "N";
  if (!ReadVector3(value["position"], JsonPath(path, "position"), &a->position, error) ||
      !ReadDirection(value["direction"], JsonPath(path, "direction"), &a->direction, error) ||
      !ReadBounds(value, path, a, error)) {
    return false;
  }
  return !fin ||
         ReadFiniteNumber(value["lift_coefficient"], JsonPath(path, "lift_coefficient"), &a->lift_coefficient, error);
}

bool ParseRotor(const json& value, const std::string& path, Actuator* a, std::string* error) {
  a->type = ActuatorType::kRotor;
  a->unit = "1";
  if (!ReadVector3(value["position"], JsonPath(path, "position"), &a->position, error) ||
      !ReadDirection(value["axis"], JsonPath(path, "axis"), &a->direction, error) ||
      !ReadPositive(value["thrust_coefficient"], JsonPath(path, "thrust_coefficient"), &a->thrust_coefficient,
                    error) ||
      !ReadFiniteNumber(value["moment_coefficient"], JsonPath(path, "moment_coefficient"), &a->moment_coefficient,
                        error) ||
      !ReadBounds(value, path, a, error)) {
    return false;
  }
  if (!(a->lower >= 0.0)) {
    *error = JsonPath(path, "lower") + ": a rotor only pushes along its axis: lower must be >= 0";
    return false;
  }
  return true;
}

// PX4's CA_SV_CSn_TRQ_R/P/Y: torque [K M N] per unit deflection; optional force [X Y Z].
bool ParseControlSurface(const json& value, const std::string& path, Actuator* a, std::string* error) {
  a->type = ActuatorType::kFixedColumn;
  a->unit = "1";
  Eigen::Vector3d torque, force = Eigen::Vector3d::Zero();
  if (!ReadVector3(value["torque"], JsonPath(path, "torque"), &torque, error) ||
      (value.contains("force") && !ReadVector3(value["force"], JsonPath(path, "force"), &force, error)) ||
      !ReadBounds(value, path, a, error)) {
    return false;
  }
  a->column << force, torque;
  return true;
}

// The azimuth's commands: fixed-direction thrusters at `position` with bounds ±half_side.
// inscribed_square / circumscribed_box: Fx and Fy ("<name>.Fx", "<name>.Fy"), half_side F/√2
// or F. inscribed_polygon with `sides` = 2p: p commands "<name>.F<θ>" along θ_k = k·180°/p, each
// ±F·sin(π/2p); their sum spans the regular 2p-gon inscribed in the disc |F| ≤ max_thrust.
struct AzimuthCommands {
  std::vector<double> angles_deg;
  bool named_xy = true;
  double half_side = 0.0;
};

bool ReadAzimuthApproximation(const json& value, const std::string& path, double max_thrust, AzimuthCommands* out,
                              std::string* error) {
  std::string approximation = "inscribed_square";
  if (value.contains("approximation") &&
      !ReadString(value["approximation"], JsonPath(path, "approximation"), &approximation, error)) {
    return false;
  }
  if (approximation != "inscribed_polygon" && value.contains("sides")) {
    *error = JsonPath(path, "sides") + ": only with \"approximation\": \"inscribed_polygon\"";
    return false;
  }
  if (approximation == "inscribed_square" || approximation == "circumscribed_box") {
    out->angles_deg = {0.0, 90.0};
    out->half_side = approximation == "inscribed_square" ? max_thrust / std::sqrt(2.0) : max_thrust;
    return true;
  }
  if (approximation != "inscribed_polygon") {
    *error = JsonPath(path, "approximation") + ": \"" + approximation +
             "\" is not inscribed_square, inscribed_polygon or circumscribed_box";
    return false;
  }
  double sides = 8.0;
  if (value.contains("sides") && !ReadFiniteNumber(value["sides"], JsonPath(path, "sides"), &sides, error)) return false;
  if (sides != std::floor(sides) || sides < 4 || sides > 36 || static_cast<int>(sides) % 2 != 0) {
    *error = JsonPath(path, "sides") + ": must be an even whole number from 4 to 36";
    return false;
  }
  const int commands = static_cast<int>(sides) / 2;
  for (int k = 0; k < commands; ++k) out->angles_deg.push_back(180.0 * k / commands);
  out->named_xy = false;
  out->half_side = max_thrust * std::sin(M_PI / sides);
  return true;
}

std::string AzimuthCommandName(const std::string& name, const AzimuthCommands& commands, std::size_t k) {
  if (commands.named_xy) return name + (k == 0 ? ".Fx" : ".Fy");
  char angle[32];
  std::snprintf(angle, sizeof angle, ".F%g", commands.angles_deg[k]);
  return name + angle;
}

bool ParseAzimuthThruster(const json& value, const std::string& path, const std::string& name,
                          std::vector<Actuator>* out, std::string* error) {
  Eigen::Vector3d position;
  double max_thrust = 0.0;
  AzimuthCommands commands;
  if (!ReadVector3(value["position"], JsonPath(path, "position"), &position, error) ||
      !ReadPositive(value["max_thrust"], JsonPath(path, "max_thrust"), &max_thrust, error) ||
      !ReadAzimuthApproximation(value, path, max_thrust, &commands, error)) {
    return false;
  }
  for (std::size_t k = 0; k < commands.angles_deg.size(); ++k) {
    const double angle = commands.angles_deg[k] * M_PI / 180.0;
    Actuator a;
    a.name = AzimuthCommandName(name, commands, k);
    a.physical_actuator = name;
    a.type = ActuatorType::kThruster;
    a.unit = "N";
    a.position = position;
    // Exact axis directions at 0° and 90°, so the square's columns are e_x and e_y.
    a.direction = k == 0 ? Eigen::Vector3d::UnitX()
                  : commands.angles_deg[k] == 90.0 ? Eigen::Vector3d::UnitY()
                                                   : Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
    a.lower = -commands.half_side;
    a.upper = commands.half_side;
    out->push_back(a);
  }
  return true;
}

}  // namespace

bool ReadFiniteNumber(const json& value, const std::string& path, double* out, std::string* error) {
  if (!ReadNumber(value, path, out, error)) return false;
  if (!std::isfinite(*out)) {
    *error = path + ": must be a finite number";
    return false;
  }
  return true;
}

bool ParseActuatorEntry(const json& value, const std::string& path, std::vector<Actuator>* out,
                        std::string* error) {
  if (!value.is_object()) {
    *error = path + ": expected an actuator object, got " + std::string(value.type_name());
    return false;
  }
  std::string type;
  if (!value.contains("type")) {
    *error = JsonPath(path, "type") + ": missing (thruster, fin, rotor, control_surface or azimuth_thruster)";
    return false;
  }
  if (!ReadString(value["type"], JsonPath(path, "type"), &type, error)) return false;
  if (type != "thruster" && type != "fin" && type != "rotor" && type != "control_surface" &&
      type != "azimuth_thruster") {
    *error = JsonPath(path, "type") + ": \"" + type +
             "\" is not thruster, fin, rotor, control_surface or azimuth_thruster";
    return false;
  }
  if (!CheckKeys(value, VehicleFormatObject(type), path, error)) return false;
  Actuator a;
  if (!ReadString(value["name"], JsonPath(path, "name"), &a.name, error)) return false;
  if (a.name.empty()) {
    *error = JsonPath(path, "name") + ": must not be empty";
    return false;
  }
  if (type == "azimuth_thruster") return ParseAzimuthThruster(value, path, a.name, out, error);
  const bool parsed = type == "rotor"             ? ParseRotor(value, path, &a, error)
                      : type == "control_surface" ? ParseControlSurface(value, path, &a, error)
                                                  : ParseThrusterOrFin(value, path, type == "fin", &a, error);
  if (!parsed) return false;
  out->push_back(a);
  return true;
}

}  // namespace ftalloc::reference
