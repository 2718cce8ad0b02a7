#include <iostream>
#include <memory>

#include "commands.h"
#include "fault_arguments.h"
#include "option_checks.h"
#include "ftalloc/reference/fault_margins.h"
#include "output_option.h"
#include "vehicle_arguments.h"

namespace ftalloc::cli {
namespace {

struct MarginsArguments {
  VehicleArguments vehicles;
  std::string json_file;
  std::string faults;  // "", all-single or all-pairs
  int max_fault_cases = kDefaultMaxFaultCases;
  reference::MarginOptions margins;
};

int RunMargins(const MarginsArguments& arguments) {
  std::vector<reference::Vehicle> vehicles;
  if (int code = LoadVehicleArguments("margins", arguments.vehicles, &vehicles); code != kExitOk) return code;
  if (!arguments.faults.empty()) {
    const int code = ApplyGeneratedFaults("margins", arguments.faults, arguments.max_fault_cases, &vehicles);
    if (code != kExitOk) return code;
  }
  std::vector<reference::VehicleMargins> margins;
  for (const reference::Vehicle& vehicle : vehicles) {
    reference::VehicleMargins m;
    std::string error;
    if (!reference::ComputeMargins(vehicle, arguments.margins, Registry::Global(), &m, &error)) {
      std::cerr << "ftalloc margins: " << error << '\n';
      return kExitInternalFailure;
    }
    margins.push_back(std::move(m));
  }
  std::cout << reference::MarginsTable(margins);
  return WriteRequestedFile("margins", "--json", arguments.json_file, [&](std::ostream& out) {
    out << reference::MarginsToJson(margins, arguments.margins).dump(2) << '\n';
  });
}

}  // namespace

void AddMarginsCommand(CLI::App& app, int* exit_code) {
  auto arguments = std::make_shared<MarginsArguments>();
  CLI::App* margins = app.add_subcommand(
      "margins",
      "Fault-tolerance margins per vehicle and fault case (healthy and each case in the vehicle file):\n"
      "the share of the healthy attainable and boundary demand sets that stays attainable (decided by\n"
      "active-set-sls: status exact), and per axis the largest pure force/moment with the other axes at 0\n"
      "(bisection on exact attainability) and the support function of the attainable set (the axis'\n"
      "extreme with the other axes free; exact). Exit 2 on a bad vehicle file.");
  AddVehicleOptions(margins, &arguments->vehicles);
  margins->add_option("--demands", arguments->margins.demands_per_set, "Demands per healthy demand set")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  margins->add_option("--seed", arguments->margins.seed, "Seed of the demand sets")->capture_default_str()
      ->check(kSeed);
  margins->add_option("--faults", arguments->faults,
                      "all-single: every single actuator failure ('m3-failed'); all-pairs: those and every\n"
                      "double failure ('m1-and-m4-failed'); replaces the vehicle file's fault cases");
  AddMaxFaultCasesOption(margins, &arguments->max_fault_cases);
  margins->add_option("--json", arguments->json_file, "Write the margins, with provenance, to this JSON file");
  margins->callback([arguments, exit_code] { *exit_code = RunMargins(*arguments); });
}

}  // namespace ftalloc::cli
