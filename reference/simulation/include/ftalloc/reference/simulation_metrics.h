// What a closed-loop run measured: tracking before and after the fault, allocation error,
// saturation and recovery — and the time series itself as CSV.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "ftalloc/reference/simulator.h"

namespace ftalloc::reference {

struct TrackingError {
  double surge = 0.0;  // RMS of u − u_ref, m/s
  double depth = 0.0;  // RMS of z − z_ref, m
  double yaw = 0.0;    // RMS of wrap(ψ − ψ_ref), rad
  int samples = 0;
};

// How fast the allocator moves each command: rate_k = (u_k − u_{k−1}) / control period, in the
// command's unit per second (N/s for thrusters, rad/s for fins), over the same windows as the
// tracking (settled cycles before the fault; from the fault on). Shows fin chatter.
struct CommandRates {
  std::vector<std::string> names;              // actuator names, vehicle order
  std::vector<bool> fin;                       // true for fins
  Eigen::VectorXd rms_before_fault, rms_after_fault;  // RMS of rate_k per actuator
  Eigen::VectorXd total_variation;             // Σ_k |u_k − u_{k−1}| over the whole run
  double fins_rms_before_fault = 0.0, fins_rms_after_fault = 0.0;  // RMS over every fin, rad/s
  double fins_total_variation = 0.0;           // Σ over fins, rad
};

struct SimulationMetrics {
  double fault_time = 0.0;               // s (the end of the run when there is no fault)
  TrackingError before_fault, after_fault;
  // Allocation error e = ‖B_true u_cmd − τ_d‖₂ (N and N·m mixed, as τ is), every cycle.
  double allocation_error_rms = 0.0, allocation_error_peak = 0.0;
  double allocation_error_rms_after_fault = 0.0;
  // Per axis [X Y Z M N], RMS of (B_true u_cmd − τ_d) after the fault (whole run without one).
  Wrench5 allocation_error_rms_per_axis_after_fault = Wrench5::Zero();
  double time_in_saturation = 0.0;       // s with some command at or beyond its bound
  // Seconds after the fault until the tracking error is inside the recovery bands for good,
  // judged up to the recovery horizon (the first reference change after the fault, else the
  // end: a later manoeuvre is not the fault's doing); 0 if it never left them, nullopt if it is
  // still outside at the horizon.
  std::optional<double> recovery_time;
  double recovery_horizon = 0.0;
  int exact_cycles = 0, best_effort_cycles = 0, other_status_cycles = 0;
  int unusable_allocations = 0;
  double mean_iterations = 0.0;
  int max_iterations = 0;
  double wall_seconds = 0.0;
  std::optional<CommandRates> command_rates;  // with the vehicle only
};

SimulationMetrics ComputeMetrics(const SimulationResult& result, const SimulationConfig& config);
// The same, and the command rates of `vehicle`'s actuators.
SimulationMetrics ComputeMetrics(const SimulationResult& result, const SimulationConfig& config,
                                 const Vehicle& vehicle);
CommandRates ComputeCommandRates(const SimulationResult& result, const SimulationConfig& config,
                                 const Vehicle& vehicle, double fault_time);
nlohmann::json ToJson(const SimulationMetrics& metrics);
nlohmann::json ToJson(const CommandRates& rates);

// One row per control cycle: t, the states, the reference, τ_d, τ_allocated, τ_commanded,
// τ_plant, per actuator command / output / effectiveness, status, iterations, saturated, and
// fin_rate_rms: the RMS over the fins of this cycle's command rate (rad/s; 0 on the first cycle).
void WriteCsv(const SimulationResult& result, const Vehicle& vehicle, std::ostream& out);

}  // namespace ftalloc::reference
