#include "report_producers.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "commands.h"
#include "progress_bar.h"
#include "ftalloc/reference/accuracy_study.h"
#include "ftalloc/reference/allocator_footprint.h"
#include "ftalloc/reference/build_info.h"
#include "ftalloc/reference/campaign_file.h"
#include "ftalloc/reference/comparison.h"
#include "ftalloc/reference/fault_margins.h"
#include "ftalloc/reference/output_file.h"
#include "ftalloc/reference/paper_claims.h"
#include "ftalloc/reference/recommendation.h"
#include "ftalloc/reference/scenario_runner.h"
#include "vehicle_arguments.h"

namespace ftalloc::cli {
namespace {

namespace fs = std::filesystem;

ProducerResult Fail(int code, std::string error) { return {false, code, std::move(error)}; }

ProducerResult WriteResult(const std::string& out, const std::string& name, const std::string& content) {
  std::string error;
  if (!reference::WriteOutputFile((fs::path(out) / name).string(), content, &error)) {
    return Fail(kExitInternalFailure, "--out: " + error);
  }
  return {};
}

// A producer's rows as <name>.json and <name>.csv, recorded in the manifest as files.<name> and
// files.<name>_csv, and one progress line.
ProducerResult WriteRows(const std::string& out, const std::string& name, const nlohmann::json& document,
                         const std::string& csv, std::size_t rows, double seconds, nlohmann::json* manifest) {
  ProducerResult written = WriteResult(out, name + ".json", document.dump(1) + "\n");
  if (!written.ok) return written;
  written = WriteResult(out, name + ".csv", csv);
  if (!written.ok) return written;
  (*manifest)["files"][name] = name + ".json";
  (*manifest)["files"][name + "_csv"] = name + ".csv";
  std::fprintf(stderr, "ftalloc report: %s: %zu rows in %.1f s -> %s.json\n", name.c_str(), rows, seconds, name.c_str());
  return {};
}

std::string FileSafe(std::string text) {
  for (char& c : text) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  }
  return text;
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

constexpr char kDeploymentFormat[] = "ftalloc-deployment/1";

// The shipped deployment file's text, checked only as far as the copy needs: JSON, an object, the
// format this report reads. Its fields are checked by the page generator, which reads them.
ProducerResult ReadDeployment(const std::string& file, std::string* text, nlohmann::json* document) {
  const auto invalid = [&](const std::string& why) {
    return Fail(kExitInvalidInput, "deployment: " + file + ": " + why);
  };
  std::ifstream in(file, std::ios::binary);
  if (!in) return invalid("cannot be read");
  *text = {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  *document = nlohmann::json::parse(*text, nullptr, false);
  if (document->is_discarded()) return invalid("not valid JSON");
  if (!document->is_object()) return invalid("expected an object");
  if (!document->contains("format")) return invalid("format: missing");
  if ((*document)["format"] != kDeploymentFormat) {
    return invalid(std::string("format: expected ") + kDeploymentFormat + ", got " + (*document)["format"].dump());
  }
  return {};
}

}  // namespace

ProducerResult ProduceComparison(const ReportInputs& inputs, const Registry& registry, const std::string& out,
                                 nlohmann::json* manifest) {
  const auto start = std::chrono::steady_clock::now();
  reference::ComparisonOptions options;
  options.demands_per_set = inputs.compare_demands;
  options.seed = inputs.seed;
  options.keep_latency_samples = true;  // the page's latency CDFs when there is no benchmark run
  std::vector<reference::ComparisonRow> rows;
  std::string error;
  if (!reference::RunComparison(inputs.vehicles, options, registry, &rows, &error)) {
    return Fail(kExitInvalidInput, "compare: " + error);
  }
  return WriteRows(out, "compare", reference::ComparisonToJson(rows, options, inputs.vehicles),
                   reference::ComparisonToCsv(rows), rows.size(), SecondsSince(start), manifest);
}

ProducerResult ProduceMargins(const ReportInputs& inputs, const Registry& registry, const std::string& out,
                              nlohmann::json* manifest) {
  const auto start = std::chrono::steady_clock::now();
  reference::MarginOptions options;
  options.demands_per_set = inputs.margin_demands;
  options.seed = inputs.seed;
  std::vector<reference::VehicleMargins> margins;
  for (const reference::Vehicle& vehicle : inputs.vehicles) {
    reference::VehicleMargins m;
    std::string error;
    if (!reference::ComputeMargins(vehicle, options, registry, &m, &error)) {
      return Fail(kExitInternalFailure, "margins: " + vehicle.name + ": " + error);
    }
    margins.push_back(std::move(m));
  }
  ProducerResult written = WriteResult(out, "margins.json", reference::MarginsToJson(margins, options).dump(1) + "\n");
  if (!written.ok) return written;
  (*manifest)["files"]["margins"] = "margins.json";
  std::fprintf(stderr, "ftalloc report: margins: %zu vehicle(s) in %.1f s -> margins.json\n", margins.size(),
               SecondsSince(start));
  return {};
}

ProducerResult ProduceRecommendations(const ReportInputs& inputs, const Registry& registry, const std::string& out,
                                      nlohmann::json* manifest) {
  (*manifest)["files"]["recommend"] = nlohmann::json::array();
  const auto start = std::chrono::steady_clock::now();
  std::int64_t total_cases = 0, done_cases = 0;  // healthy and every fault case of each vehicle
  for (const reference::Vehicle& vehicle : inputs.vehicles) total_cases += 1 + vehicle.fault_cases.size();
  ProgressBar bar(total_cases, isatty(STDERR_FILENO), "ftalloc report: recommend ");
  for (const reference::Vehicle& vehicle : inputs.vehicles) {
    reference::RecommendOptions options;
    options.demands_per_set = inputs.recommend_demands;
    options.seed = inputs.seed;
    options.latency_budget_us = inputs.latency_budget_us;
    options.on_fault_case = [&](int, int, const std::string&) { bar.Update(++done_cases); };
    reference::Recommendation recommendation;
    std::string error;
    if (!reference::Recommend(vehicle, options, registry, &recommendation, &error)) {
      return Fail(kExitInvalidInput, "recommend: " + vehicle.name + ": " + error);
    }
    const std::string name = "recommend." + FileSafe(vehicle.name) + ".json";
    ProducerResult written =
        WriteResult(out, name, reference::RecommendationToJson(recommendation, options).dump(1) + "\n");
    if (!written.ok) return written;
    (*manifest)["files"]["recommend"].push_back(name);
  }
  std::fprintf(stderr, "ftalloc report: recommend: %zu vehicle(s), %lld fault case(s) in %.1f s -> recommend.*.json\n",
               inputs.vehicles.size(), static_cast<long long>(done_cases), SecondsSince(start));
  return {};
}

ProducerResult ProduceAccuracy(const ReportInputs& inputs, const Registry& registry, const std::string& out,
                               nlohmann::json* manifest) {
  const auto start = std::chrono::steady_clock::now();
  reference::AccuracyOptions options;
  options.cases_per_family = inputs.accuracy_cases;
  std::vector<reference::AccuracyRow> rows;
  std::string error;
  if (!reference::RunAccuracyStudy(inputs.vehicles, options, registry, &rows, &error)) {
    return Fail(kExitInvalidInput, "accuracy: " + error);
  }
  std::ostringstream csv;
  reference::WriteAccuracyCsv(rows, csv);
  return WriteRows(out, "accuracy", reference::AccuracyToJson(rows, options), csv.str(), rows.size(),
                   SecondsSince(start), manifest);
}

ProducerResult ProduceSimulations(const ReportInputs& inputs, const Registry& registry, const std::string& out,
                                  nlohmann::json* manifest) {
  if (inputs.scenario_files.empty()) {  // not asked for: no simulation/, no claims
    (*manifest)["options"]["figure_scenarios"] = nlohmann::json::array();
    (*manifest)["files"]["scenarios"] = nlohmann::json::array();
    (*manifest)["files"]["claims"] = nullptr;
    std::fprintf(stderr, "ftalloc report: simulate: no scenarios asked for (--scenarios); skipped\n");
    return {};
  }
  std::vector<reference::Scenario> scenarios;
  for (const std::string& file : inputs.scenario_files) {
    reference::Scenario s;
    std::string error;
    if (!reference::LoadScenario(file, registry, &s, &error)) return Fail(kExitInvalidInput, "--scenarios: " + error);
    PrintVehicleWarnings("report", s.vehicle_warnings);
    scenarios.push_back(std::move(s));
  }
  std::vector<std::string> figure_scenarios;
  for (const std::string& name : inputs.figure_scenarios) {
    if (std::any_of(scenarios.begin(), scenarios.end(), [&](const auto& s) { return s.name == name; })) {
      figure_scenarios.push_back(name);
    } else if (inputs.figure_scenarios_given) {
      return Fail(kExitInvalidInput, "--figure-scenarios: '" + name + "' is not one of the simulated scenarios");
    }
  }
  (*manifest)["options"]["figure_scenarios"] = figure_scenarios;
  const std::string directory = (fs::path(out) / "simulation").string();
  std::map<std::string, std::vector<reference::RunOutcome>> all_outcomes;
  nlohmann::json entries = nlohmann::json::array();
  std::size_t total_runs = 0, done_runs = 0;
  for (const auto& s : scenarios) total_runs += s.runs.size();
  const auto start = std::chrono::steady_clock::now();
  ProgressBar bar(static_cast<std::int64_t>(total_runs), isatty(STDERR_FILENO), "ftalloc report: simulate ");
  for (const reference::Scenario& s : scenarios) {
    const bool figure = std::find(figure_scenarios.begin(), figure_scenarios.end(), s.name) != figure_scenarios.end();
    reference::ScenarioProgress progress;
    progress.run_started = [&](std::size_t, std::size_t, const reference::AllocationRun&) {
      bar.Update(static_cast<std::int64_t>(done_runs++));
    };
    std::vector<reference::RunOutcome> outcomes;
    nlohmann::json report;
    std::string error;
    const std::vector<std::string> csv_runs = figure ? inputs.figure_runs : std::vector<std::string>{};
    if (!reference::RunScenario(s, registry, directory, csv_runs, progress, &outcomes, &report, &error)) {
      const bool output = error.rfind("--out", 0) == 0;
      return Fail(output ? kExitInternalFailure : kExitInvalidInput, "simulate: " + s.name + ": " + error);
    }
    entries.push_back({{"name", s.name}, {"description", s.description},
                       {"metrics", "simulation/" + FileSafe(s.name) + ".metrics.json"}, {"figures", figure},
                       {"vehicle_file", fs::absolute(s.vehicle_file).lexically_normal().string()}});
    all_outcomes[s.name] = std::move(outcomes);
  }
  bar.Update(static_cast<std::int64_t>(done_runs));
  (*manifest)["files"]["scenarios"] = entries;
  const std::vector<reference::ClaimVerdict> verdicts = reference::EvaluatePaperClaims(all_outcomes);
  nlohmann::json claims = {{"provenance", reference::Provenance()},
                           {"scenario_files", inputs.scenario_files},
                           {"claims", reference::PaperClaimsToJson(verdicts)}};
  ProducerResult written = WriteResult(out, "claims.json", claims.dump(1) + "\n");
  if (!written.ok) return written;
  written = WriteResult(out, "claims.md",
                        "# The paper's claims against the simulation\n\nGenerated by `ftalloc report` (ftalloc " +
                            reference::Version() + ", commit " + reference::GitCommit() + ", " + reference::Machine() +
                            "); metrics as in simulation/*.metrics.json.\n\n" +
                            reference::PaperClaimsTable(all_outcomes));
  if (!written.ok) return written;
  (*manifest)["files"]["claims"] = "claims.json";
  std::fprintf(stderr, "ftalloc report: simulate: %zu scenario(s), %zu runs in %.1f s -> simulation/, claims.json\n",
               scenarios.size(), total_runs, SecondsSince(start));
  return {};
}

ProducerResult ProduceCampaigns(const ReportInputs& inputs, const Registry&, const std::string& out,
                                nlohmann::json* manifest) {
  nlohmann::json names = nlohmann::json::array();
  for (std::size_t i = 0; i < inputs.campaign_files.size(); ++i) {
    const auto start = std::chrono::steady_clock::now();
    const std::string& file = inputs.campaign_files[i];
    nlohmann::json header;
    reference::CampaignSummary summary;
    std::string error;
    if (!reference::SummariseCampaignFile(file, &header, &summary, &error)) {
      return Fail(kExitInvalidInput, "--campaign: " + error);
    }
    nlohmann::json campaign = header["campaign"];
    nlohmann::json vehicles = nlohmann::json::array();
    for (const nlohmann::json& v : campaign.value("vehicles", nlohmann::json::array())) {
      vehicles.push_back({{"name", v.value("name", "")}});
    }
    campaign["vehicles"] = vehicles;  // names: the matrices are in the campaign file
    const std::int64_t expected =
        campaign["cases"].get<std::int64_t>() * static_cast<std::int64_t>(campaign["allocators"].size());
    const nlohmann::json document = {{"provenance", reference::Provenance()},
                                     {"file", file},
                                     {"campaign", campaign},
                                     {"campaign_provenance", header.value("provenance", nlohmann::json())},
                                     {"records", summary.records()},
                                     {"expected_records", expected},
                                     {"complete", summary.records() == expected},
                                     {"rows", summary.ToJson()}};
    const std::string name = "campaign_" + std::to_string(i) + ".json";
    if (ProducerResult r = WriteResult(out, name, document.dump(1) + '\n'); !r.ok) return r;
    names.push_back(name);
    std::fprintf(stderr, "ftalloc report: campaign %s: %lld record(s) read (%.1f s)\n", file.c_str(),
                 static_cast<long long>(summary.records()), SecondsSince(start));
  }
  (*manifest)["files"]["campaigns"] = names;
  return {};
}

ProducerResult ProduceFootprints(const ReportInputs&, const Registry& registry, const std::string& out,
                                 nlohmann::json* manifest) {
  nlohmann::json rows = nlohmann::json::array();
  for (const RegisteredAllocator& entry : registry.entries()) {
    const auto footprint =
        reference::MeasureFootprint(entry, reference::kFootprintAxes, reference::kFootprintActuators);
    if (!footprint) {
      (*manifest)["files"]["footprints"] = nullptr;  // this build cannot read the heap
      return {};
    }
    rows.push_back({{"allocator", entry.name}, {"allocation_free", entry.traits.allocation_free},
                    {"created_bytes", footprint->created_bytes}, {"sized_bytes", footprint->sized_bytes}});
  }
  const nlohmann::json document = {{"provenance", reference::Provenance()},
                                   {"axes", reference::kFootprintAxes},
                                   {"actuators", reference::kFootprintActuators},
                                   {"rows", rows}};
  if (ProducerResult r = WriteResult(out, "footprints.json", document.dump(1) + '\n'); !r.ok) return r;
  (*manifest)["files"]["footprints"] = "footprints.json";
  std::fprintf(stderr, "ftalloc report: footprints: %zu allocators -> footprints.json\n", rows.size());
  return {};
}

// Measured on the targets, not on this machine (a cross build under QEMU), so copied as shipped.
ProducerResult ProduceDeployment(const ReportInputs&, const Registry&, const std::string& out,
                                 nlohmann::json* manifest) {
  const std::string file = reference::DataDirectory() + "/deployment/cortex_m.json";
  (*manifest)["files"]["deployment"] = nullptr;
  std::error_code ec;
  if (!fs::exists(file, ec)) return {};  // a build without the measurements: no section
  std::string text;
  nlohmann::json document;
  if (ProducerResult r = ReadDeployment(file, &text, &document); !r.ok) return r;
  if (ProducerResult r = WriteResult(out, "deployment.json", text); !r.ok) return r;
  (*manifest)["files"]["deployment"] = "deployment.json";
  (*manifest)["options"]["deployment_file"] = file;
  const std::size_t targets = document.contains("targets") ? document["targets"].size() : 0;
  std::fprintf(stderr, "ftalloc report: deployment: %zu target(s) from %s -> deployment.json\n", targets,
               file.c_str());
  return {};
}

}  // namespace ftalloc::cli
