// ftalloc vehicle check FILE... / from-csv FILE -o vehicle.json / import --px4 FILE -o vehicle.json
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.h"
#include "ftalloc/reference/px4_params.h"
#include "ftalloc/reference/vehicle_csv.h"
#include "ftalloc/reference/vehicle_json.h"
#include "output_option.h"
#include "vehicle_arguments.h"

namespace ftalloc::cli {
namespace {

struct FromCsvArguments {
  std::string csv_file;
  std::string out_file;
  reference::CsvVehicleOptions options;
};

struct ImportArguments {
  std::string px4_file;
  std::string out_file;
  std::string name;
};

// "priorities: Z K M, then N" (highest first), when the file gives them.
void PrintPriorities(const reference::Vehicle& v) {
  if (v.axis_priority.empty()) return;
  const int last = *std::max_element(v.axis_priority.begin(), v.axis_priority.end());
  std::printf("priorities:");
  for (int level = 0; level <= last; ++level) {
    bool first = true;
    for (int i = 0; i < v.axis_count(); ++i) {
      if (v.axis_priority[static_cast<std::size_t>(i)] != level) continue;
      std::printf("%s %s", first ? (level == 0 ? "" : ", then") : "", reference::AxisName(v.axes[static_cast<std::size_t>(i)]));
      first = false;
    }
  }
  std::printf("\n");
}

int RunCheck(const std::vector<std::string>& files) {
  VehicleArguments arguments;
  arguments.files = files;
  std::vector<reference::Vehicle> vehicles;
  if (int code = LoadVehicleArguments("vehicle check", arguments, &vehicles); code != kExitOk) return code;
  for (std::size_t k = 0; k < vehicles.size(); ++k) {
    const reference::Vehicle& v = vehicles[k];
    std::printf("%s: %s, %d axes, %d actuators\n", files[k].c_str(), v.name.c_str(), v.axis_count(),
                v.actuator_count());
    const Eigen::MatrixXd B = v.Effectiveness();
    std::printf("%-4s", "");
    for (const reference::Actuator& a : v.actuators) std::printf(" %12s", a.name.c_str());
    std::printf("\n");
    for (int i = 0; i < v.axis_count(); ++i) {
      std::printf("%-4s", reference::AxisName(v.axes[static_cast<std::size_t>(i)]));
      for (int j = 0; j < v.actuator_count(); ++j) std::printf(" %12.6g", B(i, j));
      std::printf("\n");
    }
    PrintPriorities(v);
    for (const char* bound : {"min", "max"}) {
      std::printf("%-4s", bound);
      for (const reference::Actuator& a : v.actuators) std::printf(" %12.6g", bound[1] == 'i' ? a.lower : a.upper);
      std::printf("\n");
    }
  }
  return kExitOk;
}

// The whole file; false, after "ftalloc <command>: <path>: cannot open", when it cannot be read.
bool ReadInputFile(const char* command, const std::string& path, std::string* text) {
  std::ifstream file(path);
  if (!file) {
    std::cerr << "ftalloc " << command << ": " << path << ": cannot open\n";
    return false;
  }
  std::stringstream contents;
  contents << file.rdbuf();
  *text = contents.str();
  return true;
}

// Writes `vehicle` to -o once the strict loader accepts it, printing the loader's warnings.
int WriteCheckedVehicle(const char* command, const nlohmann::json& vehicle, const std::string& source,
                        const std::string& out_file) {
  std::string error;
  std::vector<std::string> warnings;
  reference::Vehicle checked;
  if (!reference::ParseVehicle(vehicle, source, &checked, &error, &warnings)) {
    std::cerr << "ftalloc " << command << ": " << error << '\n';
    return kExitInvalidInput;
  }
  PrintVehicleWarnings(command, warnings);
  return WriteRequestedFile(command, "-o", out_file, [&](std::ostream& out) { out << vehicle.dump(2) << '\n'; });
}

int RunFromCsv(FromCsvArguments arguments) {
  std::string text;
  if (!ReadInputFile("vehicle from-csv", arguments.csv_file, &text)) return kExitInvalidInput;
  reference::CsvVehicleOptions& options = arguments.options;
  options.source = arguments.csv_file;
  if (options.name.empty()) options.name = std::filesystem::path(arguments.csv_file).stem().string();
  nlohmann::json vehicle;
  std::string error;
  if (!reference::VehicleFromCsv(text, options, &vehicle, &error)) {
    std::cerr << "ftalloc vehicle from-csv: " << error << '\n';
    return kExitInvalidInput;
  }
  return WriteCheckedVehicle("vehicle from-csv", vehicle, arguments.csv_file, arguments.out_file);
}

// The written file is checked by the strict loader first: nothing is written unless it loads.
int RunImport(const ImportArguments& arguments) {
  std::string text;
  if (!ReadInputFile("vehicle import", arguments.px4_file, &text)) return kExitInvalidInput;
  reference::Px4ImportOptions options;
  options.source = arguments.px4_file;
  options.name = arguments.name.empty() ? std::filesystem::path(arguments.px4_file).stem().string() : arguments.name;
  nlohmann::json vehicle;
  std::string error;
  std::vector<std::string> warnings;
  const bool imported = reference::VehicleFromPx4(text, options, &vehicle, &error, &warnings);
  PrintVehicleWarnings("vehicle import", warnings);
  if (!imported) {
    std::cerr << "ftalloc vehicle import: " << error << '\n';
    return kExitInvalidInput;
  }
  return WriteCheckedVehicle("vehicle import", vehicle, arguments.px4_file, arguments.out_file);
}

}  // namespace

void AddVehicleCommand(CLI::App& app, int* exit_code) {
  CLI::App* vehicle = app.add_subcommand("vehicle", "Check vehicle files, or write one from a matrix B in CSV or from PX4 parameters");
  vehicle->require_subcommand(1);

  auto files = std::make_shared<std::vector<std::string>>();
  CLI::App* check = vehicle->add_subcommand(
      "check", "Load vehicle files (data/vehicles/vehicle.schema.json), print B and the bounds; exit 2 on a bad file");
  check->add_option("files", *files, "Vehicle files")->required()->check(CLI::ExistingFile);
  check->callback([files, exit_code] { *exit_code = RunCheck(*files); });

  auto arguments = std::make_shared<FromCsvArguments>();
  CLI::App* from_csv = vehicle->add_subcommand(
      "from-csv",
      "Write a vehicle file in the raw-matrix form (\"B\", \"lower\", \"upper\") from a B in CSV: one row per\n"
      "axis, one column per actuator, '#' comments; an optional header line of actuator names and an optional\n"
      "axis label (X Y Z K M N) first on each row. Exit 2 on a bad file.");
  from_csv->add_option("file", arguments->csv_file, "The CSV file")->required()->check(CLI::ExistingFile);
  from_csv->add_option("-o,--out", arguments->out_file, "The vehicle file to write")->required();
  from_csv->add_option("--name", arguments->options.name, "The vehicle's name (default: the CSV's file stem)");
  from_csv->add_option("--axes", arguments->options.axes, "The rows' axes, e.g. X,Y,N (default: the row labels, "
                                                         "or X,Y,Z,K,M,N for six rows)")
      ->delimiter(',');
  from_csv->add_option("--lower", arguments->options.lower, "Lower bound: one for all, or one per column")
      ->delimiter(',')
      ->capture_default_str();
  from_csv->add_option("--upper", arguments->options.upper, "Upper bound: one for all, or one per column")
      ->delimiter(',')
      ->capture_default_str();
  from_csv->callback([arguments, exit_code] { *exit_code = RunFromCsv(*arguments); });

  auto import_arguments = std::make_shared<ImportArguments>();
  CLI::App* import = vehicle->add_subcommand(
      "import",
      "Write a vehicle file from PX4 parameters: a QGroundControl parameter export or an airframe script's\n"
      "param set lines (CA_AIRFRAME 0 multirotor, 1 fixed-wing, 2 standard VTOL; docs/vehicles.md). Exit 2 on a\n"
      "bad file, naming the line and the parameter.");
  import->add_option("--px4", import_arguments->px4_file, "The PX4 parameter file")
      ->required()
      ->check(CLI::ExistingFile);
  import->add_option("-o,--out", import_arguments->out_file, "The vehicle file to write")->required();
  import->add_option("--name", import_arguments->name, "The vehicle's name (default: the file's stem)");
  import->callback([import_arguments, exit_code] { *exit_code = RunImport(*import_arguments); });
}

}  // namespace ftalloc::cli
