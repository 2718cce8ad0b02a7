#include "ftalloc/reference/vehicle_json.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "actuator_json.h"
#include "ftalloc/reference/axis_priorities.h"
#include "ftalloc/reference/json_reader.h"
#include "ftalloc/reference/vehicle_format.h"

namespace ftalloc::reference {
namespace {

using nlohmann::json;

std::string Index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

bool ReadStrings(const json& value, const std::string& path, bool non_empty, std::vector<std::string>* out,
                 std::string* error) {
  if (!value.is_array() || (non_empty && value.empty())) {
    *error = path + ": expected " + (non_empty ? "a non-empty" : "an") + " array of strings, got " +
             (value.is_array() ? "an empty array" : std::string(value.type_name()));
    return false;
  }
  out->clear();
  for (std::size_t i = 0; i < value.size(); ++i) {
    std::string text;
    if (!ReadString(value[i], Index(path, i), &text, error)) return false;
    out->push_back(text);
  }
  return true;
}

bool ParseAxes(const json& value, Vehicle* v, std::string* error) {
  std::vector<std::string> names;
  if (!ReadStrings(value, "axes", true, &names, error)) return false;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto axis = ParseAxis(names[i]);
    if (!axis) {
      *error = Index("axes", i) + ": \"" + names[i] + "\" is not one of X, Y, Z, K, M, N";
      return false;
    }
    if (std::find(v->axes.begin(), v->axes.end(), *axis) != v->axes.end()) {
      *error = Index("axes", i) + ": \"" + names[i] + "\" given twice (each axis is one row of B)";
      return false;
    }
    v->axes.push_back(*axis);
  }
  return true;
}

bool ParsePriorities(const json& value, Vehicle* v, std::string* error) {
  std::vector<std::string> names;
  for (const Axis axis : v->axes) names.push_back(AxisName(axis));
  return ParseAxisPriorities(value, "priorities", VehiclePriorityRows(names), &v->axis_priority, error);
}

bool ParseActuatorList(const json& value, Vehicle* v, std::string* error) {
  if (!value.is_array() || value.empty()) {
    *error = std::string("actuators: expected a non-empty array of actuators, got ") +
             (value.is_array() ? "an empty array" : value.type_name());
    return false;
  }
  for (std::size_t i = 0; i < value.size(); ++i) {
    const int first = v->actuator_count();
    if (!ParseActuatorEntry(value[i], Index("actuators", i), &v->actuators, error)) return false;
    for (int j = first; j < v->actuator_count(); ++j) {
      const std::string& name = v->actuators[static_cast<std::size_t>(j)].name;
      if (v->ActuatorIndex(name) != j) {
        *error = Index("actuators", i) + ".name: \"" + name + "\" used twice";
        return false;
      }
    }
  }
  return true;
}

bool ReadBoundVector(const json& value, const std::string& key, Eigen::Index n, Eigen::VectorXd* out,
                     std::string* error) {
  if (!ReadVector(value, key, out, error)) return false;
  if (out->size() != n) {
    *error = key + ": expected " + std::to_string(n) + " numbers (one per column of B), got " +
             std::to_string(out->size());
    return false;
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    if (!std::isfinite((*out)[j])) {
      *error = Index(key, static_cast<std::size_t>(j)) + ": must be a finite number";
      return false;
    }
  }
  return true;
}

// "B": rows = axes, one column per actuator, with "lower", "upper" and optional "actuator_names".
bool ParseRawMatrix(const json& value, Vehicle* v, std::string* error) {
  for (const char* key : {"lower", "upper"}) {
    if (!value.contains(key)) {
      *error = std::string(key) + ": missing (required with B)";
      return false;
    }
  }
  Eigen::MatrixXd B;
  if (!ReadMatrix(value["B"], "B", &B, error)) return false;
  if (B.rows() != v->axis_count()) {
    *error = "B: has " + std::to_string(B.rows()) + " rows, axes has " + std::to_string(v->axis_count());
    return false;
  }
  if (B.cols() == 0) {
    *error = "B: expected rows with at least one column (one per actuator)";
    return false;
  }
  if (!B.allFinite()) {
    *error = "B: every entry must be finite";
    return false;
  }
  Eigen::VectorXd lower, upper;
  if (!ReadBoundVector(value["lower"], "lower", B.cols(), &lower, error) ||
      !ReadBoundVector(value["upper"], "upper", B.cols(), &upper, error)) {
    return false;
  }
  std::vector<std::string> names;
  if (value.contains("actuator_names")) {
    if (!ReadStrings(value["actuator_names"], "actuator_names", true, &names, error)) return false;
    if (static_cast<Eigen::Index>(names.size()) != B.cols()) {
      *error = "actuator_names: expected " + std::to_string(B.cols()) + " names (one per column of B), got " +
               std::to_string(names.size());
      return false;
    }
  }
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    Actuator a;
    a.name = names.empty() ? "u" + std::to_string(j + 1) : names[static_cast<std::size_t>(j)];
    a.type = ActuatorType::kFixedColumn;
    a.unit = "1";
    for (int i = 0; i < v->axis_count(); ++i) a.column[static_cast<int>(v->axes[static_cast<std::size_t>(i)])] = B(i, j);
    a.lower = lower[j];
    a.upper = upper[j];
    if (!(a.lower <= a.upper)) {
      *error = Index("lower", static_cast<std::size_t>(j)) + ": lower > upper (" + std::to_string(a.lower) +
               " > " + std::to_string(a.upper) + ")";
      return false;
    }
    if (v->ActuatorIndex(a.name) >= 0) {
      *error = Index("actuator_names", static_cast<std::size_t>(j)) + ": \"" + a.name + "\" used twice";
      return false;
    }
    v->actuators.push_back(a);
  }
  return true;
}

bool ParseHealth(const json& value, const std::string& path, ActuatorHealth* h, std::string* error) {
  if (!value.is_object()) {
    *error = path + ": expected {\"effectiveness\", \"range\", \"stuck\"}, got " + std::string(value.type_name());
    return false;
  }
  if (!CheckKeys(value, VehicleFormatObject("health"), path, error)) return false;
  for (const auto& [key, field] : value.items()) {
    const std::string field_path = JsonPath(path, key);
    double number = 0.0;
    if (!ReadFiniteNumber(field, field_path, &number, error)) return false;
    if (key == "stuck") {
      h->stuck = number;
      continue;
    }
    // f ∈ [0, 1] (eq. 31); the usable fraction of the range 1 − s ∈ (0, 1] (eq. 33).
    const bool effectiveness = key == "effectiveness";
    if (effectiveness ? !(number >= 0.0 && number <= 1.0) : !(number > 0.0 && number <= 1.0)) {
      *error = field_path + ": must be in " + (effectiveness ? "[0, 1]" : "(0, 1]");
      return false;
    }
    (effectiveness ? h->effectiveness : h->range) = number;
  }
  return true;
}

// The columns a health entry names: one command, or every command of an azimuth thruster.
std::vector<int> HealthColumns(const Vehicle& vehicle, const std::string& name) {
  if (const int index = vehicle.ActuatorIndex(name); index >= 0) return {index};
  std::vector<int> columns;
  for (int j = 0; j < vehicle.actuator_count(); ++j) {
    if (vehicle.actuators[static_cast<std::size_t>(j)].physical_actuator == name) columns.push_back(j);
  }
  return columns;
}

bool ParseFaultCase(const json& value, const std::string& path, const Vehicle& vehicle, FaultCase* out,
                    std::string* error) {
  if (!value.is_object()) {
    *error = path + ": expected {\"name\", \"health\": {actuator: {...}}}, got " + std::string(value.type_name());
    return false;
  }
  if (!CheckKeys(value, VehicleFormatObject("fault_case"), path, error)) return false;
  FaultCase fault;
  if (!ReadString(value["name"], JsonPath(path, "name"), &fault.name, error)) return false;
  fault.health.assign(vehicle.actuators.size(), ActuatorHealth{});
  const json& health = value["health"];
  if (!health.is_object()) {
    *error = JsonPath(path, "health") + ": expected an object keyed by actuator name, got " +
             std::string(health.type_name());
    return false;
  }
  for (const auto& [actuator, entry] : health.items()) {
    const std::string entry_path = JsonPath(path, "health." + actuator);
    const std::vector<int> columns = HealthColumns(vehicle, actuator);
    if (columns.empty()) {
      *error = entry_path + ": no actuator of that name";
      return false;
    }
    for (int column : columns) {
      if (!ParseHealth(entry, entry_path, &fault.health[static_cast<std::size_t>(column)], error)) return false;
    }
  }
  *out = std::move(fault);
  return true;
}

bool ParseFaultCases(const json& value, Vehicle* v, std::string* error) {
  if (!value.is_array()) {
    *error = "fault_cases: expected an array, got " + std::string(value.type_name());
    return false;
  }
  for (std::size_t i = 0; i < value.size(); ++i) {
    FaultCase fault;
    if (!ParseFaultCase(value[i], Index("fault_cases", i), *v, &fault, error)) return false;
    const auto same_name = [&](const FaultCase& f) { return f.name == fault.name; };
    if (std::any_of(v->fault_cases.begin(), v->fault_cases.end(), same_name)) {
      *error = Index("fault_cases", i) + ".name: \"" + fault.name + "\" used twice";
      return false;
    }
    v->fault_cases.push_back(std::move(fault));
  }
  return true;
}

bool ParsePublishedEffectiveness(const json& value, Vehicle* v, std::string* error) {
  const std::string path = "published_effectiveness";
  if (!value.is_object()) {
    *error = path + ": expected {\"source\", \"rows\"}, got " + std::string(value.type_name());
    return false;
  }
  std::string source;
  Eigen::MatrixXd rows;
  if (!CheckKeys(value, VehicleFormatObject(path), path, error) ||
      (value.contains("source") && !ReadString(value["source"], path + ".source", &source, error)) ||
      !ReadMatrix(value["rows"], path + ".rows", &rows, error)) {
    return false;
  }
  if (rows.rows() != v->axis_count() || rows.cols() != v->actuator_count()) {
    *error = path + ".rows: must be axes × actuators (" + std::to_string(v->axis_count()) + " × " +
             std::to_string(v->actuator_count()) + "), got " + std::to_string(rows.rows()) + " × " +
             std::to_string(rows.cols());
    return false;
  }
  v->published_effectiveness = rows;
  return true;
}

bool ParseLabels(const json& value, Vehicle* v, std::string* error) {
  std::vector<std::string> notes;
  std::string schema;
  if (!ReadString(value["name"], "name", &v->name, error) ||
      (value.contains("$schema") && !ReadString(value["$schema"], "$schema", &schema, error)) ||
      (value.contains("description") && !ReadString(value["description"], "description", &v->description, error)) ||
      (value.contains("sources") && !ReadStrings(value["sources"], "sources", false, &v->sources, error)) ||
      (value.contains("notes") && !ReadStrings(value["notes"], "notes", false, &notes, error))) {
    return false;
  }
  if (v->name.empty()) {
    *error = "name: must not be empty";
    return false;
  }
  return true;
}

bool ParseFields(const json& value, Vehicle* v, std::string* error) {
  if (!value.is_object()) {
    *error = std::string("expected a vehicle object, got ") + value.type_name();
    return false;
  }
  if (!CheckKeys(value, VehicleFormatObject("vehicle"), "", error) || !ParseLabels(value, v, error) ||
      !ParseAxes(value["axes"], v, error) ||
      (value.contains("priorities") && !ParsePriorities(value["priorities"], v, error))) {
    return false;
  }
  if (value.contains("nominal_speed")) {
    if (!ReadFiniteNumber(value["nominal_speed"], "nominal_speed", &v->nominal_speed, error)) return false;
    if (!(v->nominal_speed >= 0.0)) {
      *error = "nominal_speed: must be >= 0 (m/s)";
      return false;
    }
  }
  const bool raw = value.contains("B");
  if (raw == value.contains("actuators")) {
    *error = raw ? "B: give either actuators or B, not both" : "actuators: missing (or give a raw matrix B)";
    return false;
  }
  for (const char* key : {"lower", "upper", "actuator_names"}) {
    if (!raw && value.contains(key)) {
      *error = std::string(key) + ": only with a raw matrix B (an actuator carries its own)";
      return false;
    }
  }
  if (!(raw ? ParseRawMatrix(value, v, error) : ParseActuatorList(value["actuators"], v, error))) return false;
  return (!value.contains("fault_cases") || ParseFaultCases(value["fault_cases"], v, error)) &&
         (!value.contains("published_effectiveness") ||
          ParsePublishedEffectiveness(value["published_effectiveness"], v, error));
}

// An axis whose row of B is zero, an actuator whose column is zero: legal, but rarely meant.
void WarnAboutZeroRowsAndColumns(const Vehicle& v, const std::string& source, std::vector<std::string>* warnings) {
  const Eigen::MatrixXd B = v.Effectiveness();
  std::ostringstream speed;
  speed << v.nominal_speed;
  const std::string at = " (B at nominal_speed " + speed.str() + " m/s)";
  for (int i = 0; i < v.axis_count(); ++i) {
    if (B.row(i).isZero(0.0)) {
      warnings->push_back(source + ": " + Index("axes", static_cast<std::size_t>(i)) + ": no actuator reaches axis " +
                          AxisName(v.axes[static_cast<std::size_t>(i)]) + at);
    }
  }
  for (int j = 0; j < v.actuator_count(); ++j) {
    if (B.col(j).isZero(0.0)) {
      warnings->push_back(source + ": actuator \"" + v.actuators[static_cast<std::size_t>(j)].name +
                          "\": its column of B is zero, it moves no axis" + at);
    }
  }
}

// A ".csv" file, or one whose first line has commas and no JSON brace.
bool LooksLikeCsv(const std::string& file) {
  if (std::filesystem::path(file).extension() == ".csv") return true;
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line)) return false;
  return line.find(',') != std::string::npos && line.find_first_of("{[") == std::string::npos;
}

}  // namespace

bool ParseVehicle(const json& value, const std::string& source, Vehicle* out, std::string* error,
                  std::vector<std::string>* warnings) {
  error->clear();
  Vehicle v;
  if (!ParseFields(value, &v, error)) {
    *error = source + ": " + *error;
    return false;
  }
  if (warnings != nullptr) WarnAboutZeroRowsAndColumns(v, source, warnings);
  *out = std::move(v);
  return true;
}

bool LoadVehicle(const std::string& file, Vehicle* out, std::string* error, std::vector<std::string>* warnings) {
  json value;
  if (!LoadJsonFile(file, &value, error)) {
    if (error->find("malformed JSON") != std::string::npos && LooksLikeCsv(file)) {
      *error += " (this looks like CSV: a matrix B in CSV becomes a vehicle file with `ftalloc vehicle from-csv " +
                file + " -o vehicle.json`)";
    }
    return false;
  }
  return ParseVehicle(value, file, out, error, warnings);
}

bool LoadVehicles(const std::string& directory, std::vector<Vehicle>* out, std::string* error,
                  std::vector<std::string>* warnings) {
  std::vector<std::filesystem::path> files;
  std::error_code code;
  for (const auto& entry : std::filesystem::directory_iterator(directory, code)) {
    const std::string name = entry.path().filename().string();
    const bool schema = name.size() > 12 && name.compare(name.size() - 12, 12, ".schema.json") == 0;
    if (entry.path().extension() == ".json" && !schema) files.push_back(entry.path());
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
    if (!LoadVehicle(file.string(), &v, error, warnings)) return false;
    out->push_back(std::move(v));
  }
  return true;
}

}  // namespace ftalloc::reference
