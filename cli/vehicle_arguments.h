// --vehicles DIR / --vehicle FILE, shared by the commands that run on vehicles.
#pragma once

#include <CLI/CLI.hpp>
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"
#include "ftalloc/reference/vehicle_json.h"

namespace ftalloc::cli {

struct VehicleArguments {
  std::string directory = std::string(FTALLOC_DATA_DIR) + "/vehicles";
  std::vector<std::string> files;  // when given, replace the directory
};

inline void AddVehicleOptions(CLI::App* command, VehicleArguments* arguments) {
  command->add_option("--vehicles", arguments->directory, "Directory of vehicle files")
      ->capture_default_str()
      ->check(CLI::ExistingDirectory);
  command->add_option("--vehicle", arguments->files, "A vehicle file (repeatable); replaces --vehicles")
      ->check(CLI::ExistingFile);
}

// Loads the files, or every vehicle of the directory when there are none. Returns kExitOk, or
// kExitInvalidInput after printing "ftalloc <command>: --vehicle…: <reason>".
inline int LoadVehicleArguments(const std::string& command, const VehicleArguments& arguments,
                                std::vector<reference::Vehicle>* vehicles) {
  std::string error;
  vehicles->clear();
  if (arguments.files.empty()) {
    if (!reference::LoadVehicles(arguments.directory, vehicles, &error)) {
      std::cerr << "ftalloc " << command << ": --vehicles: " << error << '\n';
      return kExitInvalidInput;
    }
    if (vehicles->empty()) {
      std::cerr << "ftalloc " << command << ": --vehicles: no *.json vehicle files in " << arguments.directory
                << '\n';
      return kExitInvalidInput;
    }
    return kExitOk;
  }
  for (const std::string& file : arguments.files) {
    reference::Vehicle v;
    if (!reference::LoadVehicle(file, &v, &error)) {
      std::cerr << "ftalloc " << command << ": --vehicle: " << error << '\n';
      return kExitInvalidInput;
    }
    vehicles->push_back(std::move(v));
  }
  return kExitOk;
}

}  // namespace ftalloc::cli
