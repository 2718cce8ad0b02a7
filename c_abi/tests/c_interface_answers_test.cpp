// The C interface gives every built-in allocator's answers bit for bit as the C++ interface's
// allocate(Problem) on the same sequence: a vehicle, demands, a failure and a new B announced.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "ftalloc/ftalloc.h"
#include "ftalloc/registry.h"

namespace ftalloc {
namespace {

struct Cycle {
  Problem problem;          // what allocate(Problem) gets
  bool new_vehicle = false;  // the C side sets the whole vehicle
  bool new_health = false;   // ... announces the health
  bool new_b = false;        // ... announces B
};

// Twelve cycles at m×n: random demands around the attainable set, actuator 2 failing at
// cycle 4, B scaled at cycle 8.
std::vector<Cycle> Sequence(int m, int n, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Problem p;
  p.B = Eigen::MatrixXd::NullaryExpr(m, n, [&] { return unit(random); });
  p.lower = Eigen::VectorXd::Constant(n, -1.0);
  p.upper = Eigen::VectorXd::Constant(n, 1.0);
  p.actuator_weight = Eigen::VectorXd::NullaryExpr(n, [&] { return 1.5 + unit(random); });
  std::vector<Cycle> cycles;
  for (int k = 0; k < 12; ++k) {
    Cycle c;
    c.new_vehicle = k == 0;
    if (k == 4) {
      p.health.assign(n, ActuatorHealth{});
      p.health[2].effectiveness = 0.0;
      c.new_health = true;
    }
    if (k == 8) {
      p.B *= 0.7;
      c.new_b = true;
    }
    p.tau = p.B * Eigen::VectorXd::NullaryExpr(n, [&] { return (k % 3 == 2 ? 1.8 : 0.6) * unit(random); });
    c.problem = p;
    cycles.push_back(c);
  }
  return cycles;
}

std::vector<ftalloc_health> CHealth(const Problem& p) {
  std::vector<ftalloc_health> health(p.actuators(), ftalloc_healthy());
  for (std::size_t j = 0; j < p.health.size(); ++j) health[j].effectiveness = p.health[j].effectiveness;
  return health;
}

TEST(CInterface, AnswersBitForBitAsTheCppInterface) {
  const Registry& registry = Registry::Global();
  ASSERT_EQ(ftalloc_allocator_count(), static_cast<int>(registry.entries().size()));
  for (const auto& [m, n] : std::vector<std::pair<int, int>>{{3, 4}, {6, 8}, {6, 16}}) {
    for (int k = 0; k < ftalloc_allocator_count(); ++k) {
      const std::string name = ftalloc_allocator_name(k);
      SCOPED_TRACE(name + " at " + std::to_string(m) + "×" + std::to_string(n));
      char error[160];
      ftalloc_allocator* c = ftalloc_create(name.c_str(), m, n, nullptr, error, sizeof error);
      ASSERT_NE(c, nullptr) << error;
      auto cpp = registry.Create(name);
      Solution solution;
      for (const Cycle& cycle : Sequence(m, n, 17u * m + n)) {
        const Problem& p = cycle.problem;
        if (cycle.new_vehicle) {
          ftalloc_vehicle vehicle;
          ftalloc_vehicle_init(&vehicle, m, n);
          vehicle.B = p.B.data();
          vehicle.lower = p.lower.data();
          vehicle.upper = p.upper.data();
          vehicle.actuator_weight = p.actuator_weight.data();
          ASSERT_EQ(ftalloc_set_vehicle(c, &vehicle), 1) << ftalloc_message(c);
        }
        if (cycle.new_health) {
          ASSERT_EQ(ftalloc_set_health(c, CHealth(p).data()), 1) << ftalloc_message(c);
        }
        if (cycle.new_b) {
          ASSERT_EQ(ftalloc_set_effectiveness(c, p.B.data()), 1) << ftalloc_message(c);
        }
        const ftalloc_status c_status = ftalloc_allocate(c, p.tau.data(), nullptr);
        const Status cpp_status = cpp->allocate(p, &solution);
        ASSERT_EQ(c_status, static_cast<ftalloc_status>(cpp_status));
        ASSERT_EQ(std::memcmp(ftalloc_command(c), solution.u.data(), sizeof(double) * n), 0);
        ASSERT_EQ(std::memcmp(ftalloc_tau_achieved(c), solution.tau_achieved.data(), sizeof(double) * m), 0);
        ASSERT_EQ(ftalloc_iterations(c), solution.iterations);
        ASSERT_EQ(std::string(ftalloc_message(c)), std::string(solution.message()));
      }
      ftalloc_destroy(c);
    }
  }
}

}  // namespace
}  // namespace ftalloc
