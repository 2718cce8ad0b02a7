// `ftalloc simulate` as a user runs it: exit codes, outputs with provenance, errors naming the field.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

struct CommandRun {
  int exit_code = -1;
  std::string out, err;
};

std::string TempPath(const std::string& name) {
  return std::string(::testing::TempDir()) + "/ftalloc_simulate_" + std::to_string(getpid()) + "_" + name;
}

std::string ReadAll(const std::string& path) {
  std::ifstream file(path);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

CommandRun Ftalloc(const std::string& arguments) {
  const std::string out = TempPath("stdout"), err = TempPath("stderr");
  const std::string command = std::string(FTALLOC_BINARY) + " " + arguments + " >" + out + " 2>" + err;
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadAll(out), ReadAll(err)};
}

nlohmann::json ShortScenario() {
  return nlohmann::json::parse(R"({
    "name": "cli-short", "vehicle": ")" + std::string(FTALLOC_DATA_DIR) + R"(/vehicles/paper_auv.json",
    "duration": 20, "control_period": 0.05, "integration_step": 0.01, "settle_time": 2,
    "initial": {"u": 1.0, "z": 5.0},
    "faults": [{"actuator": "stern-port", "profile": "abrupt", "start": 10, "effectiveness": 0.0}],
    "runs": [{"name": "pi-qp", "controller": "ts-fuzzy", "allocator": "pseudo-inverse-qp"},
             {"name": "smc", "controller": "sliding-mode", "allocator": "active-set-wls"}]
  })");
}

std::string Write(const std::string& name, const nlohmann::json& j) {
  const std::string path = TempPath(name);
  std::ofstream(path) << j.dump(2);
  return path;
}

TEST(CliSimulate, WritesMetricsWithProvenanceAndOneCsvPerRun) {
  const std::string dir = TempPath("out");
  const CommandRun run = Ftalloc("simulate --quiet --out " + dir + " " + Write("ok.json", ShortScenario()));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("pi-qp"), std::string::npos) << run.out;
  const nlohmann::json report = nlohmann::json::parse(ReadAll(dir + "/cli-short.metrics.json"));
  EXPECT_TRUE(report["provenance"].contains("git_commit"));
  EXPECT_TRUE(report["provenance"].contains("machine"));
  EXPECT_EQ(report["input"]["name"], "cli-short");
  ASSERT_EQ(report["runs"].size(), 2u);
  EXPECT_TRUE(report["controllers"]["ts-fuzzy"]["certificate"]["feasible"].get<bool>());
  for (const auto& r : report["runs"]) {
    EXPECT_TRUE(r["metrics"]["allocation_error_rms"].is_number());
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + r["time_series"].get<std::string>()));
  }
  std::filesystem::remove_all(dir);
}

TEST(CliSimulate, BadScenarioExitsTwoAndNamesTheField) {
  nlohmann::json j = ShortScenario();
  j["runs"][1]["allocator"] = "no-such-allocator";
  const CommandRun run = Ftalloc("simulate --quiet " + Write("bad.json", j));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("runs[1].allocator"), std::string::npos) << run.err;
}

TEST(CliSimulate, PrintsTheVehicleLoadersWarningsAndRuns) {
  nlohmann::json vehicle = nlohmann::json::parse(ReadAll(std::string(FTALLOC_DATA_DIR) + "/vehicles/paper_auv.json"));
  nlohmann::json spare = vehicle["actuators"][4];  // a rudder fin that lifts nothing: a zero column of B
  spare["name"] = "spare-fin";
  spare["lift_coefficient"] = 0.0;
  vehicle["actuators"].push_back(spare);
  vehicle["fault_cases"] = nlohmann::json::array();
  nlohmann::json j = ShortScenario();
  j["vehicle"] = Write("spare_fin_vehicle.json", vehicle);
  j["duration"] = 4.0;
  j["faults"][0]["start"] = 3.0;
  const CommandRun run = Ftalloc("simulate --quiet " + Write("spare_fin.json", j));
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("ftalloc simulate: warning: "), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("actuator \"spare-fin\": its column of B is zero"), std::string::npos) << run.err;
}

TEST(CliSimulate, MissingFileAndMalformedJsonExitTwo) {
  EXPECT_EQ(Ftalloc("simulate /nonexistent/scenario.json").exit_code, 2);
  const std::string path = TempPath("malformed.json");
  std::ofstream(path) << "{\"name\": ";
  const CommandRun run = Ftalloc("simulate --quiet " + path);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("malformed"), std::string::npos) << run.err;
}

}  // namespace
