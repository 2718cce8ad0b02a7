// Reads one entry of a vehicle file's "actuators" array (vehicle_json.cpp's helper).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ftalloc/reference/vehicle.h"

namespace ftalloc::reference {

// Appends the entry's actuators: one, or two for an azimuth thruster (its Fx and Fy commands).
// False and *error = "<path>.<key>: <reason>" for a malformed entry.
bool ParseActuatorEntry(const nlohmann::json& value, const std::string& path, std::vector<Actuator>* out,
                        std::string* error);

// A finite number (JSON numbers are; a json built in code may hold NaN).
bool ReadFiniteNumber(const nlohmann::json& value, const std::string& path, double* out, std::string* error);

}  // namespace ftalloc::reference
