#include <iostream>
#include <memory>

#include "commands.h"
#include "option_checks.h"
#include "ftalloc/reference/comparison.h"
#include "ftalloc/reference/output_file.h"
#include "ftalloc/reference/vehicle_json.h"

namespace ftalloc::cli {
namespace {

struct CompareOptions {
  std::string vehicles_directory = std::string(FTALLOC_DATA_DIR) + "/vehicles";
  std::vector<std::string> vehicle_files;
  std::string json_file, csv_file;
  std::string fault_model = "effectiveness-aware";
  reference::ComparisonOptions comparison;
};

int RunCompare(CompareOptions& options) {
  std::vector<reference::Vehicle> vehicles;
  std::string error;
  if (options.vehicle_files.empty()) {
    if (!reference::LoadVehicles(options.vehicles_directory, &vehicles, &error)) {
      std::cerr << "ftalloc compare: --vehicles: " << error << '\n';
      return kExitInvalidInput;
    }
  } else {
    for (const std::string& file : options.vehicle_files) {
      reference::Vehicle v;
      if (!reference::LoadVehicle(file, &v, &error)) {
        std::cerr << "ftalloc compare: --vehicle: " << error << '\n';
        return kExitInvalidInput;
      }
      vehicles.push_back(std::move(v));
    }
  }
  const auto model = ParseFaultModel(options.fault_model);
  if (!model) {
    std::cerr << "ftalloc compare: --fault-model: '" << options.fault_model
              << "' is not weight-only or effectiveness-aware\n";
    return kExitInvalidInput;
  }
  options.comparison.fault_model = *model;
  std::vector<reference::ComparisonRow> rows;
  if (!reference::RunComparison(vehicles, options.comparison, Registry::Global(), &rows, &error)) {
    std::cerr << "ftalloc compare: --allocators: " << error << '\n';
    return kExitInvalidInput;
  }
  std::cout << reference::ComparisonSummaryTable(rows);
  if (!options.json_file.empty()) {
    if (!reference::WriteOutputFile(options.json_file,
                                    reference::ComparisonToJson(rows, options.comparison, vehicles).dump(2), &error)) {
      std::cerr << "ftalloc compare: --json: " << error << '\n';
      return kExitInternalFailure;
    }
    std::cout << "wrote " << options.json_file << '\n';
  }
  if (!options.csv_file.empty()) {
    if (!reference::WriteOutputFile(options.csv_file, reference::ComparisonToCsv(rows), &error)) {
      std::cerr << "ftalloc compare: --csv: " << error << '\n';
      return kExitInternalFailure;
    }
    std::cout << "wrote " << options.csv_file << '\n';
  }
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
  compare->add_option("--vehicles", options->vehicles_directory, "Directory of vehicle files")
      ->capture_default_str()
      ->check(CLI::ExistingDirectory);
  compare->add_option("--vehicle", options->vehicle_files, "A vehicle file (repeatable); replaces --vehicles")
      ->check(CLI::ExistingFile);
  compare->add_option("--allocators", options->comparison.allocators, "Allocators to compare (default: all)")
      ->delimiter(',');
  compare->add_option("--demands", options->comparison.demands_per_set, "Demands per set")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  compare->add_option("--seed", options->comparison.seed, "Seed of the demand sets")->capture_default_str()
      ->check(kSeed);
  compare->add_option("--fault-model", options->fault_model, "effectiveness-aware or weight-only")
      ->capture_default_str();
  compare->add_option("--json", options->json_file, "Write every row, with provenance, to this JSON file");
  compare->add_option("--csv", options->csv_file, "Write every row to this CSV file");
  compare->add_flag("--latency-samples", options->comparison.keep_latency_samples,
                    "Keep every allocate()'s wall time in the JSON rows (latency_samples_us), for distributions");
  compare->callback([options, exit_code] { *exit_code = RunCompare(*options); });
}

}  // namespace ftalloc::cli
