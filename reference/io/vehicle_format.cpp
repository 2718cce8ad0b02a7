#include "ftalloc/reference/vehicle_format.h"

#include <algorithm>
#include <cstdlib>
#include <numeric>

namespace ftalloc::reference {

const std::vector<FormatObject>& VehicleFormatObjects() {
  static const std::vector<FormatObject> kObjects = {
      {"vehicle",
       {"$schema", "name", "description", "sources", "notes", "axes", "nominal_speed", "actuators", "B", "lower",
        "upper", "actuator_names", "fault_cases", "published_effectiveness", "priorities"},
       {"name", "axes"}},
      {"thruster", {"name", "type", "position", "direction", "lower", "upper"},
       {"name", "type", "position", "direction", "lower", "upper"}},
      {"fin", {"name", "type", "position", "direction", "lift_coefficient", "lower", "upper"},
       {"name", "type", "position", "direction", "lift_coefficient", "lower", "upper"}},
      {"rotor", {"name", "type", "position", "axis", "thrust_coefficient", "moment_coefficient", "lower", "upper"},
       {"name", "type", "position", "axis", "thrust_coefficient", "moment_coefficient", "lower", "upper"}},
      {"control_surface", {"name", "type", "torque", "force", "lower", "upper"},
       {"name", "type", "torque", "lower", "upper"}},
      {"azimuth_thruster", {"name", "type", "position", "max_thrust", "approximation", "sides"},
       {"name", "type", "position", "max_thrust"}},
      {"fault_case", {"name", "health"}, {"name", "health"}},
      {"health", {"effectiveness", "range", "stuck"}, {}},
      {"published_effectiveness", {"source", "rows"}, {"rows"}},
  };
  return kObjects;
}

const FormatObject& VehicleFormatObject(const std::string& name) {
  for (const FormatObject& object : VehicleFormatObjects()) {
    if (object.name == name) return object;
  }
  std::abort();  // the loader names only objects of the table
}

std::string JsonPath(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> row(b.size() + 1);
  std::iota(row.begin(), row.end(), 0);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

namespace {

std::string UnknownKeyMessage(const std::string& key, const FormatObject& object) {
  std::string nearest;
  int best = 1 << 30;
  std::string all;
  for (const std::string& candidate : object.keys) {
    const int distance = EditDistance(key, candidate);
    if (distance < best) best = distance, nearest = candidate;
    all += (all.empty() ? "" : ", ") + candidate;
  }
  std::string message = "unknown key";
  // A suggestion only when it is plausibly a typo: at most a third of the key's letters differ.
  if (!nearest.empty() && best <= std::max<int>(2, static_cast<int>(key.size()) / 3)) {
    message += " (did you mean \"" + nearest + "\"?)";
  }
  return message + "; " + object.name + " keys: " + all;
}

}  // namespace

bool CheckKeys(const nlohmann::json& value, const FormatObject& object, const std::string& path,
               std::string* error) {
  for (const auto& [key, field] : value.items()) {
    if (std::find(object.keys.begin(), object.keys.end(), key) == object.keys.end()) {
      *error = JsonPath(path, key) + ": " + UnknownKeyMessage(key, object);
      return false;
    }
  }
  for (const std::string& key : object.required) {
    if (!value.contains(key)) {
      *error = JsonPath(path, key) + ": missing (required in a " + object.name + ")";
      return false;
    }
  }
  return true;
}

}  // namespace ftalloc::reference
