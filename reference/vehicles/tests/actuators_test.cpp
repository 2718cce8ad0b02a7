// The plant's actuators against the allocation model, and the fault timelines.
#include <gtest/gtest.h>

#include <random>

#include "ftalloc/reference/actuators.h"
#include "ftalloc/reference/fault_timeline.h"
#include "shipped_vehicles.h"

namespace ftalloc::reference {
namespace {

ActuatorBank PaperBank() {
  ActuatorBank bank;
  std::string error;
  EXPECT_TRUE(ActuatorBank::Create(LoadShippedVehicle("paper_auv"), ActuatorDynamics{}, &bank, &error)) << error;
  return bank;
}

// In steady state (state = setpoint) the plant's wrench from eqs. 3–4 is the allocation model's
// B(speed) u, at every speed: fin lift ∝ u², thrust through the inverted propeller law.
TEST(ActuatorBank, SteadyStateWrenchIsTheAllocationModelsBu) {
  const ActuatorBank bank = PaperBank();
  std::mt19937 rng(7);
  const Eigen::VectorXd lower = bank.vehicle().Lower(), upper = bank.vehicle().Upper();
  for (double speed : {0.3, 0.5, 1.0, 1.5}) {
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd u(bank.size());
      for (int j = 0; j < bank.size(); ++j) {
        u[j] = std::uniform_real_distribution<double>(lower[j], upper[j])(rng);
      }
      const Wrench5 plant = bank.Wrench(bank.Setpoints(u), bank.Healthy(), speed);
      const Eigen::VectorXd model = bank.vehicle().Effectiveness(speed) * u;
      EXPECT_LT((plant - model).norm(), 1e-9 * (1 + model.norm())) << "speed " << speed;
    }
  }
}

TEST(ActuatorBank, FaultsScaleThrustAndFinDeflection) {
  const ActuatorBank bank = PaperBank();
  Eigen::VectorXd u = Eigen::VectorXd::Zero(bank.size());
  u[0] = 8.0;   // stern-port, N
  u[4] = 0.2;   // rudder-upper, rad
  ActuatorCondition c = bank.Healthy();
  c.effectiveness[0] = 0.25;
  c.effectiveness[4] = 0.0;
  const Eigen::VectorXd y = bank.Outputs(bank.Setpoints(u), c);
  EXPECT_NEAR(y[0], 2.0, 1e-12);  // T = f T_n|n| n|n| (eq. 3 with b_n = −(1 − f) T_n|n|)
  EXPECT_EQ(y[4], 0.0);           // the servo no longer moves the fin
  EXPECT_LT((bank.TrueEffectiveness(c, 1.0).col(0) - 0.25 * bank.vehicle().Effectiveness(1.0).col(0)).norm(), 1e-12);
}

TEST(ActuatorBank, SaturatesCommandsAndLimitsRates) {
  const ActuatorBank bank = PaperBank();
  Eigen::VectorXd u = Eigen::VectorXd::Constant(bank.size(), 100.0);
  const Eigen::VectorXd sp = bank.Setpoints(u);
  const Eigen::VectorXd at_limit = bank.Setpoints(bank.vehicle().Upper());
  EXPECT_LT((sp - at_limit).norm(), 1e-12);  // eq. 38
  const Eigen::VectorXd rate = bank.Derivative(Eigen::VectorXd::Zero(bank.size()), sp);
  for (int j = 0; j < bank.size(); ++j) {
    const bool thruster = bank.vehicle().actuators[static_cast<std::size_t>(j)].type == ActuatorType::kThruster;
    const double limit = thruster ? bank.dynamics().thruster_rate_limit : bank.dynamics().fin_rate_limit;
    EXPECT_LE(std::abs(rate[j]), limit + 1e-12);
  }
  // Near the setpoint the lag is first order: rate = error / time constant.
  Eigen::VectorXd near = sp;
  near[4] -= 0.01;
  EXPECT_NEAR(bank.Derivative(near, sp)[4], 0.01 / bank.dynamics().fin_time_constant, 1e-12);
}

TEST(ActuatorBank, RejectsAVehicleWithOtherAxes) {
  ActuatorBank bank;
  std::string error;
  EXPECT_FALSE(ActuatorBank::Create(LoadShippedVehicle("bluerov2_heavy"), ActuatorDynamics{}, &bank, &error));
  EXPECT_NE(error.find("axes"), std::string::npos) << error;
}

TEST(FaultTimeline, AbruptRampAndDecayProfiles) {
  const FaultEvent abrupt{0, FaultProfile::kAbrupt, 150.0, 0.0, 0.0, 0.0};
  EXPECT_EQ(FaultTimeline::Effectiveness(abrupt, 149.999), 1.0);
  EXPECT_EQ(FaultTimeline::Effectiveness(abrupt, 150.0), 0.0);
  const FaultEvent ramp{0, FaultProfile::kRamp, 100.0, 50.0, 0.2, 0.0};
  EXPECT_EQ(FaultTimeline::Effectiveness(ramp, 99.0), 1.0);
  EXPECT_NEAR(FaultTimeline::Effectiveness(ramp, 125.0), 0.6, 1e-12);
  EXPECT_NEAR(FaultTimeline::Effectiveness(ramp, 200.0), 0.2, 1e-12);
  const FaultEvent decay{0, FaultProfile::kDecay, 10.0, 20.0, 0.0, 0.0};
  EXPECT_NEAR(FaultTimeline::Effectiveness(decay, 30.0), std::exp(-1.0), 1e-12);
  EXPECT_GT(FaultTimeline::Effectiveness(decay, 100.0), 0.0);
  // Two events on one actuator compound; other actuators stay healthy.
  const FaultTimeline timeline({ramp, {0, FaultProfile::kAbrupt, 120.0, 0.0, 0.5, 0.01}});
  const ActuatorCondition c = timeline.At(125.0, 3);
  EXPECT_NEAR(c.effectiveness[0], 0.3, 1e-12);
  EXPECT_NEAR(c.bias[0], 0.01, 1e-15);
  EXPECT_EQ(c.effectiveness[1], 1.0);
  EXPECT_EQ(timeline.FirstFaultTime(), 100.0);
}

}  // namespace
}  // namespace ftalloc::reference
