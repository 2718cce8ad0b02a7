#include "ftalloc/reference/scenario_runner.h"

#include <algorithm>
#include <filesystem>
#include <map>

#include "ftalloc/reference/build_info.h"
#include "ftalloc/reference/output_file.h"
#include "ftalloc/reference/sliding_mode_controller.h"
#include "ftalloc/reference/ts_fuzzy_controller.h"

namespace ftalloc::reference {
namespace {

// File-name-safe form of a run name ("sliding-mode/pseudo-inverse" → "sliding-mode_pseudo-inverse").
std::string FileSafe(std::string text) {
  for (char& c : text) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  }
  return text;
}

nlohmann::json RunToJson(const AllocationRun& run) {
  return {{"name", run.name}, {"controller", run.controller}, {"allocator", run.allocator},
          {"constrained", run.constrained}, {"fault_informed", run.fault_informed},
          {"rate_limited", run.rate_limited},
          {"fault_model", std::string(ToString(run.fault_model))},
          {"actuator_weights", run.actuator_weight.size() == 0 ? nlohmann::json("unit")
                                                               : nlohmann::json(std::vector<double>(
                                                                     run.actuator_weight.data(),
                                                                     run.actuator_weight.data() + run.actuator_weight.size()))}};
}

}  // namespace

std::unique_ptr<Controller> MakeController(const std::string& name, nlohmann::json* details, std::string* error) {
  const AuvModel nominal{AuvParameters{}};
  if (name == "sliding-mode") {
    *details = {{"controller", name}};
    return std::make_unique<SlidingModeController>(nominal);
  }
  if (name == "ts-fuzzy") {
    TsFuzzyDesign design;
    if (!DesignTsFuzzy(nominal, TsFuzzyOptions{}, &design, error)) return nullptr;
    *details = {{"controller", name}, {"certificate", ToJson(design.certificate)}};
    if (!design.certificate.feasible) {
      *error = "ts-fuzzy: the LMIs of eqs. 16–17 are infeasible for these options (" + design.certificate.message + ")";
      return nullptr;
    }
    return std::make_unique<TsFuzzyController>(nominal, design);
  }
  *error = "unknown controller '" + name + "'";
  return nullptr;
}

namespace {

// Every run; CSV time series for those in csv_runs, or all of them with csv_for_every_run.
bool RunAll(const Scenario& scenario, const Registry& registry, const std::string& output_directory,
            const std::vector<std::string>& csv_runs, bool csv_for_every_run, const ScenarioProgress& progress,
            std::vector<RunOutcome>* outcomes, nlohmann::json* report, std::string* error) {
  outcomes->clear();
  if (!output_directory.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(output_directory, ec);
    if (ec) return *error = "--out: cannot create " + output_directory + ": " + ec.message(), false;
  }
  std::map<std::string, std::unique_ptr<Controller>> controllers;  // one design per controller kind
  nlohmann::json controller_details = nlohmann::json::object();
  nlohmann::json runs = nlohmann::json::array();
  for (std::size_t i = 0; i < scenario.runs.size(); ++i) {
    const AllocationRun& run = scenario.runs[i];
    if (progress.run_started) progress.run_started(i, scenario.runs.size(), run);
    auto& controller = controllers[run.controller];
    if (!controller) {
      controller = MakeController(run.controller, &controller_details[run.controller], error);
      if (!controller) return false;
    }
    std::unique_ptr<Allocator> allocator = registry.Create(run.allocator, {scenario.vehicle.axis_priority});
    if (!allocator) return *error = "allocator '" + run.allocator + "' is not registered", false;
    SimulationResult result;
    if (!Simulate(scenario.vehicle, scenario.config, run, *controller, *allocator, progress.within_run, &result,
                  error)) {
      *error = "run '" + run.name + "': " + *error;
      return false;
    }
    RunOutcome outcome{run, ComputeMetrics(result, scenario.config, scenario.vehicle), {}};
    const bool write_csv =
        csv_for_every_run || std::find(csv_runs.begin(), csv_runs.end(), run.name) != csv_runs.end();
    if (!output_directory.empty() && write_csv) {
      outcome.csv_file = (std::filesystem::path(output_directory) /
                          (FileSafe(scenario.name) + "." + FileSafe(run.name) + ".csv")).string();
      OutputFile csv(outcome.csv_file);
      WriteCsv(result, scenario.vehicle, csv.stream());
      if (!csv.Commit(error)) return *error = "--out: " + *error, false;
    }
    nlohmann::json entry = RunToJson(run);
    entry["metrics"] = ToJson(outcome.metrics);
    if (!outcome.csv_file.empty()) entry["time_series"] = std::filesystem::path(outcome.csv_file).filename().string();
    runs.push_back(std::move(entry));
    outcomes->push_back(std::move(outcome));
  }
  *report = {{"provenance", Provenance()},
             {"scenario", scenario.name},
             {"description", scenario.description},
             {"vehicle_file", scenario.vehicle_file},
             {"input", scenario.input},
             {"integration", {{"method", "RK4, fixed step"}, {"step_s", scenario.config.integration_step},
                              {"control_period_s", scenario.config.control_period}}},
             {"controllers", controller_details},
             {"runs", runs}};
  if (!output_directory.empty()) {
    const std::string file = (std::filesystem::path(output_directory) / (FileSafe(scenario.name) + ".metrics.json")).string();
    if (!WriteOutputFile(file, report->dump(2) + '\n', error)) return *error = "--out: " + *error, false;
  }
  return true;
}

}  // namespace

bool RunScenario(const Scenario& scenario, const Registry& registry, const std::string& output_directory,
                 const ScenarioProgress& progress, std::vector<RunOutcome>* outcomes, nlohmann::json* report,
                 std::string* error) {
  return RunAll(scenario, registry, output_directory, {}, true, progress, outcomes, report, error);
}

bool RunScenario(const Scenario& scenario, const Registry& registry, const std::string& output_directory,
                 const std::vector<std::string>& csv_runs, const ScenarioProgress& progress,
                 std::vector<RunOutcome>* outcomes, nlohmann::json* report, std::string* error) {
  for (const std::string& name : csv_runs) {
    if (std::none_of(scenario.runs.begin(), scenario.runs.end(), [&](const AllocationRun& r) { return r.name == name; })) {
      return *error = "run '" + name + "' (asked for its time series) is not a run of scenario " + scenario.name, false;
    }
  }
  return RunAll(scenario, registry, output_directory, csv_runs, false, progress, outcomes, report, error);
}

}  // namespace ftalloc::reference
