#include "ftalloc/reference/vehicle_json.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "ftalloc/reference/json_reader.h"

namespace ftalloc::reference {
namespace {

using nlohmann::json;

bool Require(const json& value, const std::string& key, const std::string& path, std::string* error) {
  if (value.contains(key)) return true;
  *error = path + "." + key + ": missing";
  return false;
}

bool ReadVector3(const json& value, const std::string& path, Eigen::Vector3d* out, std::string* error) {
  Eigen::VectorXd v;
  if (!ReadVector(value, path, &v, error)) return false;
  if (v.size() != 3) {
    *error = path + ": expected 3 numbers [x, y, z], got " + std::to_string(v.size());
    return false;
  }
  *out = v;
  return true;
}

bool ParseActuator(const json& value, const std::string& path, Actuator* out, std::string* error) {
  if (!value.is_object()) {
    *error = path + ": expected an actuator object";
    return false;
  }
  for (const char* key : {"name", "type", "position", "direction", "lower", "upper"}) {
    if (!Require(value, key, path, error)) return false;
  }
  Actuator a;
  std::string type;
  if (!ReadString(value["name"], path + ".name", &a.name, error) ||
      !ReadString(value["type"], path + ".type", &type, error) ||
      !ReadVector3(value["position"], path + ".position", &a.position, error) ||
      !ReadVector3(value["direction"], path + ".direction", &a.direction, error) ||
      !ReadNumber(value["lower"], path + ".lower", &a.lower, error) ||
      !ReadNumber(value["upper"], path + ".upper", &a.upper, error)) {
    return false;
  }
  if (type == "thruster") {
    a.type = ActuatorType::kThruster;
    a.unit = "N";
  } else if (type == "fin") {
    a.type = ActuatorType::kFin;
    a.unit = "rad";
    if (!Require(value, "lift_coefficient", path, error) ||
        !ReadNumber(value["lift_coefficient"], path + ".lift_coefficient", &a.lift_coefficient, error)) {
      return false;
    }
  } else {
    *error = path + ".type: \"" + type + "\" is not thruster or fin";
    return false;
  }
  const double length = a.direction.norm();
  if (!(length > 0.0) || !std::isfinite(length)) {
    *error = path + ".direction: must be a non-zero finite vector";
    return false;
  }
  a.direction /= length;  // files give directions to a few digits; B uses the unit vector
  if (!(a.lower <= a.upper)) {
    *error = path + ": lower > upper";
    return false;
  }
  *out = a;
  return true;
}

bool ParseFaultCase(const json& value, const std::string& path, const Vehicle& vehicle, FaultCase* out,
                    std::string* error) {
  if (!value.is_object() || !Require(value, "name", path, error) || !Require(value, "health", path, error)) {
    if (error->empty()) *error = path + ": expected {\"name\", \"health\": {actuator: {...}}}";
    return false;
  }
  FaultCase fault;
  if (!ReadString(value["name"], path + ".name", &fault.name, error)) return false;
  fault.health.assign(vehicle.actuators.size(), ActuatorHealth{});
  const json& health = value["health"];
  if (!health.is_object()) {
    *error = path + ".health: expected an object keyed by actuator name";
    return false;
  }
  for (const auto& [actuator, entry] : health.items()) {
    const std::string entry_path = path + ".health." + actuator;
    const int index = vehicle.ActuatorIndex(actuator);
    if (index < 0) {
      *error = entry_path + ": no actuator of that name";
      return false;
    }
    ActuatorHealth& h = fault.health[static_cast<std::size_t>(index)];
    for (const auto& [key, field] : entry.items()) {
      const std::string field_path = entry_path + "." + key;
      double number = 0.0;
      if (!ReadNumber(field, field_path, &number, error)) return false;
      if (key == "effectiveness") {
        h.effectiveness = number;
      } else if (key == "range") {
        h.range = number;
      } else if (key == "stuck") {
        h.stuck = number;
      } else {
        *error = field_path + ": unknown field (expected effectiveness, range, stuck)";
        return false;
      }
    }
  }
  *out = std::move(fault);
  return true;
}

}  // namespace

bool ParseVehicle(const json& value, const std::string& path, Vehicle* out, std::string* error) {
  error->clear();
  if (!value.is_object()) {
    *error = path + ": expected a vehicle object";
    return false;
  }
  for (const char* key : {"name", "sources", "axes", "actuators"}) {
    if (!Require(value, key, path, error)) return false;
  }
  Vehicle v;
  if (!ReadString(value["name"], path + ".name", &v.name, error)) return false;
  if (value.contains("description") &&
      !ReadString(value["description"], path + ".description", &v.description, error)) {
    return false;
  }
  if (!value["sources"].is_array() || value["sources"].empty()) {
    *error = path + ".sources: expected a non-empty array of citations";
    return false;
  }
  for (std::size_t i = 0; i < value["sources"].size(); ++i) {
    std::string source;
    if (!ReadString(value["sources"][i], path + ".sources[" + std::to_string(i) + "]", &source, error))
      return false;
    v.sources.push_back(source);
  }
  if (!value["axes"].is_array() || value["axes"].empty()) {
    *error = path + ".axes: expected a non-empty array of X, Y, Z, K, M, N";
    return false;
  }
  for (std::size_t i = 0; i < value["axes"].size(); ++i) {
    std::string name;
    const std::string axis_path = path + ".axes[" + std::to_string(i) + "]";
    if (!ReadString(value["axes"][i], axis_path, &name, error)) return false;
    const auto axis = ParseAxis(name);
    if (!axis) {
      *error = axis_path + ": \"" + name + "\" is not one of X, Y, Z, K, M, N";
      return false;
    }
    if (std::find(v.axes.begin(), v.axes.end(), *axis) != v.axes.end()) {
      *error = axis_path + ": \"" + name + "\" given twice (each axis is one row of B)";
      return false;
    }
    v.axes.push_back(*axis);
  }
  if (value.contains("nominal_speed") &&
      !ReadNumber(value["nominal_speed"], path + ".nominal_speed", &v.nominal_speed, error)) {
    return false;
  }
  if (!value["actuators"].is_array() || value["actuators"].empty()) {
    *error = path + ".actuators: expected a non-empty array";
    return false;
  }
  for (std::size_t i = 0; i < value["actuators"].size(); ++i) {
    Actuator a;
    if (!ParseActuator(value["actuators"][i], path + ".actuators[" + std::to_string(i) + "]", &a, error))
      return false;
    if (v.ActuatorIndex(a.name) >= 0) {
      *error = path + ".actuators[" + std::to_string(i) + "].name: \"" + a.name + "\" used twice";
      return false;
    }
    v.actuators.push_back(a);
  }
  if (value.contains("fault_cases")) {
    if (!value["fault_cases"].is_array()) {
      *error = path + ".fault_cases: expected an array";
      return false;
    }
    for (std::size_t i = 0; i < value["fault_cases"].size(); ++i) {
      FaultCase fault;
      if (!ParseFaultCase(value["fault_cases"][i], path + ".fault_cases[" + std::to_string(i) + "]", v,
                          &fault, error))
        return false;
      const auto same_name = [&](const FaultCase& f) { return f.name == fault.name; };
      if (std::any_of(v.fault_cases.begin(), v.fault_cases.end(), same_name)) {
        *error = path + ".fault_cases[" + std::to_string(i) + "].name: \"" + fault.name + "\" used twice";
        return false;
      }
      v.fault_cases.push_back(std::move(fault));
    }
  }
  if (value.contains("published_effectiveness")) {
    const json& published = value["published_effectiveness"];
    Eigen::MatrixXd rows;
    if (!Require(published, "rows", path + ".published_effectiveness", error) ||
        !ReadMatrix(published["rows"], path + ".published_effectiveness.rows", &rows, error)) {
      return false;
    }
    if (rows.rows() != v.axis_count() || rows.cols() != v.actuator_count()) {
      *error = path + ".published_effectiveness.rows: must be axes × actuators";
      return false;
    }
    v.published_effectiveness = rows;
  }
  *out = std::move(v);
  return true;
}

bool LoadVehicle(const std::string& file, Vehicle* out, std::string* error) {
  json value;
  if (!LoadJsonFile(file, &value, error)) return false;
  return ParseVehicle(value, file, out, error);
}

bool LoadVehicles(const std::string& directory, std::vector<Vehicle>* out, std::string* error) {
  std::vector<std::filesystem::path> files;
  std::error_code code;
  for (const auto& entry : std::filesystem::directory_iterator(directory, code)) {
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  }
  if (code) {
    *error = directory + ": cannot list (" + code.message() + ")";
    return false;
  }
  if (files.empty()) {
    *error = directory + ": no vehicle files (*.json)";
    return false;
  }
  std::sort(files.begin(), files.end());
  out->clear();
  for (const auto& file : files) {
    Vehicle v;
    if (!LoadVehicle(file.string(), &v, error)) return false;
    out->push_back(std::move(v));
  }
  return true;
}

}  // namespace ftalloc::reference
