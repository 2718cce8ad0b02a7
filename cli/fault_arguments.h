// --faults all-single|all-pairs and --max-fault-cases: fault cases generated from the actuators.
#pragma once

#include <CLI/CLI.hpp>
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"
#include "ftalloc/reference/generated_fault_cases.h"

namespace ftalloc::cli {

constexpr int kDefaultMaxFaultCases = 1000;

inline CLI::Option* AddMaxFaultCasesOption(CLI::App* command, int* max_cases) {
  return command->add_option("--max-fault-cases", *max_cases, "Most fault cases --faults all-single/all-pairs may generate")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000000));
}

// Replaces each vehicle's fault cases by the generated ones ("all-single" or "all-pairs").
// Returns kExitOk, or kExitInvalidInput after printing "ftalloc <command>: --faults: <reason>".
inline int ApplyGeneratedFaults(const std::string& command, const std::string& faults, int max_cases,
                                std::vector<reference::Vehicle>* vehicles) {
  reference::GeneratedFaults kind;
  if (!reference::ParseGeneratedFaults(faults, &kind)) {
    std::cerr << "ftalloc " << command << ": --faults: expected all-single or all-pairs, got '" << faults << "'\n";
    return kExitInvalidInput;
  }
  for (reference::Vehicle& vehicle : *vehicles) {
    std::string error;
    std::vector<reference::FaultCase> cases;
    if (!reference::GenerateFaultCases(vehicle, kind, max_cases, &cases, &error)) {
      std::cerr << "ftalloc " << command << ": --faults: " << error << '\n';
      return kExitInvalidInput;
    }
    vehicle.fault_cases = std::move(cases);
  }
  return kExitOk;
}

}  // namespace ftalloc::cli
