// --vehicles DIR / --vehicle FILE, shared by the commands that run on vehicles.
#pragma once

#include <CLI/CLI.hpp>
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"
#include "ftalloc/reference/vehicle_json.h"
#include "priority_option.h"
#include "ftalloc/reference/build_info.h"

namespace ftalloc::cli {

struct VehicleArguments {
  std::string directory = reference::DataDirectory() + "/vehicles";
  std::vector<std::string> files;  // when given, replace the directory
  std::string priorities;          // --priorities, for the commands that add it (AddPriorityOption)
};

inline void AddVehicleOptions(CLI::App* command, VehicleArguments* arguments) {
  command->add_option("--vehicles", arguments->directory, "Directory of vehicle files")
      ->capture_default_str()
      ->check(CLI::ExistingDirectory);
  command->add_option("--vehicle", arguments->files, "A vehicle file (repeatable); replaces --vehicles")
      ->check(CLI::ExistingFile);
}

// "ftalloc <command>: warning: <file>: <what>" on standard error, one line each.
inline void PrintVehicleWarnings(const std::string& command, const std::vector<std::string>& warnings) {
  for (const std::string& warning : warnings) std::cerr << "ftalloc " << command << ": warning: " << warning << '\n';
}

// Loads the files, or every vehicle of the directory when there are none, printing the loader's
// warnings, then applies --priorities. Returns kExitOk, or kExitInvalidInput after printing
// "ftalloc <command>: --vehicle…: <reason>" (or the --priorities error).
inline int LoadVehicleArguments(const std::string& command, const VehicleArguments& arguments,
                                std::vector<reference::Vehicle>* vehicles) {
  std::string error;
  std::vector<std::string> warnings;
  vehicles->clear();
  if (arguments.files.empty()) {
    const bool loaded = reference::LoadVehicles(arguments.directory, vehicles, &error, &warnings);
    PrintVehicleWarnings(command, warnings);
    if (!loaded) {
      std::cerr << "ftalloc " << command << ": --vehicles: " << error << '\n';
      return kExitInvalidInput;
    }
    if (vehicles->empty()) {
      std::cerr << "ftalloc " << command << ": --vehicles: no *.json vehicle files in " << arguments.directory
                << '\n';
      return kExitInvalidInput;
    }
    return ApplyPriorityOption(command, arguments.priorities, vehicles);
  }
  for (const std::string& file : arguments.files) {
    reference::Vehicle v;
    warnings.clear();
    const bool loaded = reference::LoadVehicle(file, &v, &error, &warnings);
    PrintVehicleWarnings(command, warnings);
    if (!loaded) {
      std::cerr << "ftalloc " << command << ": --vehicle: " << error << '\n';
      return kExitInvalidInput;
    }
    vehicles->push_back(std::move(v));
  }
  return ApplyPriorityOption(command, arguments.priorities, vehicles);
}

}  // namespace ftalloc::cli
