// --faults all-single / all-pairs and --max-fault-cases on margins, recommend, compare and
// campaign; and
// margins, recommend and compare on a library vehicle (data/vehicles/library).
#include <gtest/gtest.h>

#include <set>
#include <sstream>

#include "cli_runner.h"

namespace ftalloc::cli_test {
namespace {

std::string Library(const std::string& name) {
  return std::string(FTALLOC_DATA_DIR) + "/vehicles/library/" + name + ".json";
}

std::vector<std::string> CaseNames(const nlohmann::json& cases) {
  std::vector<std::string> names;
  for (const nlohmann::json& c : cases) names.push_back(c["fault_case"]);
  return names;
}

TEST(CliGeneratedFaults, MarginsAllSingleReplacesTheFilesCases) {
  const std::string json = TempPath("margins.json");
  const CommandRun run =
      Ftalloc("margins --vehicle " + Library("quadrotor_x") + " --faults all-single --demands 10 --json " + json);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(run.err.empty()) << run.err;
  const nlohmann::json cases = nlohmann::json::parse(ReadAll(json))["vehicles"][0]["cases"];
  EXPECT_EQ(CaseNames(cases), (std::vector<std::string>{"healthy", "m1-failed", "m2-failed", "m3-failed", "m4-failed"}));
  EXPECT_EQ(run.out.find("m1 at 50 % effectiveness"), std::string::npos) << "the file's own cases are replaced";
}

// Survivable: after any one motor, the hexarotor still holds its weight (2.5 kg, 24.5 N) with
// zero roll, pitch and yaw moments (the pure Z margin).
TEST(CliGeneratedFaults, HexarotorHoversAfterEverySingleMotorFailure) {
  const std::string json = TempPath("hexarotor.json");
  const CommandRun run =
      Ftalloc("margins --vehicle " + Library("hexarotor_x") + " --faults all-single --demands 10 --json " + json);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json cases = nlohmann::json::parse(ReadAll(json))["vehicles"][0]["cases"];
  ASSERT_EQ(cases.size(), 7u);
  for (const nlohmann::json& c : cases) {
    ASSERT_EQ(c["axes"][0]["axis"], "Z");
    EXPECT_LT(c["axes"][0]["pure_min"].get<double>(), -24.5) << c["fault_case"];
  }
}

TEST(CliGeneratedFaults, RecommendAllPairsOnTheOctorotorAssessesOnePlusEightPlusTwentyEight) {
  const std::string json = TempPath("recommend.json");
  const CommandRun run = Ftalloc("recommend --vehicle " + Library("octorotor_coaxial") +
                                 " --faults all-pairs --demands 3 --allocators active-set-sls --json " + json);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("37 fault case(s)"), std::string::npos) << run.out;
  const nlohmann::json out = nlohmann::json::parse(ReadAll(json));
  const auto& names = out["fault_cases"];
  ASSERT_EQ(names.size(), 37u);
  EXPECT_EQ(names[0], "healthy");
  EXPECT_EQ(names[3], "m3-failed");
  EXPECT_EQ(names[9], "m1-and-m2-failed");
  EXPECT_EQ(names[36], "m7-and-m8-failed");
  EXPECT_NE(run.err.find("fault case 1/37 done: healthy ("), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("fault case 10/37 done: m1-and-m2-failed ("), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("fault case 37/37 done: m7-and-m8-failed ("), std::string::npos) << run.err;
}

TEST(CliGeneratedFaults, CompareAllSingleRunsHealthyAndEveryFailure) {
  const std::string json = TempPath("compare.json");
  const CommandRun run = Ftalloc("compare --vehicle " + Library("quadrotor_x") +
                                 " --faults all-single --demands 2 --allocators active-set-sls --json " + json);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json out = nlohmann::json::parse(ReadAll(json));
  std::set<std::string> cases;
  for (const nlohmann::json& row : out["rows"]) cases.insert(row["fault_case"]);
  EXPECT_EQ(cases, (std::set<std::string>{"healthy", "m1-failed", "m2-failed", "m3-failed", "m4-failed"}));
}

TEST(CliGeneratedFaults, CampaignDrawsOneGeneratedFailurePerCase) {
  const std::string out = TempPath("campaign.jsonl");
  std::remove(out.c_str());
  const CommandRun run = Ftalloc("campaign --vehicle " + Library("hexarotor_x") +
                                 " --faults all-single --cases 12 --allocators active-set-sls -o " + out);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::istringstream lines(ReadAll(out));
  std::string line;
  int records = 0;
  while (std::getline(lines, line)) {
    const nlohmann::json value = nlohmann::json::parse(line);
    if (value["type"] == "header") {
      EXPECT_EQ(value["campaign"]["draw_fault_cases"], true);
      EXPECT_EQ(value["campaign"]["vehicles"][0]["fault_cases"].size(), 6u);
      continue;
    }
    if (value["type"] != "case") continue;
    ++records;
    const std::string name = value["fault_case"];
    ASSERT_EQ(name.size(), std::string("m1-failed").size()) << name;
    const int failed = name[1] - '1';
    for (int j = 0; j < 6; ++j) EXPECT_EQ(value["health"][j]["effectiveness"], j == failed ? 0.0 : 1.0) << name;
  }
  EXPECT_EQ(records, 12);
}

TEST(CliGeneratedFaults, BadKindAndTooManyCasesExitTwoNamingTheOption) {
  for (const std::string command :
       {"margins --vehicle ", "compare --vehicle ", "campaign --cases 2 -o /dev/null --vehicle "}) {
    const CommandRun bad = Ftalloc(command + Library("quadrotor_x") + " --faults all-triples");
    EXPECT_EQ(bad.exit_code, 2) << command;
    EXPECT_NE(bad.err.find("--faults: expected all-single or all-pairs"), std::string::npos) << bad.err;
    const CommandRun many = Ftalloc(command + Library("quadrotor_x") + " --faults all-pairs --max-fault-cases 9");
    EXPECT_EQ(many.exit_code, 2) << command;
    EXPECT_NE(many.err.find("all-pairs gives 10 fault cases, more than --max-fault-cases 9"), std::string::npos)
        << many.err;
  }
  const CommandRun mixed =
      Ftalloc("recommend --vehicle " + Library("quadrotor_x") + " --faults all-single --faults healthy");
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_NE(mixed.err.find("given alone"), std::string::npos) << mixed.err;
  const CommandRun limit =
      Ftalloc("recommend --vehicle " + Library("quadrotor_x") + " --faults all-pairs --max-fault-cases 4");
  EXPECT_EQ(limit.exit_code, 2);
  EXPECT_NE(limit.err.find("--max-fault-cases 4"), std::string::npos) << limit.err;
}

// One library vehicle through margins, recommend and compare (the library test loads all).
TEST(CliGeneratedFaults, MarginsRecommendAndCompareRunOnALibraryVehicle) {
  const std::string vessel = Library("offshore_vessel");
  const CommandRun margins = Ftalloc("margins --vehicle " + vessel + " --demands 10");
  ASSERT_EQ(margins.exit_code, 0) << margins.err;
  EXPECT_NE(margins.out.find("offshore-vessel"), std::string::npos) << margins.out;
  EXPECT_NE(margins.out.find("azimuth-forward failed"), std::string::npos) << margins.out;
  const CommandRun recommend = Ftalloc("recommend --vehicle " + vessel + " --demands 3 --latency-budget-us 1e9");
  ASSERT_EQ(recommend.exit_code, 0) << recommend.err;
  EXPECT_NE(recommend.out.find("vehicle offshore-vessel, 4 fault case(s)"), std::string::npos) << recommend.out;
  const CommandRun compare = Ftalloc("compare --vehicle " + vessel + " --demands 3");
  ASSERT_EQ(compare.exit_code, 0) << compare.err;
  EXPECT_NE(compare.out.find("offshore-vessel"), std::string::npos) << compare.out;
}

}  // namespace
}  // namespace ftalloc::cli_test
