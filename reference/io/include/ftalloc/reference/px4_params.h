// PX4 control-allocation parameters (CA_AIRFRAME, CA_ROTOR*, CA_SV_CS*) read from a
// QGroundControl parameter export or the `param set` lines of an airframe script, and turned
// into a vehicle file of `rotor` and `control_surface` actuators (docs/vehicles.md).
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ftalloc::reference {

struct Px4Parameter {
  double value = 0.0;
  int line = 0;               // 1-based line of the setting that holds
  bool from_script = false;   // `param set` / `param set-default`, not a QGC export line
  bool is_default = false;    // `param set-default`: a later `param set` or export line wins
};

// Only the parameters the importer reads, by name.
using Px4Parameters = std::map<std::string, Px4Parameter>;

// Each line, '#' comments and blank lines aside, is one of
//   QGC export:  Vehicle-Id  Component-Id  NAME  VALUE  MAVLink-type   (tab or space separated)
//   script:      param set NAME VALUE  |  param set-default NAME VALUE
// or another shell line (ignored). A parameter set twice: `param set` and export lines beat
// `param set-default`; otherwise the last setting wins (a warning names both lines).
// *error = "<source>:<line>: <NAME>: <reason>".
bool ReadPx4Parameters(const std::string& text, const std::string& source, Px4Parameters* out,
                       std::string* error, std::vector<std::string>* warnings);

struct Px4ImportOptions {
  std::string name;    // the vehicle's name
  std::string source;  // the parameter file's name, for messages and "sources"
};

// Parameters → a vehicle object (rotors m1.., control surfaces cs1-<type>..), with PX4's
// defaults for parameters not given; notes state each default taken. CA_AIRFRAME 0
// (multirotor), 1 (fixed-wing) and 2 (standard VTOL) are supported.
bool VehicleFromPx4Parameters(const Px4Parameters& parameters, const Px4ImportOptions& options,
                              nlohmann::json* vehicle, std::string* error, std::vector<std::string>* warnings);

// ReadPx4Parameters, then VehicleFromPx4Parameters.
bool VehicleFromPx4(const std::string& text, const Px4ImportOptions& options, nlohmann::json* vehicle,
                    std::string* error, std::vector<std::string>* warnings);

}  // namespace ftalloc::reference
