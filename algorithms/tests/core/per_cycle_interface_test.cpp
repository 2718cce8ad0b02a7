// Allocator's per-cycle interface (set_vehicle once, allocate(τ) per cycle, changes of B and
// health announced) answers as allocate(Problem) does, bit for bit, for every registered
// allocator; it validates what it is given, keeps its state when it refuses, and allocates
// nothing per cycle or per announced change.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "allocation_counter.h"
#include "ftalloc/allocator.h"
#include "ftalloc/registry.h"
#include "random_problems.h"

namespace ftalloc::test {
namespace {

// One step of a control loop: a demand, and perhaps an announced change before it.
struct Step {
  Eigen::VectorXd tau;
  Eigen::MatrixXd new_B;                   // empty: unchanged
  std::vector<ActuatorHealth> new_health;  // empty: unchanged
};

struct Loop {
  Problem vehicle;
  std::vector<Step> steps;
};

// A (5,8) trajectory of 60 demands; B changes at step 20 (as with speed), actuator 2 fails at 40.
Loop MakeLoop(unsigned seed, bool rate_limited) {
  Rng rng(seed);
  Loop loop;
  loop.vehicle = RandomProblem(rng, 5, 8);
  if (rate_limited) {
    loop.vehicle.rate_limit = Eigen::VectorXd::Constant(8, 20.0);
    loop.vehicle.cycle_time = 0.01;
    loop.vehicle.previous_command = Eigen::VectorXd::Zero(8);
  }
  const Eigen::VectorXd phase = RandomVector(rng, 8, -3.0, 3.0);
  Eigen::MatrixXd B = loop.vehicle.B;
  for (int k = 0; k < 60; ++k) {
    Step step;
    if (k == 20) step.new_B = B = 1.2 * B + 0.1 * RandomMatrix(rng, 5, 8);
    if (k == 40) {
      step.new_health.resize(8);
      step.new_health[2].effectiveness = 0.0;
    }
    Eigen::VectorXd u_star(8);
    for (int j = 0; j < 8; ++j) u_star[j] = 1.3 * std::sin(0.05 * k + phase[j]);
    step.tau = B * u_star;
    loop.steps.push_back(step);
  }
  return loop;
}

bool SameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// The loop through allocate(Problem): the whole problem every cycle.
std::vector<Solution> ThroughProblems(Allocator& allocator, const Loop& loop) {
  Problem problem = loop.vehicle;
  std::vector<Solution> out;
  for (const Step& step : loop.steps) {
    if (step.new_B.size() != 0) problem.B = step.new_B;
    if (!step.new_health.empty()) problem.health = step.new_health;
    problem.tau = step.tau;
    out.emplace_back();
    allocator.allocate(problem, &out.back());
    if (problem.rate_limit.size() != 0) problem.previous_command = out.back().u;
  }
  return out;
}

// The same loop through the per-cycle interface; `noise` interleaves refused calls.
std::vector<Solution> ThroughCycles(Allocator& allocator, const Loop& loop, bool noise) {
  Solution refused;
  std::vector<Solution> out;
  Eigen::VectorXd previous = loop.vehicle.previous_command;
  EXPECT_TRUE(allocator.set_vehicle(loop.vehicle, &refused)) << refused.message();
  const bool rates = loop.vehicle.rate_limit.size() != 0;
  for (const Step& step : loop.steps) {
    if (noise) {
      Eigen::VectorXd bad = step.tau;
      bad[1] = kNaN;
      EXPECT_EQ(rates ? allocator.allocate(bad, previous, &refused) : allocator.allocate(bad, &refused),
                Status::kInvalidInput);
      EXPECT_NE(std::string(refused.message()).find("tau"), std::string::npos) << refused.message();
      Eigen::MatrixXd bad_B = loop.vehicle.B;
      bad_B(0, 0) = kInf;
      EXPECT_FALSE(allocator.set_effectiveness(bad_B, &refused));
      EXPECT_NE(std::string(refused.message()).find("B"), std::string::npos) << refused.message();
      EXPECT_FALSE(allocator.set_health(std::vector<ActuatorHealth>(8, ActuatorHealth{0.0}), &refused));
    }
    if (step.new_B.size() != 0) EXPECT_TRUE(allocator.set_effectiveness(step.new_B, &refused)) << refused.message();
    if (!step.new_health.empty()) EXPECT_TRUE(allocator.set_health(step.new_health, &refused)) << refused.message();
    out.emplace_back();
    if (rates) {
      allocator.allocate(step.tau, previous, &out.back());
      previous = out.back().u;
    } else {
      allocator.allocate(step.tau, &out.back());
    }
  }
  return out;
}

void ExpectSameAnswers(const std::vector<Solution>& a, const std::vector<Solution>& b, const std::string& name) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].status, b[k].status) << name << " step " << k << ": " << b[k].message();
    EXPECT_EQ(a[k].iterations, b[k].iterations) << name << " step " << k;
    EXPECT_TRUE(SameBits(a[k].u, b[k].u)) << name << " step " << k << "\n" << a[k].u.transpose() << "\n"
                                          << b[k].u.transpose();
    EXPECT_TRUE(SameBits(a[k].tau_achieved, b[k].tau_achieved)) << name << " step " << k;
  }
}

TEST(PerCycleInterface, AnswersAsAllocateProblemBitForBitForEveryAllocator) {
  for (bool rate_limited : {false, true}) {
    const Loop loop = MakeLoop(rate_limited ? 11u : 7u, rate_limited);
    for (const RegisteredAllocator& entry : Registry::Global().entries()) {
      const auto whole = entry.create(), per_cycle = entry.create();
      ExpectSameAnswers(ThroughProblems(*whole, loop), ThroughCycles(*per_cycle, loop, false),
                        entry.name + (rate_limited ? " (rate-limited)" : ""));
    }
  }
}

// Refused calls between the cycles change nothing: same answers as the clean run.
TEST(PerCycleInterface, ARefusedCallLeavesTheVehicleAndTheWarmStartAsTheyWere) {
  const Loop loop = MakeLoop(3u, false);
  for (const RegisteredAllocator& entry : Registry::Global().entries()) {
    const auto clean = entry.create(), noisy = entry.create();
    ExpectSameAnswers(ThroughCycles(*clean, loop, false), ThroughCycles(*noisy, loop, true), entry.name);
  }
}

TEST(PerCycleInterface, EachCallNamesWhatItRefuses) {
  const auto allocator = Registry::Global().Create("active-set-wls");
  Solution s;
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(5);
  EXPECT_EQ(allocator->allocate(tau, &s), Status::kInvalidInput);
  EXPECT_NE(std::string(s.message()).find("no vehicle"), std::string::npos) << s.message();
  EXPECT_FALSE(allocator->set_health(std::vector<ActuatorHealth>(8), &s));
  Loop loop = MakeLoop(5u, false);
  loop.vehicle.tau.resize(0);  // a vehicle before any demand
  ASSERT_TRUE(allocator->set_vehicle(loop.vehicle, &s)) << s.message();
  struct Case {
    std::string what;
    std::function<bool()> call;
    std::string named;
  } cases[] = {
      {"tau of 4", [&] { return allocator->allocate(Eigen::VectorXd::Zero(4), &s) == Status::kInvalidInput; }, "tau: 4 entries"},
      {"prev without rates", [&] { return allocator->allocate(tau, Eigen::VectorXd::Zero(8), &s) == Status::kInvalidInput; },
       "no rate limits"},
      {"B 5×7", [&] { return !allocator->set_effectiveness(Eigen::MatrixXd::Zero(5, 7), &s); }, "B: 5×7"},
      {"health of 3", [&] { return !allocator->set_health(std::vector<ActuatorHealth>(3), &s); }, "health: 3 entries"},
      {"all failed", [&] { return !allocator->set_health(std::vector<ActuatorHealth>(8, ActuatorHealth{0.0}), &s); },
       "failed"},
      {"effectiveness 2", [&] {
         std::vector<ActuatorHealth> h(8);
         h[0].effectiveness = 2.0;
         return !allocator->set_health(h, &s);
       }, "health[0]"},
  };
  for (const Case& c : cases) {
    EXPECT_TRUE(c.call()) << c.what;
    EXPECT_EQ(s.status, Status::kInvalidInput) << c.what;
    EXPECT_NE(std::string(s.message()).find(c.named), std::string::npos) << c.what << ": " << s.message();
  }
  Problem bad = loop.vehicle;
  bad.lower[0] = 2.0;  // above its upper bound
  EXPECT_FALSE(allocator->set_vehicle(bad, &s));
  EXPECT_NE(std::string(s.message()).find("lower"), std::string::npos) << s.message();
  EXPECT_EQ(allocator->allocate(loop.steps[0].tau, &s), Status::kExact) << s.message();  // the vehicle kept
}

TEST(PerCycleInterface, NoHeapAllocationPerCycleOrPerAnnouncedChange) {
  const Loop loop = MakeLoop(9u, false);
  for (const RegisteredAllocator& entry : Registry::Global().entries()) {
    if (!entry.traits.allocation_free) continue;
    const auto allocator = entry.create();
    Solution s;
    ASSERT_TRUE(allocator->set_vehicle(loop.vehicle, &s));
    for (const Step& step : loop.steps) allocator->allocate(step.tau, &s);  // sizes every workspace
    ASSERT_TRUE(allocator->set_effectiveness(loop.steps[20].new_B, &s));
    ASSERT_TRUE(allocator->set_health(loop.steps[40].new_health, &s));
    allocator->allocate(loop.steps[0].tau, &s);
    ASSERT_TRUE(allocator->set_vehicle(loop.vehicle, &s));
    allocator->allocate(loop.steps[0].tau, &s);
    Problem without_demand = loop.vehicle;  // a vehicle set before any demand: τ = 0 until then
    without_demand.tau.resize(0);
    ASSERT_TRUE(allocator->set_vehicle(without_demand, &s));
    const std::vector<ActuatorHealth> healthy(8);
    std::uint64_t allocations = 0;
    {
      ::ftalloc::testing::ScopedAllocationCounter counter;
      for (const Step& step : loop.steps) {
        if (step.new_B.size() != 0) allocator->set_effectiveness(step.new_B, &s);
        if (!step.new_health.empty()) allocator->set_health(step.new_health, &s);
        allocator->allocate(step.tau, &s);
      }
      allocator->set_effectiveness(loop.vehicle.B, &s);
      allocator->set_health(healthy, &s);
      allocator->set_vehicle(without_demand, &s);
      allocator->allocate(loop.steps[0].tau, &s);
      allocations = counter.count();
    }
    EXPECT_EQ(allocations, 0u) << entry.name;
  }
}

}  // namespace
}  // namespace ftalloc::test
