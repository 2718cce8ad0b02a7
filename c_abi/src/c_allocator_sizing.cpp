#include "c_allocator_sizing.h"

#include <cstdint>
#include <vector>

namespace ftalloc::c_abi {
namespace {

// A deterministic B ∈ [−1, 1]^(m×n) (a linear congruential sequence), bounds [−1, 1], and a τ
// inside the attainable set.
Problem Probe(int axes, int actuators) {
  Problem p;
  p.B.resize(axes, actuators);
  std::uint32_t state = 2463534242u;
  for (Eigen::Index k = 0; k < p.B.size(); ++k) {
    state = state * 1664525u + 1013904223u;
    p.B.data()[k] = 2.0 * (state >> 8) / double(1u << 24) - 1.0;
  }
  p.lower = Eigen::VectorXd::Constant(actuators, -1.0);
  p.upper = Eigen::VectorXd::Constant(actuators, 1.0);
  p.tau = p.B * Eigen::VectorXd::LinSpaced(actuators, -0.5, 0.5);
  // Every optional array present, as the C interface stages them: a stored input that changes
  // between empty and sized would allocate again.
  p.preferred = Eigen::VectorXd::Zero(actuators);
  p.actuator_weight = Eigen::VectorXd::Ones(actuators);
  p.demand_weight = Eigen::VectorXd::Ones(axes);
  p.health.assign(actuators, ActuatorHealth{});
  return p;
}

std::vector<ActuatorHealth> Faulted(int actuators) {
  std::vector<ActuatorHealth> health(actuators);
  health[0].effectiveness = 0.0;
  if (actuators > 1) health[1].stuck = 0.2;
  if (actuators > 2) health[2].effectiveness = 0.5;
  return health;
}

}  // namespace

void SizeForCycles(Allocator& allocator, int axes, int actuators, Solution* solution) {
  Problem probe = Probe(axes, actuators);
  const Eigen::VectorXd reachable = probe.tau;
  const Eigen::VectorXd unreachable = 10.0 * probe.B.cwiseAbs().rowwise().sum();
  allocator.allocate(probe, solution);
  probe.tau = unreachable;
  allocator.allocate(probe, solution);
  probe.health = Faulted(actuators);
  allocator.allocate(probe, solution);

  probe.health.assign(actuators, ActuatorHealth{});
  probe.tau.resize(0);
  if (allocator.set_vehicle(probe, solution)) {
    allocator.allocate(reachable, solution);
    allocator.allocate(unreachable, solution);
    allocator.set_health(Faulted(actuators), solution);
    allocator.allocate(reachable, solution);
    allocator.set_effectiveness(0.5 * probe.B, solution);
    allocator.allocate(unreachable, solution);
  }
  probe.previous_command = Eigen::VectorXd::Zero(actuators);
  probe.rate_limit = Eigen::VectorXd::Constant(actuators, 10.0);
  probe.cycle_time = 0.01;
  if (allocator.set_vehicle(probe, solution)) {
    allocator.allocate(reachable, probe.previous_command, solution);
    allocator.allocate(unreachable, probe.previous_command, solution);
  }
  allocator.reset();
}

}  // namespace ftalloc::c_abi
