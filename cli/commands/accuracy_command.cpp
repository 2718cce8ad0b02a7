#include <iostream>
#include <memory>

#include "commands.h"
#include "option_checks.h"
#include "ftalloc/reference/accuracy_study.h"
#include "output_option.h"
#include "vehicle_arguments.h"

namespace ftalloc::cli {
namespace {

struct AccuracyArguments {
  VehicleArguments vehicles;
  std::string json_file, csv_file;
  reference::AccuracyOptions options;
};

int RunAccuracy(const AccuracyArguments& arguments) {
  std::vector<reference::Vehicle> vehicles;
  if (int code = LoadVehicleArguments("accuracy", arguments.vehicles, &vehicles); code != kExitOk) {
    return code;
  }
  std::vector<reference::AccuracyRow> rows;
  std::string error;
  if (!reference::RunAccuracyStudy(vehicles, arguments.options, Registry::Global(), &rows, &error)) {
    std::cerr << "ftalloc accuracy: --allocator: " << error << '\n';
    return kExitInvalidInput;
  }
  std::cout << reference::AccuracyTable(rows);
  const int json = WriteRequestedFile("accuracy", "--json", arguments.json_file, [&](std::ostream& out) {
    out << reference::AccuracyToJson(rows, arguments.options).dump(2) << '\n';
  });
  if (json != kExitOk) return json;
  return WriteRequestedFile("accuracy", "--csv", arguments.csv_file,
                            [&](std::ostream& out) { reference::WriteAccuracyCsv(rows, out); });
}

}  // namespace

void AddAccuracyCommand(CLI::App& app, int* exit_code) {
  auto arguments = std::make_shared<AccuracyArguments>();
  CLI::App* accuracy = app.add_subcommand(
      "accuracy",
      "Deployment numerics of the pseudo-inverse implementations (eigen, SVD, COD, Cholesky, precomputed;\n"
      "double and float): for 6xn families B = U diag(sigma) V^T with prescribed condition numbers and for\n"
      "every vehicle nominal and per fault case, the relative error of u = B+ tau (unit tau, wide bounds)\n"
      "against a long-double truncated-SVD reference, rank mismatches, and ns per allocate() with B\n"
      "changing every call and with constant B (unpinned; bench/ measures latency properly).\n"
      "Draw the figure with scripts/plot_accuracy.py on the --csv file.");
  AddVehicleOptions(accuracy, &arguments->vehicles);
  accuracy->add_option("--allocator", arguments->options.allocators,
                       "An allocator to study (repeatable); default: the pseudo-inverse implementations");
  accuracy->add_option("--cases", arguments->options.cases_per_family, "Cases per family")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  accuracy->add_option("--repeats", arguments->options.timing_repeats, "Calls per case timed as one batch")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  accuracy->add_option("--actuators", arguments->options.actuators, "n of the conditioned 6xn families")
      ->capture_default_str()
      ->check(CLI::Range(6, 256));
  accuracy->add_option("--seed", arguments->options.seed, "Seed of the cases")->capture_default_str()
      ->check(kSeed);
  accuracy->add_option("--json", arguments->json_file, "Write every row, with provenance, to this JSON file");
  accuracy->add_option("--csv", arguments->csv_file, "Write every row to this CSV file");
  accuracy->callback([arguments, exit_code] { *exit_code = RunAccuracy(*arguments); });
}

}  // namespace ftalloc::cli
