// Every command on every vehicle of data/vehicles/library and data/vehicles/examples, and on each
// PX4 airframe of data/vehicles/px4 as `vehicle import --px4` writes it: compare, margins,
// recommend, campaign and (library and imported vehicles) report, each with a few demands, exit 0
// and an output that names the vehicle; the report is that vehicle's, without the paper's
// closed loop.
// One ctest per vehicle file (gtest_discover_tests), so ctest -j runs them side by side.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <ostream>
#include <set>
#include <sstream>

#include "cli_runner.h"

namespace ftalloc::cli_test {
namespace {

namespace fs = std::filesystem;

struct VehicleFile {
  std::string kind;  // "library", "examples" or "px4" (a parameter file, imported first)
  std::string path;
};

std::vector<VehicleFile> VehicleFiles(const std::vector<std::string>& kinds) {
  std::vector<VehicleFile> files;
  for (const std::string& kind : kinds) {
    std::vector<std::string> paths;
    for (const auto& entry : fs::directory_iterator(std::string(FTALLOC_DATA_DIR) + "/vehicles/" + kind)) {
      const std::string extension = entry.path().extension().string();
      const bool wanted = kind == "px4" ? extension == ".params" || extension == ".sh" : extension == ".json";
      if (wanted) paths.push_back(entry.path().string());
    }
    std::sort(paths.begin(), paths.end());
    for (const std::string& path : paths) files.push_back({kind, path});
  }
  return files;
}

void PrintTo(const VehicleFile& file, std::ostream* out) { *out << file.path; }

std::string TestName(const ::testing::TestParamInfo<VehicleFile>& info) {
  return info.param.kind + "_" + fs::path(info.param.path).stem().string();
}

class EveryVehicle : public ::testing::TestWithParam<VehicleFile> {
 protected:
  void SetUp() override {
    std::string path = GetParam().path;
    if (GetParam().kind == "px4") {
      path = TempPath(fs::path(path).stem().string() + ".imported.json");
      const CommandRun run = Ftalloc("vehicle import --px4 " + GetParam().path + " -o " + path);
      ASSERT_EQ(run.exit_code, 0) << run.err;
    }
    name_ = nlohmann::json::parse(ReadAll(path))["name"].get<std::string>();
    vehicle_ = " --vehicle " + path;
  }
  // The run succeeded without a loader warning (the shipped files have none).
  void ExpectClean(const CommandRun& run, const std::string& command) {
    EXPECT_EQ(run.exit_code, 0) << command << ": " << run.err;
    EXPECT_EQ(run.err.find("warning"), std::string::npos) << command << ": " << run.err;
  }
  std::string name_, vehicle_;
};

TEST_P(EveryVehicle, CompareMarginsRecommendAndCampaignRunAndNameIt) {
  const std::string json = TempPath("out.json");
  CommandRun run = Ftalloc("compare --demands 2 --json " + json + vehicle_);
  ExpectClean(run, "compare");
  EXPECT_NE(run.out.find(name_), std::string::npos) << run.out;
  EXPECT_EQ(nlohmann::json::parse(ReadAll(json))["vehicles"], nlohmann::json::array({name_}));

  run = Ftalloc("margins --demands 4 --json " + json + vehicle_);
  ExpectClean(run, "margins");
  EXPECT_NE(run.out.find(name_), std::string::npos) << run.out;
  const nlohmann::json margins = nlohmann::json::parse(ReadAll(json))["vehicles"][0];
  EXPECT_EQ(margins["vehicle"], name_);
  EXPECT_FALSE(margins["cases"][0]["axes"].empty());

  run = Ftalloc("recommend --demands 2 --latency-budget-us 1e9 --json " + json + vehicle_);
  ExpectClean(run, "recommend");
  EXPECT_NE(run.out.find("vehicle " + name_), std::string::npos) << run.out;
  const nlohmann::json ranking = nlohmann::json::parse(ReadAll(json));
  EXPECT_EQ(ranking["vehicle"], name_);
  EXPECT_FALSE(ranking["ranking"].empty());

  const std::string lines = TempPath("campaign.jsonl");
  fs::remove(lines);
  run = Ftalloc("campaign --cases 3 --allocators active-set-sls,pseudo-inverse -o " + lines + vehicle_);
  ExpectClean(run, "campaign");
  std::istringstream records(ReadAll(lines));
  EXPECT_NE(run.out.find("vehicle(s) " + name_ + ";"), std::string::npos) << run.out;
  std::string line;
  std::set<int> cases;
  while (std::getline(records, line)) {
    const nlohmann::json value = nlohmann::json::parse(line);
    if (value["type"] == "header") EXPECT_EQ(value["campaign"]["vehicles"][0]["name"], name_) << line;
    if (value["type"] == "case") {
      cases.insert(value["case"].get<int>());
      EXPECT_EQ(value["vehicle"], name_) << line;
    }
  }
  EXPECT_EQ(cases, (std::set<int>{0, 1, 2}));
}

class LibraryVehicle : public EveryVehicle {};

TEST_P(LibraryVehicle, ReportShowsThisVehicleAndLeavesThePaperClosedLoopOut) {
  const std::string out = TempPath("report");
  fs::remove_all(out);
  const CommandRun run = Ftalloc("report --compare-demands 2 --margin-demands 4 --recommend-demands 2"
                                 " --accuracy-cases 1 --latency-budget-us 1e9 --out " + out + vehicle_);
  ExpectClean(run, "report");
  const std::string html = ReadAll(out + "/report.html");
  ASSERT_FALSE(html.empty()) << run.err;
  EXPECT_NE(html.find("<title>ftalloc report: fault-tolerant control allocation for " + name_ + "</title>"),
            std::string::npos);
  for (const std::string& id : std::vector<std::string>{"vehicles", "selection-" + name_, "margins-" + name_, "allocation-error", "accuracy"}) {
    EXPECT_NE(html.find("<table id=\"" + id + "\""), std::string::npos) << id;
  }
  EXPECT_NE(html.find("Closed-loop scenarios: not run"), std::string::npos);
  EXPECT_NE(html.find("--scenarios"), std::string::npos);
  for (const std::string absent : {"paper-auv", "REMUS", "id=\"claims\"", "paper-claims", "<h2 id=\"scenarios\">The"}) {
    EXPECT_EQ(html.find(absent), std::string::npos) << absent;
  }
  EXPECT_FALSE(fs::exists(out + "/simulation"));
  EXPECT_FALSE(fs::exists(out + "/claims.json"));
  const nlohmann::json manifest = nlohmann::json::parse(ReadAll(out + "/report_inputs.json"));
  EXPECT_EQ(manifest["vehicles"][0]["name"], name_);
  EXPECT_TRUE(manifest["files"]["scenarios"].empty());
  EXPECT_TRUE(manifest["files"]["claims"].is_null());
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Files, EveryVehicle, ::testing::ValuesIn(VehicleFiles({"library", "examples", "px4"})),
                         TestName);
INSTANTIATE_TEST_SUITE_P(Files, LibraryVehicle, ::testing::ValuesIn(VehicleFiles({"library", "px4"})), TestName);

// With --vehicle or --vehicles, the closed loop runs only when named: --scenarios brings it back;
// drawing figure scenarios with none simulated is refused. Without either, the paper's run.
TEST(CliReportOnAVehicle, ScenariosRunOnlyWhenAskedFor) {
  const std::string out = TempPath("asked");
  const std::string fast = " --compare-demands 1 --margin-demands 2 --recommend-demands 1 --accuracy-cases 1"
                           " --latency-budget-us 1e9 --out " + out + " --vehicle " + Vehicle("bluerov2_heavy");
  CommandRun run = Ftalloc("report" + fast + " --figure-scenarios thruster_abrupt");
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("--figure-scenarios: no scenarios are simulated"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("--scenarios"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(out + "/report.html"));
  run = Ftalloc("report --out " + out + " --vehicles " + std::string(FTALLOC_DATA_DIR) +
                "/vehicles/library --figure-scenarios thruster_abrupt");
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("--figure-scenarios: no scenarios are simulated"), std::string::npos) << run.err;
  // Without --vehicle/--vehicles the paper's scenarios are loaded (and refused here before any run).
  run = Ftalloc("report --out " + out + " --figure-scenarios no_such_scenario");
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("'no_such_scenario' is not one of the simulated scenarios"), std::string::npos) << run.err;

  nlohmann::json scenario =
      nlohmann::json::parse(ReadAll(std::string(FTALLOC_SOURCE_DIR) + "/cli/tests/data/report_thruster_abrupt.json"));
  scenario["name"] = "tiny";  // not a figure scenario: metrics only
  scenario["vehicle"] = Vehicle("paper_auv");
  scenario["duration"] = 5.0;
  scenario["faults"][0]["start"] = 3.0;
  scenario["runs"] = nlohmann::json::array({scenario["runs"][3]});
  const std::string file = TempPath("tiny.json");
  WriteAll(file, scenario.dump());
  run = Ftalloc("report" + fast + " --scenarios " + file);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // Not a terminal: one line per stage, no progress bar.
  EXPECT_EQ(run.err.find('\r'), std::string::npos) << run.err;
  for (const std::string stage : {"simulate: 1 scenario(s), 1 runs in", "compare: ", "margins: 1 vehicle(s)",
                                  "recommend: 1 vehicle(s), ", "accuracy: "}) {
    const std::size_t first = run.err.find("ftalloc report: " + stage);
    EXPECT_NE(first, std::string::npos) << stage << "\n" << run.err;
    EXPECT_EQ(run.err.find("ftalloc report: " + stage.substr(0, stage.find(':')), first + 1), std::string::npos)
        << stage << " more than once:\n" << run.err;
  }
  const std::string html = ReadAll(out + "/report.html");
  EXPECT_NE(html.find("<table id=\"paper-claims\""), std::string::npos);
  EXPECT_NE(html.find("Simulated: tiny; none is drawn"), std::string::npos);
  EXPECT_TRUE(fs::exists(out + "/simulation/tiny.metrics.json"));
  fs::remove_all(out);
}

}  // namespace
}  // namespace ftalloc::cli_test
