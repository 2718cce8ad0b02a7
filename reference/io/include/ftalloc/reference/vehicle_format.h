// The objects of the vehicle format and the keys each accepts: the loader checks files against
// these tables, and a test checks them against data/vehicles/vehicle.schema.json.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ftalloc::reference {

struct FormatObject {
  // The schema's name for it: "vehicle" (the top level), "thruster", ..., "health".
  std::string name;
  std::vector<std::string> keys;      // every key it accepts
  std::vector<std::string> required;  // the keys it must have
};

// Every object of the format, the top level first.
const std::vector<FormatObject>& VehicleFormatObjects();
// The object named `name` (one of VehicleFormatObjects; a wrong name is a programming error).
const FormatObject& VehicleFormatObject(const std::string& name);

// "a.b" (or "b" at the top): the JSON path of `key` in the object at `path`.
std::string JsonPath(const std::string& path, const std::string& key);
// Levenshtein distance: insertions, deletions and substitutions that turn a into b.
int EditDistance(const std::string& a, const std::string& b);

// False and *error = "<path>.<key>: unknown key (did you mean \"...\"?) ..." for a key `object`
// does not take, or "<path>.<key>: missing (required in a <object>)" for a required one absent.
bool CheckKeys(const nlohmann::json& value, const FormatObject& object, const std::string& path,
               std::string* error);

}  // namespace ftalloc::reference
