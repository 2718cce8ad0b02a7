// The closed loop: plant (AuvModel + ActuatorBank) integrated by fixed-step RK4, a controller
// and an allocator run at a slower, stated control rate with the command held between cycles
// (zero-order hold), faults from a FaultTimeline, measurement noise from a seeded generator.
// Same inputs and seed, same log, bit for bit.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ftalloc/allocator.h"
#include "ftalloc/reference/actuators.h"
#include "ftalloc/reference/auv_model.h"
#include "ftalloc/reference/controller.h"
#include "ftalloc/reference/fault_timeline.h"
#include "ftalloc/reference/reference_trajectory.h"

namespace ftalloc::reference {

// The timing a run accepts. A run keeps one record per control cycle (≈ 0.6 kB) and takes one
// RK4 step per integration step, so these bound its memory (≈ 120 MB) and its time.
constexpr double kMaxDuration = 1e5;                // s
constexpr double kMinIntegrationStep = 1e-6;        // s
constexpr double kMaxIntegrationStep = 1.0;         // s
constexpr double kMaxControlCycles = 2e5;           // duration / control_period
constexpr double kMaxIntegrationSteps = 1e7;        // duration / integration_step

struct SimulationConfig {
  double duration = 300.0;          // s
  double integration_step = 0.01;   // s, RK4 step h of the plant
  double control_period = 0.05;     // s, controller + allocation period (an integer number of h)
  std::uint64_t seed = 1;           // measurement noise
  AuvState initial = AuvState::Zero();
  ReferenceTrajectory reference;
  FaultTimeline faults;
  ActuatorDynamics actuator_dynamics;
  double hydrodynamics_scale = 1.0;                       // plant's coefficients × this (robustness)
  Eigen::Vector3d current = Eigen::Vector3d::Zero();      // water current, earth frame, m/s
  Velocity5 measurement_noise = Velocity5::Zero();        // std. dev. on measured ν
  // Metrics: errors count from settle_time on; "before" is [settle_time, fault_time), "after"
  // [fault_time, end]. fault_time defaults to the first fault (or the end without faults).
  double settle_time = 20.0;
  double fault_time = -1.0;
  // Recovery after the fault: the tracking error is back inside these bands for good.
  double recovery_surge_band = 0.05;  // m/s
  double recovery_depth_band = 0.2;   // m
  double recovery_yaw_band = 0.035;   // rad (2°)
};

// One allocator in the loop: how it is called and what it is told.
struct AllocationRun {
  std::string name;                 // the run's label in outputs
  std::string controller = "sliding-mode";
  std::string allocator;            // registry name
  bool constrained = true;          // false: the allocator sees bounds ×1e3, the plant saturates
  bool fault_informed = true;       // false: the "no fault tolerance" baseline, health never told
  FaultModel fault_model = FaultModel::kEffectivenessAware;
  // diag(W_u) of the allocation problem; empty = 1 for every actuator (commands in N and rad
  // weighted alike, as the paper's eq. 37 with healthy actuators).
  Eigen::VectorXd actuator_weight;
  // true: the allocator is told the actuators' rate limits (ActuatorBank::CommandRateLimits),
  // the previous cycle's command and the control period, so its bounds are the rate box ∩
  // the position box (Problem::rate_limit). Ignored when !constrained.
  bool rate_limited = false;
};

// One control cycle (all at the cycle's start time t, before the command is applied).
struct CycleRecord {
  double time = 0.0;
  AuvState state;                        // true plant state
  TrackingReference reference;
  Wrench5 tau_demanded;                  // τ_d from the controller
  Wrench5 tau_allocated;                 // the allocator's own τ_achieved (its model of B)
  Wrench5 tau_commanded;                 // B_true(u) · u_cmd: what the command would give in steady state
  Wrench5 tau_plant;                     // the actuators' actual wrench now (lags, faults)
  Eigen::VectorXd command;               // u_cmd (N, rad)
  Eigen::VectorXd output;                // actuator outputs now (N, rad)
  Eigen::VectorXd effectiveness;         // the plant's true f per actuator
  Status status = Status::kNotRun;
  int iterations = 0;
  bool saturated = false;                // some command at or beyond its bound
};

struct SimulationResult {
  std::vector<CycleRecord> cycles;
  int unusable_allocations = 0;  // cycles where the allocator returned no usable u (command held)
  double wall_seconds = 0.0;
};

// Called after each cycle with the fraction done; may be empty.
using ProgressCallback = std::function<void(double fraction)>;

// duration ∈ (0, kMaxDuration], integration_step ∈ [kMinIntegrationStep, kMaxIntegrationStep],
// control_period ∈ [integration_step, duration] and an integer multiple of it, and the cycle and
// step counts within their limits. False with *error = "<field>: <reason>"; *substeps = h's per period.
bool CheckTiming(const SimulationConfig& config, int* substeps, std::string* error);

// Runs the closed loop. The vehicle must have axes [X Y Z M N]. Returns false with *error on bad
// configuration; a diverging plant (non-finite state) stops the run with an error too.
bool Simulate(const Vehicle& vehicle, const SimulationConfig& config, const AllocationRun& run,
              Controller& controller, Allocator& allocator, const ProgressCallback& progress,
              SimulationResult* result, std::string* error);

// One RK4 step of ẏ = f(t, y): y + h/6 (k1 + 2k2 + 2k3 + k4).
template <typename Vector, typename F>
Vector Rk4Step(const F& f, double t, const Vector& y, double h) {
  const Vector k1 = f(t, y);
  const Vector k2 = f(t + 0.5 * h, Vector(y + 0.5 * h * k1));
  const Vector k3 = f(t + 0.5 * h, Vector(y + 0.5 * h * k2));
  const Vector k4 = f(t + h, Vector(y + h * k3));
  return y + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace ftalloc::reference
