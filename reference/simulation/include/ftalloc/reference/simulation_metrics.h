// What a closed-loop run measured: tracking before and after the fault, allocation error,
// saturation and recovery — and the time series itself as CSV.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>

#include "ftalloc/reference/simulator.h"

namespace ftalloc::reference {

struct TrackingError {
  double surge = 0.0;  // RMS of u − u_ref, m/s
  double depth = 0.0;  // RMS of z − z_ref, m
  double yaw = 0.0;    // RMS of wrap(ψ − ψ_ref), rad
  int samples = 0;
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
};

SimulationMetrics ComputeMetrics(const SimulationResult& result, const SimulationConfig& config);
nlohmann::json ToJson(const SimulationMetrics& metrics);

// One row per control cycle: t, the states, the reference, τ_d, τ_allocated, τ_commanded,
// τ_plant, per actuator command / output / effectiveness, status, iterations, saturated.
void WriteCsv(const SimulationResult& result, const Vehicle& vehicle, std::ostream& out);

}  // namespace ftalloc::reference
