// The ftalloc command as a user runs it: outputs, exit codes, and errors that name the field.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.h"

namespace {

using namespace ftalloc::cli_test;

std::string WriteProblem(const std::string& name, const std::string& json) {
  const std::string path = TempPath(name + ".json");
  std::ofstream(path) << json;
  return path;
}

const char* kProblem = R"({"B": [[1, 1, 0], [0, 1, 1]], "tau": [0.5, 0.5], "lower": [-1, -1, -1],
                           "upper": [1, 1, 1]})";

TEST(CliList, JsonListsEveryAllocatorWithWhatItSolves) {
  const CommandRun run = Ftalloc("list --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json list = nlohmann::json::parse(run.out);
  ASSERT_TRUE(list.is_array());
  ASSERT_GE(list.size(), 4u);
  for (const auto& entry : list) {
    EXPECT_TRUE(entry["name"].is_string());
    const std::string solves = entry["solves"];
    EXPECT_TRUE(solves == "min-norm" || solves == "wls" || solves == "sls" || solves == "heuristic") << solves;
    EXPECT_TRUE(entry["warm_start"].is_boolean());
    EXPECT_TRUE(entry["allocation_free"].is_boolean());
    const bool prioritized = entry["name"] == "prioritized-allocation" || entry["name"] == "warm-prioritized-allocation";
    EXPECT_EQ(entry["axis_priorities"], prioritized) << entry["name"];
    // The footprint at (6,16), or null where this build cannot read the heap.
    const auto& footprint = entry["footprint"];
    if (footprint.is_null()) continue;
    EXPECT_EQ(footprint["axes"], 6) << entry["name"];
    EXPECT_EQ(footprint["actuators"], 16) << entry["name"];
    EXPECT_GT(footprint["created_bytes"].get<long>(), 0) << entry["name"];
    EXPECT_GE(footprint["sized_bytes"].get<long>(), footprint["created_bytes"].get<long>()) << entry["name"];
  }
}

TEST(CliSolve, SolvesOneProblemIntoOneObject) {
  const CommandRun run = Ftalloc("solve --allocator weighted-pseudo-inverse " + WriteProblem("one", kProblem));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json result = nlohmann::json::parse(run.out);
  ASSERT_TRUE(result.is_object());
  EXPECT_EQ(result["allocator"], "weighted-pseudo-inverse");
  EXPECT_EQ(result["status"], "exact");
  ASSERT_EQ(result["u"].size(), 3u);
  ASSERT_EQ(result["tau_achieved"].size(), 2u);
  EXPECT_NEAR(result["tau_achieved"][0].get<double>(), 0.5, 1e-12);
  EXPECT_TRUE(result["iterations"].is_number_integer());
  EXPECT_TRUE(result["message"].is_string());
}

TEST(CliSolve, ReadsAnArrayFromStandardInputAndAnswersWithAnArray) {
  const std::string input = std::string("[") + kProblem + "," + kProblem + "]";
  const CommandRun run = FtallocWithInput("solve --allocator clipped-pseudo-inverse -", input);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json results = nlohmann::json::parse(run.out);
  ASSERT_TRUE(results.is_array());
  EXPECT_EQ(results.size(), 2u);
}

TEST(CliSolve, UnattainableDemandIsBestEffortAndExitsZero) {
  const CommandRun run = FtallocWithInput("solve -a redistributed-pseudo-inverse -",
                          R"({"B": [[1, 1]], "tau": [5], "lower": [-1, -1], "upper": [1, 1]})");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(nlohmann::json::parse(run.out)["status"], "best-effort");
}

TEST(CliSolve, InvalidProblemExitsTwoNamingTheFieldAndStillAnswersTheOthers) {
  const std::string bad = R"({"B": [[1, 1, 0], [0, 1, 1]], "tau": [0.5, 0.5], "lower": [-1, 2, -1],
                              "upper": [1, 1, 1]})";
  const CommandRun run = FtallocWithInput("solve -a pseudo-inverse -", std::string("[") + kProblem + "," + bad + "]");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("problems[1]"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("lower[1] = 2 > upper[1] = 1"), std::string::npos) << run.err;
  const nlohmann::json results = nlohmann::json::parse(run.out);
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0]["status"], "exact");
  EXPECT_EQ(results[1]["status"], "invalid-input");
  EXPECT_TRUE(results[1]["u"].is_null());
}

// The previous command 0.9 and a rate of 2/s over 0.05 s allow [0.8, 1.0] for actuator 0.
TEST(CliSolve, RateLimitsBoundTheCommandsAndBadOnesAreNamed) {
  const std::string limited = R"({"B": [[1, 1, 0], [0, 1, 1]], "tau": [-0.5, 0.5], "lower": [-1, -1, -1],
      "upper": [1, 1, 1], "rate_limit": [2, "inf", null], "previous_command": [0.9, 0, 0], "cycle_time": 0.05})";
  CommandRun run = FtallocWithInput("solve -a svd-pseudo-inverse -", limited);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json result = nlohmann::json::parse(run.out);
  EXPECT_GE(result["u"][0].get<double>(), 0.8 - 1e-12);
  EXPECT_LE(result["u"][0].get<double>(), 1.0);
  nlohmann::json bad = nlohmann::json::parse(limited);
  bad["cycle_time"] = 0;
  run = FtallocWithInput("solve -a svd-pseudo-inverse -", bad.dump());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("cycle_time = 0"), std::string::npos) << run.err;
}

TEST(CliAccuracy, WritesTheTableCsvAndJsonWithProvenance) {
  const std::string json = TempPath("accuracy.json"), csv = TempPath("accuracy.csv");
  const CommandRun run = Ftalloc("accuracy --cases 2 --repeats 2 --allocator svd-pseudo-inverse "
                                 "--allocator cholesky-pseudo-inverse-f32 --json " + json + " --csv " + csv);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("| kappa=1e4 (6x12) |"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("cholesky-pseudo-inverse-f32"), std::string::npos);
  std::ifstream file(json);
  const nlohmann::json j = nlohmann::json::parse(file);
  EXPECT_TRUE(j.contains("provenance"));
  EXPECT_EQ(j["rows"][0]["allocator"], "svd-pseudo-inverse");
  EXPECT_LT(j["rows"][0]["error_max"].get<double>(), 1e-12);  // κ = 1, double
  EXPECT_NE(ReadAll(csv).find("family,allocator,cases"), std::string::npos);
  EXPECT_EQ(Ftalloc("accuracy --allocator nope").exit_code, 2);
}

TEST(CliSolve, MalformedJsonExitsTwoAndSaysSo) {
  const CommandRun run = FtallocWithInput("solve -a pseudo-inverse -", "{\"B\": [[1, 2]");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("malformed JSON"), std::string::npos) << run.err;
  EXPECT_TRUE(run.out.empty());
}

TEST(CliSolve, WrongTypeNamesTheField) {
  const CommandRun run = FtallocWithInput("solve -a pseudo-inverse -",
                          R"({"B": [[1, 1]], "tau": ["x"], "lower": [-1, -1], "upper": [1, 1]})");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("problem.tau[0]"), std::string::npos) << run.err;
}

TEST(CliSolve, AllActuatorsFailedIsInvalidInput) {
  const CommandRun run = FtallocWithInput("solve -a weighted-pseudo-inverse -",
                          R"({"B": [[1, 1]], "tau": [1], "lower": [-1, -1], "upper": [1, 1],
                              "health": [{"effectiveness": 0}, {"effectiveness": 0}]})");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("health: all 2 actuators failed"), std::string::npos) << run.err;
}

TEST(CliSolve, UnknownAllocatorAndMissingFileExitTwo) {
  CommandRun run = Ftalloc("solve -a no-such-allocator " + WriteProblem("two", kProblem));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("no-such-allocator"), std::string::npos) << run.err;
  run = Ftalloc("solve -a pseudo-inverse /nonexistent/problem.json");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("cannot open"), std::string::npos) << run.err;
}

TEST(CliSolve, HelpDocumentsTheFormatAndExitCodes) {
  const CommandRun run = Ftalloc("solve --help");
  EXPECT_EQ(run.exit_code, 0);
  for (const char* word : {"tau", "lower", "actuator_weights", "demand_weights", "gamma", "health", "best-effort",
                           "Exit status"}) {
    EXPECT_NE(run.out.find(word), std::string::npos) << word;
  }
}

TEST(CliCommand, NoSubcommandOrUnknownOptionExitsTwo) {
  EXPECT_EQ(Ftalloc("").exit_code, 2);
  EXPECT_EQ(Ftalloc("solve --no-such-option").exit_code, 2);
}

TEST(CliCompare, WritesRowsWithProvenanceAndNoBoundViolations) {
  const std::string json = TempPath("compare.json"), csv = TempPath("compare.csv");
  const CommandRun run = Ftalloc("compare --demands 3 --json " + json + " --csv " + csv);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("redistributed-pseudo-inverse"), std::string::npos);
  const nlohmann::json result = nlohmann::json::parse(ReadAll(json));
  EXPECT_TRUE(result["provenance"]["git_commit"].is_string());
  EXPECT_TRUE(result["provenance"]["machine"].is_string());
  ASSERT_FALSE(result["rows"].empty());
  for (const auto& row : result["rows"]) EXPECT_EQ(row["bound_violations"], 0) << row.dump();
  EXPECT_NE(ReadAll(csv).find("vehicle,fault_case"), std::string::npos);
}

TEST(CliCompare, UnknownAllocatorExitsTwo) {
  const CommandRun run = Ftalloc("compare --demands 2 --allocators pseudo-inverse,bogus");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("bogus"), std::string::npos) << run.err;
}

}  // namespace
