#include <iostream>
#include <memory>

#include "commands.h"
#include "fault_arguments.h"
#include "option_checks.h"
#include "ftalloc/reference/comparison.h"
#include "output_option.h"
#include "vehicle_arguments.h"

namespace ftalloc::cli {
namespace {

struct CompareOptions {
  VehicleArguments vehicles;
  std::string json_file, csv_file;
  std::string fault_model = "effectiveness-aware";
  std::string faults;  // "", all-single or all-pairs
  int max_fault_cases = kDefaultMaxFaultCases;
  reference::ComparisonOptions comparison;
};

int RunCompare(CompareOptions& options) {
  std::vector<reference::Vehicle> vehicles;
  if (int code = LoadVehicleArguments("compare", options.vehicles, &vehicles); code != kExitOk) return code;
  if (!options.faults.empty()) {
    const int code = ApplyGeneratedFaults("compare", options.faults, options.max_fault_cases, &vehicles);
    if (code != kExitOk) return code;
  }
  if (int code = ParseFaultModelOption("compare", options.fault_model, &options.comparison.fault_model);
      code != kExitOk) {
    return code;
  }
  std::vector<reference::ComparisonRow> rows;
  std::string error;
  if (!reference::RunComparison(vehicles, options.comparison, Registry::Global(), &rows, &error)) {
    std::cerr << "ftalloc compare: --allocators: " << error << '\n';
    return kExitInvalidInput;
  }
  std::cout << reference::ComparisonSummaryTable(rows);
  const int json = WriteRequestedFile("compare", "--json", options.json_file, [&](std::ostream& out) {
    out << reference::ComparisonToJson(rows, options.comparison, vehicles).dump(2);
  });
  if (json != kExitOk) return json;
  const int csv = WriteRequestedFile("compare", "--csv", options.csv_file,
                                     [&](std::ostream& out) { out << reference::ComparisonToCsv(rows); });
  if (csv != kExitOk) return csv;
  int violations = 0;
  for (const auto& r : rows) violations += r.bound_violations;
  if (violations > 0) {
    std::cerr << "ftalloc compare: " << violations << " command(s) outside their bounds\n";
    return kExitInternalFailure;
  }
  return kExitOk;
}

}  // namespace

void AddCompareCommand(CLI::App& app, int* exit_code) {
  auto options = std::make_shared<CompareOptions>();
  CLI::App* compare = app.add_subcommand(
      "compare",
      "Run every allocator on every vehicle, fault case (healthy and each case in the vehicle file)\n"
      "and demand set (attainable, boundary, unattainable); print a summary and optionally write\n"
      "every row with provenance to JSON and CSV. Exits 1 if any command leaves its bounds.");
  AddVehicleOptions(compare, &options->vehicles);
  AddPriorityOption(compare, &options->vehicles.priorities);
  compare->add_option("--allocators", options->comparison.allocators, "Allocators to compare (default: all)")
      ->delimiter(',');
  compare->add_option("--demands", options->comparison.demands_per_set, "Demands per set")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  compare->add_option("--seed", options->comparison.seed, "Seed of the demand sets")->capture_default_str()
      ->check(kSeed);
  compare->add_option("--faults", options->faults,
                      "all-single (every single actuator failure) or all-pairs (those and every double failure):\n"
                      "generated fault cases that replace each vehicle file's own (healthy still runs)");
  AddMaxFaultCasesOption(compare, &options->max_fault_cases);
  AddFaultModelOption(compare, &options->fault_model);
  compare->add_option("--json", options->json_file, "Write every row, with provenance, to this JSON file");
  compare->add_option("--csv", options->csv_file, "Write every row to this CSV file");
  compare->add_flag("--latency-samples", options->comparison.keep_latency_samples,
                    "Keep every allocate()'s wall time in the JSON rows (latency_samples_us), for distributions");
  compare->callback([options, exit_code] { *exit_code = RunCompare(*options); });
}

}  // namespace ftalloc::cli
