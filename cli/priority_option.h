// --priorities "Z,K,M;N": axis groups for the prioritized allocators, highest first; replaces the
// vehicle file's "priorities" (docs/prioritized.md).
#pragma once

#include <CLI/CLI.hpp>
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"
#include "ftalloc/reference/axis_priorities.h"
#include "ftalloc/reference/vehicle.h"

namespace ftalloc::cli {

inline void AddPriorityOption(CLI::App* command, std::string* priorities) {
  command->add_option("--priorities", *priorities,
                      "Axis groups for prioritized-allocation and warm-prioritized-allocation, highest\n"
                      "priority first: groups separated by ';', axes by ',' (\"Z,K,M;N\": thrust, roll and\n"
                      "pitch before yaw); axes named nowhere form a last group. Replaces the vehicle file's\n"
                      "\"priorities\"");
}

// Sets the vehicle's axis_priority from `text` (nothing when it is empty). Returns kExitOk, or
// kExitInvalidInput after printing "ftalloc <command>: <vehicle>: --priorities…: <reason>".
inline int ApplyPriorityOption(const std::string& command, const std::string& text, reference::Vehicle* vehicle) {
  if (text.empty()) return kExitOk;
  std::vector<std::string> names;
  for (const reference::Axis axis : vehicle->axes) names.push_back(reference::AxisName(axis));
  std::string error;
  if (!reference::ParseAxisPriorityText(text, "--priorities", reference::VehiclePriorityRows(names),
                                        &vehicle->axis_priority, &error)) {
    std::cerr << "ftalloc " << command << ": " << vehicle->name << ": " << error << '\n';
    return kExitInvalidInput;
  }
  return kExitOk;
}

// The same for every vehicle.
inline int ApplyPriorityOption(const std::string& command, const std::string& text,
                               std::vector<reference::Vehicle>* vehicles) {
  for (reference::Vehicle& vehicle : *vehicles) {
    if (int code = ApplyPriorityOption(command, text, &vehicle); code != kExitOk) return code;
  }
  return kExitOk;
}

}  // namespace ftalloc::cli
