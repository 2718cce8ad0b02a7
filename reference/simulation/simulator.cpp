#include "ftalloc/reference/simulator.h"

#include <chrono>
#include <cstdio>
#include <cmath>
#include <random>

namespace ftalloc::reference {
namespace {

// The plant's integrated state: the AUV's 10 states followed by the actuators' (n or δ).
using PlantState = Eigen::VectorXd;

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

bool CheckConfig(const SimulationConfig& c, int* substeps, std::string* error) {
  if (!CheckTiming(c, substeps, error)) return false;
  if (!(c.hydrodynamics_scale > 0)) return *error = "plant.hydrodynamics_scale: must be > 0", false;
  if (!c.initial.allFinite()) return *error = "initial: must be finite", false;
  if ((c.measurement_noise.array() < 0).any()) return *error = "measurement_noise: must be ≥ 0", false;
  return true;
}

}  // namespace

bool CheckTiming(const SimulationConfig& c, int* substeps, std::string* error) {
  if (!(c.duration > 0 && c.duration <= kMaxDuration)) {
    return *error = "duration: " + Number(c.duration) + " s is not in (0, " + Number(kMaxDuration) + "] s", false;
  }
  if (!(c.integration_step >= kMinIntegrationStep && c.integration_step <= kMaxIntegrationStep)) {
    return *error = "integration_step: " + Number(c.integration_step) + " s is not in [" +
                    Number(kMinIntegrationStep) + ", " + Number(kMaxIntegrationStep) + "] s", false;
  }
  if (!(c.control_period >= c.integration_step && c.control_period <= c.duration)) {
    return *error = "control_period: " + Number(c.control_period) + " s is not in [integration_step, duration]", false;
  }
  if (c.duration / c.control_period > kMaxControlCycles) {
    return *error = "control_period: duration / control_period = " + Number(c.duration / c.control_period) +
                    " control cycles, more than " + Number(kMaxControlCycles), false;
  }
  if (c.duration / c.integration_step > kMaxIntegrationSteps) {
    return *error = "integration_step: duration / integration_step = " + Number(c.duration / c.integration_step) +
                    " steps, more than " + Number(kMaxIntegrationSteps), false;
  }
  const double ratio = c.control_period / c.integration_step;  // ≤ kMaxIntegrationSteps: fits an int
  *substeps = static_cast<int>(std::lround(ratio));
  if (std::abs(ratio - *substeps) > 1e-9 * ratio) {
    return *error = "control_period: must be an integer multiple of integration_step", false;
  }
  return true;
}

namespace {

bool AtOrBeyondBound(double command, double lower, double upper) {
  const double margin = 1e-9 * (upper - lower);
  return command <= lower + margin || command >= upper - margin;
}

}  // namespace

bool Simulate(const Vehicle& vehicle, const SimulationConfig& config, const AllocationRun& run,
              Controller& controller, Allocator& allocator, const ProgressCallback& progress,
              SimulationResult* result, std::string* error) {
  int substeps = 0;
  if (!CheckConfig(config, &substeps, error)) return false;
  ActuatorBank actuators;
  if (!ActuatorBank::Create(vehicle, config.actuator_dynamics, &actuators, error)) return false;
  const auto wall_start = std::chrono::steady_clock::now();
  const AuvModel plant(AuvParameters{}.ScaledHydrodynamics(config.hydrodynamics_scale));
  const int n = actuators.size();
  const Eigen::VectorXd lower = vehicle.Lower(), upper = vehicle.Upper();

  Problem problem;
  problem.lower = run.constrained ? lower : Eigen::VectorXd(1e3 * lower);
  problem.upper = run.constrained ? upper : Eigen::VectorXd(1e3 * upper);
  problem.fault_model = run.fault_model;
  if (run.actuator_weight.size() != 0 && run.actuator_weight.size() != n) {
    return *error = "actuator_weights: expected " + std::to_string(n) + " numbers", false;
  }
  problem.actuator_weight = run.actuator_weight;
  problem.health.assign(static_cast<std::size_t>(n), ActuatorHealth{});
  Solution solution;
  allocator.reset();

  // The vehicle starts trimmed: actuators at rest (n = 0, δ = 0).
  PlantState y = PlantState::Zero(kAuvStateSize + n);
  y.head<kAuvStateSize>() = config.initial;
  Eigen::VectorXd command = Eigen::VectorXd::Zero(n);
  std::mt19937_64 noise_generator(config.seed);
  std::normal_distribution<double> unit_normal(0.0, 1.0);

  const long cycles = std::lround(std::floor(config.duration / config.control_period + 1e-9));
  result->cycles.clear();
  result->cycles.reserve(static_cast<std::size_t>(cycles) + 1);
  result->unusable_allocations = 0;

  for (long k = 0; k <= cycles; ++k) {
    const double t = static_cast<double>(k) * config.control_period;
    const AuvState x = y.head<kAuvStateSize>();
    const ActuatorCondition condition = config.faults.At(t, n);
    const double relative_speed =
        x[kSurge] - AuvModel::CurrentInBody(config.current, x[kPitch], x[kYaw])[0];

    CycleRecord record;
    record.time = t;
    record.state = x;
    record.reference = config.reference.At(t);
    record.effectiveness = condition.effectiveness;
    record.output = actuators.Outputs(y.tail(n), condition);
    record.tau_plant = actuators.Wrench(y.tail(n), condition, relative_speed);

    // Measurement: ν with seeded Gaussian noise; position and attitude exact.
    AuvState measured = x;
    for (int i = 0; i < 5; ++i) measured[i] += config.measurement_noise[i] * unit_normal(noise_generator);
    record.tau_demanded = controller.Compute(measured, record.reference);

    // The allocation model: B at the measured surge speed (fins ∝ u², eq. 4); faults as told.
    problem.B = vehicle.Effectiveness(measured[kSurge]);
    problem.tau = record.tau_demanded;
    if (run.rate_limited && run.constrained) {  // this cycle's reach from the held command
      problem.previous_command = command;
      problem.rate_limit = actuators.CommandRateLimits(command, config.control_period);
      problem.cycle_time = config.control_period;
    }
    for (int j = 0; j < n; ++j) {
      problem.health[static_cast<std::size_t>(j)].effectiveness =
          run.fault_informed ? condition.effectiveness[j] : 1.0;
    }
    const Status status = allocator.allocate(problem, &solution);
    record.status = status;
    record.iterations = solution.iterations;
    if (solution.IsUsable() && solution.u.allFinite()) {
      command = solution.u;
      record.tau_allocated = solution.tau_achieved;
    } else {
      ++result->unusable_allocations;  // hold the previous command
      record.tau_allocated = problem.B * command;
    }
    record.command = command;
    record.tau_commanded = actuators.TrueEffectiveness(condition, relative_speed) *
                           command.cwiseMax(lower).cwiseMin(upper);
    for (int j = 0; j < n; ++j) record.saturated |= AtOrBeyondBound(command[j], lower[j], upper[j]);
    result->cycles.push_back(std::move(record));
    if (k == cycles) break;

    // Plant over one control period, command held; faults evaluated at every RK4 stage.
    const Eigen::VectorXd setpoints = actuators.Setpoints(command);
    const auto f = [&](double time, const PlantState& state) {
      const ActuatorCondition c = config.faults.At(time, n);
      const AuvState xs = state.head<kAuvStateSize>();
      const double speed = xs[kSurge] - AuvModel::CurrentInBody(config.current, xs[kPitch], xs[kYaw])[0];
      PlantState d(state.size());
      d.head<kAuvStateSize>() = plant.Derivative(xs, actuators.Wrench(state.tail(n), c, speed), config.current);
      d.tail(n) = actuators.Derivative(state.tail(n), setpoints);
      return d;
    };
    for (int s = 0; s < substeps; ++s) {
      y = Rk4Step(f, t + s * config.integration_step, y, config.integration_step);
    }
    if (!y.allFinite()) {
      *error = "the plant diverged (non-finite state) at t = " + std::to_string(t) + " s";
      return false;
    }
    if (progress) progress(static_cast<double>(k + 1) / static_cast<double>(cycles));
  }
  result->wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return true;
}

}  // namespace ftalloc::reference
