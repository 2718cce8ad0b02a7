// Runs every allocator run of a scenario and writes what it measured: one CSV time series per
// run and one JSON file with the metrics of all runs, the inputs and the provenance.
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ftalloc/registry.h"
#include "ftalloc/reference/scenario_json.h"
#include "ftalloc/reference/simulation_metrics.h"

namespace ftalloc::reference {

struct RunOutcome {
  AllocationRun run;
  SimulationMetrics metrics;
  std::string csv_file;  // empty when no output directory was given
};

// Called before each run (index, count, the run) and with the fraction done within it.
struct ScenarioProgress {
  std::function<void(std::size_t index, std::size_t count, const AllocationRun& run)> run_started;
  ProgressCallback within_run;
};

// A controller by name (kControllerNames) on the nominal (unscaled) model; *details receives
// what it is (for ts-fuzzy: the LMI certificate).
std::unique_ptr<Controller> MakeController(const std::string& name, nlohmann::json* details, std::string* error);

// Runs all of scenario.runs; when output_directory is non-empty, writes
// <dir>/<scenario>.<run>.csv and <dir>/<scenario>.metrics.json. Returns false with *error when
// a run cannot start or the plant diverges.
bool RunScenario(const Scenario& scenario, const Registry& registry, const std::string& output_directory,
                 const ScenarioProgress& progress, std::vector<RunOutcome>* outcomes,
                 nlohmann::json* report, std::string* error);

// The same, writing the CSV time series only of the runs named in `csv_runs` (the metrics JSON
// still has every run; a run without CSV has no "time_series"). A name in csv_runs that is no
// run of the scenario is an error, so a typo cannot silently drop a figure's data.
bool RunScenario(const Scenario& scenario, const Registry& registry, const std::string& output_directory,
                 const std::vector<std::string>& csv_runs, const ScenarioProgress& progress,
                 std::vector<RunOutcome>* outcomes, nlohmann::json* report, std::string* error);

}  // namespace ftalloc::reference
