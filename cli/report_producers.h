// The result producers behind `ftalloc report`: each runs one engine of ftalloc::reference on the
// shipped (or given) inputs and writes its result file, with provenance, into the report's output
// directory. The page is drawn from these files only (scripts/report/make_report.py).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ftalloc/registry.h"
#include "ftalloc/reference/vehicle.h"

namespace ftalloc::cli {

struct ReportInputs {
  std::vector<reference::Vehicle> vehicles;
  std::vector<std::string> scenario_files;  // empty: no closed-loop section
  // Scenario names whose figure runs get CSV time series. Unless figure_scenarios_given, only
  // those of the list that are simulated (by scenario name).
  std::vector<std::string> figure_scenarios;
  bool figure_scenarios_given = false;
  std::vector<std::string> figure_runs;       // run names plotted (must exist in each figure scenario)
  int compare_demands = 50, margin_demands = 200, recommend_demands = 50;
  int accuracy_cases = 40;  // accuracy: seeds per conditioned family, demands per vehicle case
  std::uint64_t seed = 1;
  double latency_budget_us = 1000.0;
  std::vector<std::string> campaign_files;  // --campaign: summarised, not run
};

// Each writes its file(s) under `out` and records them in *manifest ("files"). On failure the
// result has ok = false, an error naming the input or the file, and exit_code kExitInvalidInput
// (a bad input) or kExitInternalFailure (a file that cannot be written). Progress lines go to
// standard error.
struct ProducerResult {
  bool ok = true;
  int exit_code = 0;
  std::string error;
};

ProducerResult ProduceComparison(const ReportInputs& inputs, const Registry& registry, const std::string& out,
                                 nlohmann::json* manifest);
ProducerResult ProduceMargins(const ReportInputs& inputs, const Registry& registry, const std::string& out,
                              nlohmann::json* manifest);
ProducerResult ProduceRecommendations(const ReportInputs& inputs, const Registry& registry, const std::string& out,
                                      nlohmann::json* manifest);
// The deployment-numerics study (reference/accuracy_study.h) of the pseudo-inverse
// implementations, double and float32, on the conditioned families and the vehicles' fault cases:
// accuracy.json (rows with provenance) and accuracy.csv.
ProducerResult ProduceAccuracy(const ReportInputs& inputs, const Registry& registry, const std::string& out,
                               nlohmann::json* manifest);
// Every run of every scenario (metrics JSON per scenario), CSVs of the figure runs of the figure
// scenarios, and the paper-claims table (claims.md, claims.json). No scenario files: nothing is
// run and the manifest records files.scenarios = [] and files.claims = null.
ProducerResult ProduceSimulations(const ReportInputs& inputs, const Registry& registry, const std::string& out,
                                  nlohmann::json* manifest);

// Each campaign file (a shard or a merge, plain or zstd) read through: campaign_<i>.json with its
// campaign (vehicles by name), record counts and CampaignSummary rows; files.campaigns lists them.
ProducerResult ProduceCampaigns(const ReportInputs& inputs, const Registry& registry, const std::string& out,
                                nlohmann::json* manifest);

// Each allocator's heap at (6,16) (reference::MeasureFootprint): footprints.json; files.footprints
// is null where this build cannot read the heap.
ProducerResult ProduceFootprints(const ReportInputs& inputs, const Registry& registry, const std::string& out,
                                 nlohmann::json* manifest);

// The shipped Cortex-M measurements (data/deployment/cortex_m.json, from embedded/deployment.py)
// copied as deployment.json; files.deployment is null when the data directory has none. A file
// that is not JSON or not of format ftalloc-deployment/1 is an invalid input.
ProducerResult ProduceDeployment(const ReportInputs& inputs, const Registry& registry, const std::string& out,
                                 nlohmann::json* manifest);

}  // namespace ftalloc::cli
