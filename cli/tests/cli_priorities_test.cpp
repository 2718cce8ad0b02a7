// Axis priorities from the problem file, the vehicle file and --priorities: the lexicographic
// answer where they are given, SLS's where they are not, and each mistake exit 2 naming it.
#include <gtest/gtest.h>

#include <cmath>

#include "cli_runner.h"

namespace ftalloc::cli_test {
namespace {

using nlohmann::json;

// The library's quadrotor X (Z K M N; CT 8.5 N, arm 0.1591 m, KM ±0.05 m) with m1 failed, asked
// to hover at 14.7 N with no moment: three rotors meet Z, K, M only with u = (·, 0, 0.8647, 0.8647),
// which leaves the yaw moment at −0.425 · 2 · 0.8647 = −0.735 N·m.
json QuadrotorM1Failed() {
  const double a = 0.1591 * 8.5;
  return {{"B", {{-8.5, -8.5, -8.5, -8.5}, {-a, a, a, -a}, {a, -a, a, -a}, {0.425, 0.425, -0.425, -0.425}}},
          {"tau", {-14.7, 0, 0, 0}},
          {"lower", {0, 0, 0, 0}},
          {"upper", {1, 1, 1, 1}},
          {"health", {{{"effectiveness", 0.0}}, json::object(), json::object(), json::object()}}};
}

// The same with the six rows X Y Z K M N (X and Y zero), so rows can be named.
json SixRows(json problem) {
  problem["B"].insert(problem["B"].begin(), {{0, 0, 0, 0}, {0, 0, 0, 0}});
  problem["tau"].insert(problem["tau"].begin(), {0, 0});
  return problem;
}

json Solve(const json& problem, const std::string& options = "") {
  const std::string file = TempPath("problem.json");
  WriteAll(file, problem.dump());
  const CommandRun run = Ftalloc("solve -a prioritized-allocation " + options + " " + file);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return json::parse(run.out.empty() ? "{}" : run.out);
}

TEST(CliPriorities, SolveMeetsThrustRollPitchAndGivesUpYawAfterAMotorFailure) {
  json problem = QuadrotorM1Failed();
  problem["priorities"] = {{0, 1, 2}, {3}};
  const json prioritized = Solve(problem);
  ASSERT_EQ(prioritized["status"], "best-effort");
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(prioritized["tau_achieved"][i], problem["tau"][i], 1e-6) << "row " << i;
  EXPECT_NEAR(prioritized["tau_achieved"][3], -0.735, 1e-3) << "yaw gets what is left";

  problem.erase("priorities");
  const json one_group = Solve(problem);  // SLS: the least total miss, spread over every row
  double zkm_miss = 0.0;
  for (int i = 0; i < 3; ++i) zkm_miss += std::abs(one_group["tau_achieved"][i].get<double>() - problem["tau"][i].get<double>());
  EXPECT_GT(zkm_miss, 1e-2) << one_group.dump();
  EXPECT_LT(std::abs(one_group["tau_achieved"][3].get<double>()), 0.7) << "SLS trades thrust and attitude for yaw";
}

TEST(CliPriorities, RowsAreNamedWithSixRowsAndTheOptionReplacesTheFile) {
  json problem = SixRows(QuadrotorM1Failed());
  problem["priorities"] = json::parse(R"([["N"], ["Z", "K", "M"]])");  // yaw first: replaced below
  const json answer = Solve(problem, "--priorities 'Z,K,M;N'");
  for (int i = 2; i < 5; ++i) EXPECT_NEAR(answer["tau_achieved"][i], problem["tau"][i], 1e-6) << "row " << i;
  EXPECT_NEAR(answer["tau_achieved"][5], -0.735, 1e-3);
  problem["priorities"] = json::parse(R"([["Z", "K", "M"], ["N"]])");
  EXPECT_EQ(Solve(problem)["tau_achieved"], answer["tau_achieved"]) << "the file's field, the same groups";
  problem["priorities"] = json::parse(R"([[2, 3, 4], [5]])");
  EXPECT_EQ(Solve(problem)["tau_achieved"], answer["tau_achieved"]) << "rows by index";
}

TEST(CliPriorities, AllocatorsThatTakeNoPrioritiesIgnoreThem) {
  json problem = QuadrotorM1Failed();
  const std::string file = TempPath("problem.json");
  WriteAll(file, problem.dump());
  const CommandRun plain = Ftalloc("solve -a active-set-sls " + file);
  problem["priorities"] = {{0, 1, 2}, {3}};
  WriteAll(file, problem.dump());
  const CommandRun with = Ftalloc("solve -a active-set-sls --priorities '0,1,2;3' " + file);
  ASSERT_EQ(with.exit_code, 0) << with.err;
  EXPECT_EQ(with.out, plain.out);
}

TEST(CliPriorities, BadPrioritiesExitTwoNamingTheField) {
  json problem = QuadrotorM1Failed();
  const std::string file = TempPath("problem.json");
  WriteAll(file, problem.dump());
  CommandRun run = Ftalloc("solve -a prioritized-allocation --priorities 'Z,K;N' " + file);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--priorities[0][0]: \"Z\" is not a row of this problem (0..3)"), std::string::npos)
      << run.err;
  EXPECT_TRUE(run.out.empty()) << run.out;
  problem["priorities"] = {{0, 1}, {1}};
  WriteAll(file, problem.dump());
  run = Ftalloc("solve -a prioritized-allocation " + file);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("problem.priorities[1][0]: 1 given twice"), std::string::npos) << run.err;

  json vehicle = json::parse(ReadAll(Vehicle("library/quadrotor_x")));
  vehicle["priorities"] = json::parse(R"([["Z", "K", "M"], ["Q"]])");
  const std::string vehicle_file = TempPath("quad.json");
  WriteAll(vehicle_file, vehicle.dump());
  run = Ftalloc("compare --vehicle " + vehicle_file + " --demands 1");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("priorities[1][0]: \"Q\" is not an axis of this vehicle (Z K M N)"), std::string::npos)
      << run.err;
  run = Ftalloc("recommend --vehicle " + Vehicle("library/hexarotor_x") + " --priorities 'X,Z;N'");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--priorities[0][0]: \"X\" is not an axis of this vehicle (Z K M N)"), std::string::npos)
      << run.err;
}

// The prioritized allocator's miss beyond the least attainable (SLS's) over the faulted cases.
double PrioritizedFaultExcess(const std::string& vehicle, const std::string& priorities) {
  const std::string out = TempPath("recommend.json");
  const CommandRun run = Ftalloc("recommend --vehicle " + Vehicle(vehicle) + " --demands 4 --latency-budget-us 1e9" +
                                 " --allocators prioritized-allocation,active-set-sls --priorities '" + priorities +
                                 "' --json " + out);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  const json recommendation = json::parse(ReadAll(out));
  for (const json& entry : recommendation["ranking"]) {
    if (entry["allocator"] == "prioritized-allocation") return entry["fault_excess_max"].get<double>();
  }
  ADD_FAILURE() << "no prioritized-allocation in the ranking";
  return -1.0;
}

TEST(CliPriorities, RecommendAssessesThePrioritizedAllocatorWithTheGivenGroups) {
  // One group is SLS, bit for bit: its miss ties with the independent least miss (≤ 1e-9, the
  // tie tolerance; rounding of 1e-16 remains). Yaw last gives up yaw where SLS would share the
  // miss, so its total miss exceeds the least (by 1e-5 of the reach here).
  EXPECT_LE(PrioritizedFaultExcess("library/quadrotor_x", "Z,K,M,N"), 1e-9);
  EXPECT_GT(PrioritizedFaultExcess("library/quadrotor_x", "Z,K,M;N"), 1e-6);
}

TEST(CliPriorities, CompareRunsTheLibraryHexarotorWithPriorities) {
  const std::string out = TempPath("compare.json");
  const CommandRun run = Ftalloc("compare --vehicle " + Vehicle("library/hexarotor_x") +
                                 " --allocators prioritized-allocation,warm-prioritized-allocation,active-set-sls"
                                 " --demands 4 --priorities 'Z,K,M;N' --json " + out);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json rows = json::parse(ReadAll(out))["rows"];
  ASSERT_FALSE(rows.empty());
  bool differs = false;  // somewhere two groups answer other than SLS
  for (std::size_t k = 0; k + 2 < rows.size(); k += 3) {
    ASSERT_EQ(rows[k]["allocator"], "prioritized-allocation");
    ASSERT_EQ(rows[k + 2]["allocator"], "active-set-sls");
    EXPECT_EQ(rows[k]["bound_violations"], 0);
    differs = differs || rows[k]["mean_error"] != rows[k + 2]["mean_error"];
  }
  EXPECT_TRUE(differs);
}

TEST(CliPriorities, ACampaignWithOtherPrioritiesIsAnotherCampaign) {
  const std::string path = TempPath("campaign.jsonl");
  std::remove(path.c_str());  // a file of an earlier build under a reused pid would be refused
  const std::string campaign = "campaign --vehicle " + Vehicle("library/quadrotor_x") +
                               " --cases 6 --allocators prioritized-allocation,active-set-sls --output " + path;
  ASSERT_EQ(Ftalloc(campaign).exit_code, 0);
  const std::string header = ReadAll(path).substr(0, ReadAll(path).find('\n'));
  EXPECT_NE(header.find("\"axis_priority\":[0,0,0,1]"), std::string::npos) << "the file's groups: " << header;
  EXPECT_EQ(Ftalloc(campaign).exit_code, 0) << "the same campaign resumes";
  const CommandRun other = Ftalloc(campaign + " --priorities 'Z,K,M,N'");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("different campaign"), std::string::npos) << other.err;
}

}  // namespace
}  // namespace ftalloc::cli_test
