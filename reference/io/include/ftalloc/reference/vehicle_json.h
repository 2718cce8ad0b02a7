// Loads data/vehicles/*.json (geometry or a raw B, limits, fault cases, sources). The format is
// data/vehicles/vehicle.schema.json (docs/vehicles.md); every error names the file and the
// JSON path of the bad field ("v.json: actuators[3].nominal_sped: unknown key ...").
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ftalloc/reference/vehicle.h"

namespace ftalloc::reference {

// `source` names the file in messages. Each warning (an axis no actuator reaches, an actuator
// whose column of B is zero) is appended to *warnings when given; warnings do not fail the load.
bool ParseVehicle(const nlohmann::json& value, const std::string& source, Vehicle* out, std::string* error,
                  std::vector<std::string>* warnings = nullptr);
bool LoadVehicle(const std::string& file, Vehicle* out, std::string* error,
                 std::vector<std::string>* warnings = nullptr);
// Every *.json in `directory` but *.schema.json, sorted by file name.
bool LoadVehicles(const std::string& directory, std::vector<Vehicle>* out, std::string* error,
                  std::vector<std::string>* warnings = nullptr);

}  // namespace ftalloc::reference
