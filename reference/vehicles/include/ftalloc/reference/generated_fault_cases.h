// Fault cases generated from a vehicle's actuators: every single and every double failure.
#pragma once

#include <string>
#include <vector>

#include "ftalloc/reference/vehicle.h"

namespace ftalloc::reference {

enum class GeneratedFaults { kAllSingle, kAllPairs };

// "all-single" or "all-pairs"; false for any other name.
bool ParseGeneratedFaults(const std::string& name, GeneratedFaults* out);

// The physical actuators: an azimuth thruster's commands (<name>.Fx and <name>.Fy, or the
// polygon's <name>.F<θ>; Actuator::physical_actuator) are one actuator and fail together; every
// other column is one. Names and column indices.
struct PhysicalActuator {
  std::string name;
  std::vector<int> columns;
};
std::vector<PhysicalActuator> PhysicalActuators(const Vehicle& vehicle);

// kAllSingle: "<a>-failed" for each physical actuator a (effectiveness 0), in column order;
// kAllPairs: those, then "<a>-and-<b>-failed" for each pair a < b. n actuators give n or
// n + n(n−1)/2 cases. False, with the count, when that exceeds max_cases.
bool GenerateFaultCases(const Vehicle& vehicle, GeneratedFaults kind, int max_cases, std::vector<FaultCase>* out,
                        std::string* error);

}  // namespace ftalloc::reference
