// data/scenarios/*.json: a vehicle, a reference, a fault timeline, plant options and the
// allocator runs to compare on them. Every error names the field ("runs[2].allocator: ...");
// unknown fields are errors too, so that a typo never silently falls back to a default.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ftalloc/registry.h"
#include "ftalloc/reference/simulator.h"
#include "ftalloc/reference/vehicle.h"

namespace ftalloc::reference {

struct Scenario {
  std::string name;
  std::string description;
  std::string vehicle_file;  // as resolved (relative paths are relative to the scenario file)
  Vehicle vehicle;
  std::vector<std::string> vehicle_warnings;  // the vehicle loader's (unreached axes, zero columns)
  SimulationConfig config;
  std::vector<AllocationRun> runs;  // "allocator": "*" already expanded to every registered one
  nlohmann::json input;             // the scenario as read, for the outputs' provenance
};

// The controllers a run may name.
inline constexpr const char* kControllerNames[] = {"sliding-mode", "ts-fuzzy"};

// `directory` resolves a relative "vehicle" path. Allocator names are checked against `registry`.
bool ParseScenario(const nlohmann::json& value, const std::string& directory, const Registry& registry,
                   Scenario* out, std::string* error);
bool LoadScenario(const std::string& file, const Registry& registry, Scenario* out, std::string* error);

}  // namespace ftalloc::reference
