// Bad input is refused with exit 2 and the field, key or option named: duplicated JSON keys,
// duplicated axes and fault-case names, scenario timing outside its limits, options that CLI11
// would wrap or let through (--seed -1, --latency-budget-us nan), fault names with commas.
#include <gtest/gtest.h>

#include "cli_runner.h"

namespace ftalloc::cli_test {
namespace {

std::string Hostile(const std::string& name) {
  return std::string(FTALLOC_SOURCE_DIR) + "/cli/tests/data/hostile/" + name;
}

void ExpectRefused(const std::string& arguments, const std::string& named) {
  const CommandRun run = Ftalloc(arguments);
  EXPECT_EQ(run.exit_code, 2) << arguments << "\n" << run.err;
  EXPECT_NE(run.err.find(named), std::string::npos) << arguments << ": expected '" << named << "' in\n" << run.err;
}

TEST(CliInputValidation, DuplicatedKeyIsAnErrorNamingItsPath) {
  ExpectRefused("solve -a active-set-wls " + Hostile("duplicated_key_tau.json"), "tau: key given twice");
  ExpectRefused("solve -a active-set-wls " + Hostile("problem_duplicated_key_nested.json"),
                "[1].health[1].effectiveness: key given twice");
  ExpectRefused("margins --vehicle " + Hostile("vehicle_duplicated_key_name.json"), "name: key given twice");
}

TEST(CliInputValidation, DuplicatedAxisAndFaultCaseNameAreRejectedNamingThem) {
  ExpectRefused("margins --vehicle " + Hostile("vehicle_duplicated_axis.json"), "axes[1]: \"X\" given twice");
  ExpectRefused("margins --vehicle " + Hostile("vehicle_duplicated_fault_case.json"), "\"T1 failed\" used twice");
}

TEST(CliInputValidation, ScenarioTimingOutsideItsLimitsNamesTheField) {
  for (const char* file : {"sim_duration_1e308.json", "sim_duration_1e20.json", "sim_duration_1e9.json",
                           "sim_duration_negative.json"}) {
    ExpectRefused(std::string("simulate --quiet ") + Hostile(file), "scenario.duration");
  }
  ExpectRefused("simulate --quiet " + Hostile("sim_step_5e-324.json"), "scenario.integration_step");
  ExpectRefused("simulate --quiet " + Hostile("sim_step_1e-7.json"), "scenario.integration_step");
  ExpectRefused("simulate --quiet " + Hostile("sim_control_period_beyond_duration.json"), "scenario.control_period");
  ExpectRefused("simulate --quiet " + Hostile("sim_cycles_beyond_limit.json"), "scenario.control_period");
}

TEST(CliInputValidation, NegativeOrNonIntegerSeedIsRejectedNotWrapped) {
  const std::string vehicle = " --demands 2 --vehicle " + Vehicle("paper_auv");
  for (const char* seed : {"-1", "1.5", "18446744073709551616", "x"}) {
    ExpectRefused(std::string("margins --seed ") + seed + vehicle, "--seed");
    ExpectRefused(std::string("compare --allocators active-set-wls --seed ") + seed + vehicle, "--seed");
    ExpectRefused(std::string("campaign --cases 1 --seed ") + seed + " --vehicle " + Vehicle("paper_auv"), "--seed");
  }
  EXPECT_EQ(Ftalloc("margins --seed 18446744073709551615" + vehicle).exit_code, 0);
}

TEST(CliInputValidation, NonFiniteLatencyBudgetIsRejected) {
  for (const char* budget : {"nan", "inf", "-1", "0"}) {
    ExpectRefused(std::string("recommend --demands 2 --latency-budget-us ") + budget, "--latency-budget-us");
  }
}

TEST(CliInputValidation, FaultCaseNamesWithCommasAreSelectedByRepeatingTheFlag) {
  const std::string recommend = "recommend --demands 2 --latency-budget-us 1e9 --allocators active-set-sls --vehicle " +
                                Vehicle("bluerov2_heavy");
  const CommandRun run = Ftalloc(recommend + " --faults healthy --faults 'T5 and T8 failed (Z, K, M lose a direction)'"
                                             " --faults 'all horizontal thrusters failed (X, Y, N unreachable)'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("3 fault case"), std::string::npos) << run.out;
  ExpectRefused(recommend + " --faults 'healthy,T1 failed'", "no fault case 'healthy,T1 failed'");
}

}  // namespace
}  // namespace ftalloc::cli_test
