// Loads data/vehicles/*.json (geometry, limits, fault cases, sources).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ftalloc/reference/vehicle.h"

namespace ftalloc::reference {

bool ParseVehicle(const nlohmann::json& value, const std::string& path, Vehicle* out,
                  std::string* error);
bool LoadVehicle(const std::string& file, Vehicle* out, std::string* error);
// Every *.json in `directory`, sorted by file name.
bool LoadVehicles(const std::string& directory, std::vector<Vehicle>* out, std::string* error);

}  // namespace ftalloc::reference
