// ftalloc report: runs the result producers (report_producers.h) into one directory, records what
// it ran in report_inputs.json, then has scripts/report/make_report.py draw report.html,
// report.md and the figures from those files alone.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.h"
#include "option_checks.h"
#include "ftalloc/reference/build_info.h"
#include "ftalloc/reference/output_file.h"
#include "report_producers.h"
#include "vehicle_arguments.h"

namespace ftalloc::cli {
namespace {

namespace fs = std::filesystem;

// The paper's fault scenarios and its five variants (Section 5), drawn as its Figures 5–13 draw them.
const std::vector<std::string> kPaperFigureScenarios = {"thruster_abrupt", "thruster_slow", "rudder_abrupt"};
const std::vector<std::string> kPaperFigureRuns = {"no-ft", "pi-unconstrained", "pi-constrained", "pi-qp",
                                                   "pi-qp-smc"};

struct ReportArguments {
  std::string out = "reports/out";
  VehicleArguments vehicles;
  bool vehicles_given = false;              // --vehicle or --vehicles on the command line
  std::vector<std::string> scenario_files;  // default: every data/scenarios/*.json unless vehicles_given
  std::vector<std::string> figure_scenarios;
  bool figure_scenarios_given = false;
  std::string bench_json;
  std::string python = "/usr/bin/python3";
  std::string generator = std::string(FTALLOC_SOURCE_DIR) + "/scripts/report/make_report.py";
  ReportInputs inputs;
  std::vector<std::string> command_line;
};

std::vector<std::string> ShippedScenarios() {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(reference::DataDirectory() + "/scenarios", ec)) {
    if (entry.path().extension() == ".json") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Runs argv without a shell; returns its exit status (127 when it cannot be started, 128+signal).
int RunProcess(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::cout.flush();
  const pid_t pid = fork();
  if (pid < 0) return 127;
  if (pid == 0) {
    execv(args[0], args.data());
    std::fprintf(stderr, "ftalloc report: cannot run %s: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return 127;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

// What the page says of each vehicle: its name, axes, actuators and fault cases.
nlohmann::json VehiclesToJson(const std::vector<reference::Vehicle>& vehicles) {
  nlohmann::json list = nlohmann::json::array();
  for (const reference::Vehicle& v : vehicles) {
    nlohmann::json axes = nlohmann::json::array(), actuators = nlohmann::json::array(),
                   fault_cases = nlohmann::json::array();
    for (reference::Axis axis : v.axes) axes.push_back(reference::AxisName(axis));
    for (const reference::Actuator& actuator : v.actuators) actuators.push_back(actuator.name);
    for (const reference::FaultCase& c : v.fault_cases) fault_cases.push_back(c.name);
    list.push_back({{"name", v.name}, {"description", v.description}, {"axes", axes}, {"actuators", actuators},
                    {"fault_cases", fault_cases}});
  }
  return list;
}

int Invalid(const std::string& message) {
  std::cerr << "ftalloc report: " << message << '\n';
  return kExitInvalidInput;
}

int Internal(const std::string& message) {
  std::cerr << "ftalloc report: " << message << '\n';
  return kExitInternalFailure;
}

// The paper's closed-loop scenarios simulate its AUV: with --vehicle or --vehicles they run only
// when named with --scenarios.
int ChooseScenarios(ReportArguments& a) {
  if (!a.scenario_files.empty()) {
    a.inputs.scenario_files = a.scenario_files;
  } else if (!a.vehicles_given) {
    a.inputs.scenario_files = ShippedScenarios();
    if (a.inputs.scenario_files.empty()) return Invalid("--scenarios: no scenario files in " + reference::DataDirectory() + "/scenarios");
  } else if (a.figure_scenarios_given) {
    return Invalid("--figure-scenarios: no scenarios are simulated (with --vehicle or --vehicles, name them with --scenarios)");
  }
  return kExitOk;
}

int RunReport(ReportArguments& a) {
  const auto start = std::chrono::steady_clock::now();
  if (access(a.python.c_str(), X_OK) != 0) {
    return Invalid("--python: " + a.python + " is not an executable file (install python3-matplotlib: scripts/setup.sh)");
  }
  if (!fs::is_regular_file(a.generator)) return Invalid("--generator: " + a.generator + " is not a file");
  if (!a.bench_json.empty() && !fs::is_regular_file(a.bench_json)) {
    return Invalid("--bench-json: " + a.bench_json + " is not a file");
  }
  if (int code = LoadVehicleArguments("report", a.vehicles, &a.inputs.vehicles); code != kExitOk) return code;
  if (int code = ChooseScenarios(a); code != kExitOk) return code;
  a.inputs.figure_runs = kPaperFigureRuns;
  a.inputs.figure_scenarios_given = a.figure_scenarios_given;
  a.inputs.figure_scenarios = a.figure_scenarios_given ? a.figure_scenarios : kPaperFigureScenarios;

  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (ec) return Internal("--out: cannot create " + a.out + ": " + ec.message());
  // An earlier page must not outlive a failed run and pass for this one's.
  for (const char* old : {"report.html", "report.md", "report_inputs.json"}) fs::remove(fs::path(a.out) / old, ec);

  nlohmann::json manifest = {{"format", "ftalloc-report-inputs/1"},
                             {"provenance", reference::Provenance()},
                             {"command", a.command_line},
                             {"options",
                              {{"compare_demands", a.inputs.compare_demands},
                               {"margin_demands", a.inputs.margin_demands},
                               {"recommend_demands", a.inputs.recommend_demands},
                               {"accuracy_cases", a.inputs.accuracy_cases},
                               {"seed", a.inputs.seed},
                               {"latency_budget_us", a.inputs.latency_budget_us},
                               {"figure_scenarios", a.inputs.figure_scenarios},
                               {"figure_runs", a.inputs.figure_runs},
                               {"scenario_files", a.inputs.scenario_files},
                               {"campaign_files", a.inputs.campaign_files}}},
                             {"vehicles", VehiclesToJson(a.inputs.vehicles)},
                             {"files", nlohmann::json::object()}};
  const Registry& registry = Registry::Global();
  // The shipped deployment file, campaign files and scenarios first: a bad one fails before
  // minutes of other work.
  for (auto produce : {ProduceDeployment, ProduceCampaigns, ProduceSimulations, ProduceComparison, ProduceMargins,
                       ProduceRecommendations, ProduceAccuracy, ProduceFootprints}) {
    const ProducerResult result = produce(a.inputs, registry, a.out, &manifest);
    if (!result.ok) {
      std::cerr << "ftalloc report: " << result.error << '\n';
      return result.exit_code;
    }
  }
  manifest["files"]["bench"] = nullptr;
  if (!a.bench_json.empty()) {  // copied beside the other results, so the page's sources sit together
    const fs::path copy = fs::path(a.out) / "bench.json";
    if (!fs::exists(copy) || !fs::equivalent(a.bench_json, copy)) {
      fs::copy_file(a.bench_json, copy, fs::copy_options::overwrite_existing, ec);
      if (ec) return Internal("--bench-json: cannot copy to " + copy.string() + ": " + ec.message());
    }
    manifest["files"]["bench"] = "bench.json";
    manifest["options"]["bench_json"] = a.bench_json;
  }
  if (std::string error;
      !reference::WriteOutputFile((fs::path(a.out) / "report_inputs.json").string(), manifest.dump(2) + '\n', &error)) {
    return Internal("--out: " + error);
  }
  std::fprintf(stderr, "ftalloc report: drawing the page with %s\n", a.generator.c_str());
  const int code = RunProcess({a.python, a.generator, a.out});
  if (code != 0) {
    std::cerr << "ftalloc report: the generator " << a.generator << " failed (exit " << code
              << "); no report written\n";
    return code == kExitInvalidInput ? kExitInvalidInput : kExitInternalFailure;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "wrote " << (fs::path(a.out) / "report.html").string() << " and report.md (" << static_cast<int>(seconds)
            << " s)\n";
  return kExitOk;
}

}  // namespace

void AddReportCommand(CLI::App& app, int* exit_code, int argc, char** argv) {
  auto a = std::make_shared<ReportArguments>();
  for (int i = 0; i < argc; ++i) a->command_line.emplace_back(argv[i]);
  CLI::App* report = app.add_subcommand(
      "report",
      "Run compare, margins, recommend (per vehicle) and the pseudo-inverse accuracy study on the vehicles\n"
      "(default: the shipped ones) and the closed-loop scenarios with the paper's claims (default: the paper's,\n"
      "data/scenarios/*.json; with --vehicle or --vehicles only those given with --scenarios), write their\n"
      "result files (JSON with provenance, CSV time series of the figure runs) into --out, then draw\n"
      "report.html, report.md and the figures from those files (scripts/report/make_report.py, matplotlib).\n"
      "Progress on standard error. Exit 2 on bad arguments or inputs, 1 when a result cannot be written or\n"
      "the generator fails; no page is left behind on failure.");
  report->add_option("--out", a->out, "Output directory")->capture_default_str();
  AddVehicleOptions(report, &a->vehicles);
  AddPriorityOption(report, &a->vehicles.priorities);
  report->add_option("--scenarios", a->scenario_files,
                     "Closed-loop scenario files to simulate, with the paper's claims (default: data/scenarios/*.json,\n"
                     "the paper's AUV, when neither --vehicle nor --vehicles is given; none otherwise)")
      ->check(CLI::ExistingFile);
  report->add_option("--figure-scenarios", a->figure_scenarios,
                     "Scenarios drawn as figures, by name (comma-separated; default: thruster_abrupt,\n"
                     "thruster_slow, rudder_abrupt among those simulated)")
      ->delimiter(',')
      ->each([a](const std::string&) { a->figure_scenarios_given = true; });
  report->add_option("--compare-demands", a->inputs.compare_demands, "compare: demands per set")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  report->add_option("--margin-demands", a->inputs.margin_demands, "margins: demands per healthy set")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  report->add_option("--recommend-demands", a->inputs.recommend_demands, "recommend: demands per fault case and kind")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  report->add_option("--accuracy-cases", a->inputs.accuracy_cases,
                     "accuracy: seeds per conditioned family and demands per vehicle case")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  report->add_option("--seed", a->inputs.seed, "Seed of every demand set")->capture_default_str()->check(kSeed);
  report->add_option("--latency-budget-us", a->inputs.latency_budget_us, "recommend: p99 latency budget, µs")
      ->capture_default_str()
      ->check(kPositiveFinite);
  report->add_option("--bench-json", a->bench_json,
                     "A bench/allocator_latency JSON run (e.g. --ftalloc_mode=short --benchmark_out=F): its\n"
                     "latency percentiles and tables go into the page (default: none; compare's timings)");
  report->add_option("--campaign", a->inputs.campaign_files,
                     "A campaign file (`ftalloc campaign` shard or merge, plain or zstd): its summary per\n"
                     "allocator and demand kind goes into the page; repeatable")
      ->check(CLI::ExistingFile);
  report->add_option("--python", a->python, "Python with matplotlib")->capture_default_str();
  report->add_option("--generator", a->generator, "The page generator")->capture_default_str();
  report->callback([a, exit_code, report] {
    a->vehicles_given = report->count("--vehicle") + report->count("--vehicles") > 0;
    *exit_code = RunReport(*a);
  });
}

}  // namespace ftalloc::cli
