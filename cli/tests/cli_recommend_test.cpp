// `ftalloc recommend`: a ranking of every allocator with reasons, the latency budget excludes,
// unknown fault cases and files exit 2 naming the argument.
#include <gtest/gtest.h>

#include "cli_runner.h"

namespace ftalloc::cli_test {
namespace {

TEST(CliRecommend, RanksEveryAllocatorWithReasons) {
  const std::string json = TempPath("recommend.json");
  const CommandRun run = Ftalloc("recommend --vehicle " + Vehicle("bluerov2_heavy") +
                                 " --demands 4 --latency-budget-us 1e9 --json " + json);  // no machine-speed exclusions
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("reasons:"), std::string::npos) << run.out;
  const nlohmann::json out = nlohmann::json::parse(ReadAll(json));
  const nlohmann::json list = nlohmann::json::parse(Ftalloc("list --json").out);
  ASSERT_EQ(out["ranking"].size(), list.size());
  EXPECT_EQ(out["vehicle"], "bluerov2-heavy");
  EXPECT_EQ(out["fault_cases"].size(), 7u);  // healthy + 6 in the file
  int rank = 0;
  bool seen_excluded = false;
  for (const auto& entry : out["ranking"]) {
    EXPECT_EQ(entry["rank"], ++rank);
    EXPECT_GE(entry["reasons"].size(), 3u);
    EXPECT_EQ(entry["bound_violations"], 0) << entry["allocator"];
    if (entry["excluded"].get<bool>()) {
      seen_excluded = true;
    } else {
      EXPECT_FALSE(seen_excluded) << "an excluded allocator ranked above " << entry["allocator"];
    }
  }
  // The top one meets attainable demands exactly, healthy and faulted.
  EXPECT_LE(out["ranking"][0]["healthy_excess_max"].get<double>(), 1e-6);
  EXPECT_EQ(out["ranking"][0]["attainable_exact"], out["ranking"][0]["attainable_solves"]);
}

// The BlueROV2 Heavy with every horizontal thruster failed, where a τ ≈ 0 once read 3.2e+296:
// every excess in the file is finite and at most 1, no defect is listed, the reference's KKT
// checks all hold, and the latency method (pinning, passes) is stated.
TEST(CliRecommend, EveryExcessFiniteAndTheMethodStated) {
  const std::string json = TempPath("recommend-horizontal.json");
  const CommandRun run = Ftalloc("recommend --vehicle " + Vehicle("bluerov2_heavy") +
                                 " --faults 'all horizontal thrusters failed (X, Y, N unreachable)' --demands 6"
                                 " --latency-repeats 3 --latency-budget-us 1e9 --json " + json);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json out = nlohmann::json::parse(ReadAll(json));
  for (const auto& entry : out["ranking"]) {
    for (const char* key : {"healthy_excess_max", "healthy_excess_mean", "fault_excess_max", "fault_excess_mean"}) {
      ASSERT_TRUE(entry[key].is_number()) << entry["allocator"] << " " << key;
      const double excess = entry[key].get<double>();
      EXPECT_TRUE(excess >= 0.0 && excess <= 1.0) << entry["allocator"] << " " << key << " = " << excess;
    }
    EXPECT_EQ(entry["defect_count"], 0) << entry["allocator"];
    EXPECT_EQ(entry["latency_pass_p99_us"].size(), 3u) << entry["allocator"];
    EXPECT_TRUE(entry["fault_tier"].is_string());
    for (const char* key : {"excess_max", "excess_mean"}) {
      const double excess = entry["trajectory"][key].get<double>();
      EXPECT_TRUE(excess >= 0.0 && excess <= 1.0) << entry["allocator"] << " trajectory " << key << " = " << excess;
    }
  }
  EXPECT_EQ(out["defects"].size(), 0u);
  EXPECT_EQ(out["defect_total"], 0);
  EXPECT_EQ(out["options"]["latency_repeats"], 3);
  EXPECT_TRUE(out["method"]["latency"]["pinned"].is_boolean());
  EXPECT_EQ(out["method"]["latency"]["samples_per_pass"], 3 * 6);
  EXPECT_EQ(out["method"]["reference"]["demands"], 3 * 6 + 2 * 6);  // the sets and the trajectory
  EXPECT_EQ(out["method"]["latency"]["trajectory_samples_per_pass"], 2 * 6);
  EXPECT_EQ(out["method"]["reference"]["kkt_failures"], 0);
  EXPECT_EQ(out["method"]["tiers"]["tie_excess"], 1e-9);
  EXPECT_NE(run.out.find("p99 = median of the passes' p99"), std::string::npos) << run.out;
  const CommandRun repeats = Ftalloc("recommend --vehicle " + Vehicle("paper_auv") + " --latency-repeats 0");
  EXPECT_EQ(repeats.exit_code, 2);
  EXPECT_NE(repeats.err.find("--latency-repeats"), std::string::npos) << repeats.err;
}

TEST(CliRecommend, LatencyBudgetAndFaultSelection) {
  const CommandRun run = Ftalloc("recommend --vehicle " + Vehicle("paper_auv") +
                                 " --demands 3 --latency-budget-us 0.0001 --allocators active-set-sls,pseudo-inverse"
                                 " --faults healthy --faults 'stern-port failed'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("2 fault case(s)"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("EXCLUDED: p99 latency"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("exceeds the budget"), std::string::npos) << run.out;
}

TEST(CliRecommend, BadArgumentsExitTwoNamingThem) {
  const CommandRun fault = Ftalloc("recommend --vehicle " + Vehicle("paper_auv") + " --faults 'no such fault'");
  EXPECT_EQ(fault.exit_code, 2);
  EXPECT_NE(fault.err.find("--faults"), std::string::npos) << fault.err;
  EXPECT_NE(fault.err.find("stern-port failed"), std::string::npos) << fault.err;
  const CommandRun vehicle = Ftalloc("recommend --vehicle /nonexistent.json");
  EXPECT_EQ(vehicle.exit_code, 2);
  EXPECT_NE(vehicle.err.find("--vehicle"), std::string::npos) << vehicle.err;
  const CommandRun budget = Ftalloc("recommend --latency-budget-us -3");
  EXPECT_EQ(budget.exit_code, 2);
  EXPECT_NE(budget.err.find("--latency-budget-us"), std::string::npos) << budget.err;
  const CommandRun help = Ftalloc("recommend --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--latency-budget-us"), std::string::npos) << help.out;
}

}  // namespace
}  // namespace ftalloc::cli_test
