// The closed loop: stable on the nominal scenario, deterministic, faults that matter.
#include <gtest/gtest.h>

#include <sstream>

#include "ftalloc/reference/all_allocators.h"
#include "ftalloc/reference/scenario_json.h"
#include "ftalloc/reference/scenario_runner.h"
#include "ftalloc/reference/simulation_metrics.h"

namespace ftalloc::reference {
namespace {

// A short version of the paper's scenario: 40 s, depth and heading changes, a fault at 20 s.
nlohmann::json ShortScenario() {
  return nlohmann::json::parse(R"({
    "name": "short", "vehicle": ")" + std::string(FTALLOC_DATA_DIR) + R"(/vehicles/paper_auv.json",
    "duration": 40, "integration_step": 0.01, "control_period": 0.05, "seed": 3, "settle_time": 5,
    "initial": {"u": 1.0, "z": 5.0},
    "reference": {"depth": {"initial": 5.0, "changes": [{"time": 2, "value": 5.5, "duration": 15}]},
                  "yaw": {"initial": 0.0, "changes": [{"time": 5, "value": 0.2, "duration": 10}]},
                  "surge": {"initial": 1.0}},
    "plant": {"measurement_noise": [0.002, 0.002, 0.002, 0.0005, 0.0005]},
    "faults": [{"actuator": "stern-port", "profile": "abrupt", "start": 20, "effectiveness": 0.0}],
    "runs": [{"name": "informed", "controller": "ts-fuzzy", "allocator": "pseudo-inverse-qp"},
             {"name": "not-informed", "controller": "ts-fuzzy", "allocator": "pseudo-inverse-qp", "fault_informed": false},
             {"name": "smc", "controller": "sliding-mode", "allocator": "active-set-sls"}]
  })");
}

Scenario Load(const nlohmann::json& j) {
  Scenario s;
  std::string error;
  EXPECT_TRUE(ParseScenario(j, ".", AllAllocators(), &s, &error)) << error;
  return s;
}

SimulationResult RunOne(const Scenario& s, std::size_t run_index) {
  const AllocationRun& run = s.runs[run_index];
  nlohmann::json details;
  std::string error;
  auto controller = MakeController(run.controller, &details, &error);
  EXPECT_TRUE(controller) << error;
  auto allocator = AllAllocators().Create(run.allocator);
  SimulationResult result;
  EXPECT_TRUE(Simulate(s.vehicle, s.config, run, *controller, *allocator, {}, &result, &error)) << error;
  return result;
}

std::string Csv(const SimulationResult& r, const Vehicle& v) {
  std::ostringstream out;
  WriteCsv(r, v, out);
  return out.str();
}

TEST(Simulator, NominalClosedLoopTracksTheReference) {
  nlohmann::json j = ShortScenario();
  j.erase("faults");
  const Scenario s = Load(j);
  for (std::size_t run : {0u, 2u}) {
    const SimulationResult r = RunOne(s, run);
    const SimulationMetrics m = ComputeMetrics(r, s.config);
    EXPECT_LT(m.after_fault.surge, 0.05) << s.runs[run].name;   // m/s
    EXPECT_LT(m.after_fault.depth, 0.1) << s.runs[run].name;    // m
    EXPECT_LT(m.after_fault.yaw, 0.05) << s.runs[run].name;     // rad
    const AuvState& end = r.cycles.back().state;
    EXPECT_NEAR(end[kDepth], 5.5, 0.1);
    EXPECT_NEAR(end[kYaw], 0.2, 0.03);
    EXPECT_LT(m.allocation_error_rms, 0.5);
    EXPECT_EQ(m.unusable_allocations, 0);
  }
}

TEST(Simulator, SameSeedSameLogAndAnotherSeedAnother) {
  const Scenario s = Load(ShortScenario());
  const std::string a = Csv(RunOne(s, 0), s.vehicle), b = Csv(RunOne(s, 0), s.vehicle);
  EXPECT_EQ(a, b);
  nlohmann::json j = ShortScenario();
  j["seed"] = 4;
  const Scenario other = Load(j);
  EXPECT_NE(Csv(RunOne(other, 0), other.vehicle), a);
}

// Telling the allocator about the lost thruster lets it re-route the thrust: the allocation
// error on the true plant after the fault is far smaller than when it is not told.
TEST(Simulator, KnownFaultIsCompensatedUnknownIsNot) {
  const Scenario s = Load(ShortScenario());
  const SimulationMetrics informed = ComputeMetrics(RunOne(s, 0), s.config);
  const SimulationMetrics blind = ComputeMetrics(RunOne(s, 1), s.config);
  EXPECT_EQ(informed.fault_time, 20.0);
  EXPECT_LT(informed.allocation_error_rms_after_fault, 0.25 * blind.allocation_error_rms_after_fault);
  EXPECT_GT(blind.after_fault.surge, informed.after_fault.surge);
  // Before the fault the two runs are the same run.
  EXPECT_EQ(informed.before_fault.surge, blind.before_fault.surge);
}

// Told the actuators' rate limits, the allocator never commands a change one control period
// cannot make (fins 30°/s; thrusters by ActuatorBank::CommandRateLimits); not told, it does —
// so the option changes what the allocator commands.
TEST(Simulator, RateLimitedRunsCommandOnlyWhatOnePeriodCanReach) {
  nlohmann::json j = ShortScenario();
  j["duration"] = 10;
  j["faults"][0]["start"] = 5;
  j["runs"] = nlohmann::json::parse(R"([
      {"name": "free", "controller": "sliding-mode", "allocator": "redistributed-pseudo-inverse"},
      {"name": "rate", "controller": "sliding-mode", "allocator": "redistributed-pseudo-inverse", "rate_limited": true}])");
  const Scenario s = Load(j);
  ASSERT_TRUE(s.runs[1].rate_limited);
  ActuatorBank bank;
  std::string error;
  ASSERT_TRUE(ActuatorBank::Create(s.vehicle, s.config.actuator_dynamics, &bank, &error)) << error;
  const double period = s.config.control_period;
  int violations[2] = {0, 0};
  for (std::size_t run : {0u, 1u}) {
    const SimulationResult r = RunOne(s, run);
    for (std::size_t k = 1; k < r.cycles.size(); ++k) {
      const Eigen::VectorXd& previous = r.cycles[k - 1].command;
      const Eigen::VectorXd rate = bank.CommandRateLimits(previous, period);
      for (int a = 0; a < bank.size(); ++a) {
        // A failed actuator is removed from the problem (its command 0, no effect): not rate limited.
        if (r.cycles[k].effectiveness[a] == 0.0) continue;
        const double change = std::abs(r.cycles[k].command[a] - previous[a]);
        violations[run] += change > rate[a] * period * (1.0 + 1e-12) ? 1 : 0;
      }
    }
  }
  EXPECT_GT(violations[0], 0) << "premise: without rate limits some command moves faster";
  EXPECT_EQ(violations[1], 0);
}

TEST(Simulator, LogsEveryCycleWithThePlantsTrueEffectiveness) {
  const Scenario s = Load(ShortScenario());
  const SimulationResult r = RunOne(s, 0);
  ASSERT_EQ(r.cycles.size(), 801u);  // 40 s / 0.05 s + the initial cycle
  for (const CycleRecord& c : r.cycles) {
    EXPECT_EQ(c.effectiveness[0], c.time < 20.0 ? 1.0 : 0.0);
    EXPECT_EQ(c.command.size(), 8);
  }
  const std::string csv = Csv(r, s.vehicle);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 802);
  EXPECT_NE(csv.find("tau_d_X"), std::string::npos);
  EXPECT_NE(csv.find("cmd_rudder-upper"), std::string::npos);
}

// Command rates: rate_k = (u_k − u_{k−1}) / T; RMS before the fault (after settling) and after
// it; total variation Σ|Δu|; the CSV's fin_rate_rms is the RMS over the fins of one cycle's rate.
TEST(Simulator, CommandRatesAreTheRmsOfTheCommandsChangePerPeriod) {
  const Scenario s = Load(ShortScenario());
  SimulationResult r;
  SimulationConfig config = s.config;  // period 0.05 s
  config.settle_time = 0.1;
  for (int k = 0; k < 6; ++k) {
    CycleRecord c;
    c.time = 0.05 * k;
    c.state = AuvState::Zero();
    c.tau_demanded = c.tau_allocated = c.tau_commanded = c.tau_plant = Wrench5::Zero();
    c.command = Eigen::VectorXd::Zero(8);
    c.command[0] = 2.0 * k;                         // stern-port thruster ramps 2 N per cycle
    c.command[6] = (k % 2 == 0 ? 0.01 : -0.01);     // a stern plane chatters ±0.01 rad
    r.cycles.push_back(c);
  }
  const CommandRates rates = ComputeCommandRates(r, config, s.vehicle, /*fault_time=*/0.2);
  EXPECT_EQ(rates.names[6], "stern-plane-port");
  EXPECT_TRUE(rates.fin[6]);
  EXPECT_FALSE(rates.fin[0]);
  EXPECT_NEAR(rates.rms_before_fault[0], 40.0, 1e-9);  // 2 N / 0.05 s, cycles at 0.1 and 0.15 s
  EXPECT_NEAR(rates.rms_after_fault[6], 0.4, 1e-9);    // 0.02 rad / 0.05 s, cycles 0.2 … 0.25 s
  EXPECT_NEAR(rates.total_variation[6], 5 * 0.02, 1e-12);
  EXPECT_NEAR(rates.fins_rms_after_fault, 0.4 / 2.0, 1e-9);  // one of four fins moves
  EXPECT_NEAR(rates.fins_total_variation, 0.1, 1e-12);
  const std::string csv = Csv(r, s.vehicle);
  EXPECT_NE(csv.find(",saturated,fin_rate_rms\n"), std::string::npos);
  std::istringstream lines(csv);
  std::string header, first, second;
  std::getline(lines, header);
  std::getline(lines, first);
  std::getline(lines, second);
  EXPECT_EQ(first.substr(first.rfind(',') + 1), "0");
  EXPECT_NEAR(std::stod(second.substr(second.rfind(',') + 1)), 0.2, 1e-9);
  const nlohmann::json json = ToJson(rates);
  EXPECT_NEAR(json["per_actuator"]["stern-plane-port"]["rms_after_fault"].get<double>(), 0.4, 1e-9);
  EXPECT_NEAR(json["fins_rms_after_fault_rad_per_s"].get<double>(), 0.2, 1e-9);
}

// The fin chatter is measurement noise through the controller's feedback gains, not the
// controller's switching nor the allocator's: in steady cruise without the noise the T-S PDC
// (no switching term) and pseudo-inverse-qp (no active bound) barely move the fins.
TEST(Simulator, FinChatterIsTheMeasurementNoiseThroughTheGains) {
  nlohmann::json j = ShortScenario();
  j.erase("faults");
  j["reference"]["depth"].erase("changes");
  j["reference"]["yaw"].erase("changes");
  j["runs"] = nlohmann::json::array({j["runs"][0]});
  const Scenario noisy = Load(j);
  j["plant"]["measurement_noise"] = {0, 0, 0, 0, 0};
  const Scenario quiet = Load(j);
  const SimulationMetrics a = ComputeMetrics(RunOne(noisy, 0), noisy.config, noisy.vehicle);
  const SimulationMetrics b = ComputeMetrics(RunOne(quiet, 0), quiet.config, quiet.vehicle);
  ASSERT_TRUE(a.command_rates && b.command_rates);
  EXPECT_GT(a.command_rates->fins_rms_before_fault, 0.1);  // rad/s: about 0.35 on the 300 s scenario
  EXPECT_GT(a.command_rates->fins_rms_before_fault, 20.0 * b.command_rates->fins_rms_before_fault);
}

// With W_u = I (newtons and radians alike) the pseudo-inverse gives the pitch moment to the
// stern planes, whose radians cost little in ‖u‖²; clipped at 13.6° they leave the thrusters
// about 1 % of it, and the healthy vehicle loses depth. Range-normalised weights hold depth.
TEST(Simulator, ClippedPseudoInverseWithUnitWeightsLosesDepthBeforeAnyFault) {
  nlohmann::json j = ShortScenario();
  j.erase("faults");
  j["runs"] = nlohmann::json::parse(R"([
      {"name": "pi-constrained", "controller": "ts-fuzzy", "allocator": "clipped-pseudo-inverse"},
      {"name": "pi-constrained-range-normalised", "controller": "ts-fuzzy", "allocator": "clipped-pseudo-inverse",
       "actuator_weights": "range-normalised"}])");
  const Scenario s = Load(j);
  const SimulationMetrics unit = ComputeMetrics(RunOne(s, 0), s.config);
  const SimulationMetrics normalised = ComputeMetrics(RunOne(s, 1), s.config);
  EXPECT_GT(unit.after_fault.depth, 1.0);  // m; no fault: the whole settled run
  EXPECT_LT(normalised.after_fault.depth, 0.1);
}

TEST(Simulator, RejectsAControlPeriodThatIsNotAMultipleOfTheStep) {
  Scenario s = Load(ShortScenario());
  s.config.control_period = 0.055;  // the parser refuses it too: Simulate checks on its own
  nlohmann::json details;
  std::string error;
  auto controller = MakeController("sliding-mode", &details, &error);
  auto allocator = AllAllocators().Create("pseudo-inverse-qp");
  SimulationResult result;
  EXPECT_FALSE(Simulate(s.vehicle, s.config, s.runs[0], *controller, *allocator, {}, &result, &error));
  EXPECT_NE(error.find("control_period"), std::string::npos) << error;
}

}  // namespace
}  // namespace ftalloc::reference
