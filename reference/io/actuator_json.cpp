#include "actuator_json.h"

#include <cmath>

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

// Fx and Fy as two thrusters at the same point; the disc |F| ≤ F_max becomes a box: the
// inscribed square |Fx|, |Fy| ≤ F_max/√2 (never beyond the disc) or the circumscribed one.
bool ParseAzimuthThruster(const json& value, const std::string& path, const std::string& name,
                          std::vector<Actuator>* out, std::string* error) {
  Eigen::Vector3d position;
  double max_thrust = 0.0;
  std::string approximation = "inscribed_square";
  if (!ReadVector3(value["position"], JsonPath(path, "position"), &position, error) ||
      !ReadPositive(value["max_thrust"], JsonPath(path, "max_thrust"), &max_thrust, error) ||
      (value.contains("approximation") &&
       !ReadString(value["approximation"], JsonPath(path, "approximation"), &approximation, error))) {
    return false;
  }
  double half_side = 0.0;
  if (approximation == "inscribed_square") {
    half_side = max_thrust / std::sqrt(2.0);
  } else if (approximation == "circumscribed_box") {
    half_side = max_thrust;
  } else {
    *error = JsonPath(path, "approximation") + ": \"" + approximation +
             "\" is not inscribed_square or circumscribed_box";
    return false;
  }
  for (int component = 0; component < 2; ++component) {
    Actuator a;
    a.name = name + (component == 0 ? ".Fx" : ".Fy");
    a.type = ActuatorType::kThruster;
    a.unit = "N";
    a.position = position;
    a.direction = component == 0 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    a.lower = -half_side;
    a.upper = half_side;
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
