#include "ftalloc/reference/simulation_metrics.h"

#include <algorithm>
#include <cmath>
#include <iomanip>

namespace ftalloc::reference {
namespace {

struct Accumulator {
  double surge = 0, depth = 0, yaw = 0;
  int samples = 0;
  void Add(const CycleRecord& c) {
    surge += std::pow(c.state[kSurge] - c.reference.surge.value, 2);
    depth += std::pow(c.state[kDepth] - c.reference.depth.value, 2);
    yaw += std::pow(WrapAngle(c.state[kYaw] - c.reference.yaw.value), 2);
    ++samples;
  }
  TrackingError Rms() const {
    if (samples == 0) return {};
    return {std::sqrt(surge / samples), std::sqrt(depth / samples), std::sqrt(yaw / samples), samples};
  }
};

// √(mean over fins of ((δ_k − δ_{k−1}) / T)²), rad/s; 0 without a previous cycle or fins.
double FinRateRms(const Vehicle& vehicle, const CycleRecord* previous, const CycleRecord& c, double period) {
  if (previous == nullptr || !(period > 0)) return 0.0;
  double sum = 0;
  int fins = 0;
  for (std::size_t j = 0; j < vehicle.actuators.size(); ++j) {
    const int i = static_cast<int>(j);
    if (vehicle.actuators[j].type != ActuatorType::kFin || i >= c.command.size() || i >= previous->command.size()) continue;
    sum += std::pow((c.command[i] - previous->command[i]) / period, 2);
    ++fins;
  }
  return fins > 0 ? std::sqrt(sum / fins) : 0.0;
}

nlohmann::json ToJson(const TrackingError& e) {
  return {{"surge_rms_m_per_s", e.surge}, {"depth_rms_m", e.depth}, {"yaw_rms_rad", e.yaw},
          {"samples", e.samples}};
}

}  // namespace

SimulationMetrics ComputeMetrics(const SimulationResult& result, const SimulationConfig& config) {
  SimulationMetrics m;
  const double end = result.cycles.empty() ? 0.0 : result.cycles.back().time;
  const double first_fault = config.faults.FirstFaultTime();
  m.fault_time = config.fault_time >= 0 ? config.fault_time : (std::isfinite(first_fault) ? first_fault : end);
  const double period = config.control_period;
  Accumulator before, after;
  double error_sum = 0, error_sum_after = 0;
  Wrench5 axis_sum_after = Wrench5::Zero();
  int count = 0, count_after = 0;
  double last_outside = -1.0;
  long iteration_sum = 0;
  const bool has_fault = m.fault_time < end;
  m.recovery_horizon = end;
  for (const ReferenceChannel* channel : {&config.reference.surge, &config.reference.depth, &config.reference.yaw}) {
    for (const ReferenceChange& change : channel->changes()) {
      if (change.time > m.fault_time) m.recovery_horizon = std::min(m.recovery_horizon, change.time);
    }
  }
  for (const CycleRecord& c : result.cycles) {
    const Wrench5 residual = c.tau_commanded - c.tau_demanded;
    const double e = residual.norm();
    error_sum += e * e;
    m.allocation_error_peak = std::max(m.allocation_error_peak, e);
    ++count;
    if (c.time >= m.fault_time || !has_fault) {
      error_sum_after += e * e;
      axis_sum_after += residual.cwiseAbs2();
      ++count_after;
    }
    if (c.time >= config.settle_time) (c.time < m.fault_time ? before : after).Add(c);
    if (c.time >= m.fault_time && c.time <= m.recovery_horizon) {
      const bool outside =
          std::abs(c.state[kSurge] - c.reference.surge.value) > config.recovery_surge_band ||
          std::abs(c.state[kDepth] - c.reference.depth.value) > config.recovery_depth_band ||
          std::abs(WrapAngle(c.state[kYaw] - c.reference.yaw.value)) > config.recovery_yaw_band;
      if (outside) last_outside = c.time;
    }
    if (c.saturated) m.time_in_saturation += period;
    switch (c.status) {
      case Status::kExact: ++m.exact_cycles; break;
      case Status::kBestEffort: ++m.best_effort_cycles; break;
      default: ++m.other_status_cycles; break;
    }
    iteration_sum += c.iterations;
    m.max_iterations = std::max(m.max_iterations, c.iterations);
  }
  m.before_fault = before.Rms();
  m.after_fault = after.Rms();
  if (count > 0) {
    m.allocation_error_rms = std::sqrt(error_sum / count);
    m.mean_iterations = static_cast<double>(iteration_sum) / count;
  }
  if (count_after > 0) {
    m.allocation_error_rms_after_fault = std::sqrt(error_sum_after / count_after);
    m.allocation_error_rms_per_axis_after_fault = (axis_sum_after / count_after).cwiseSqrt();
  }
  if (has_fault) {
    if (last_outside < 0) {
      m.recovery_time = 0.0;
    } else if (last_outside < m.recovery_horizon) {
      m.recovery_time = last_outside + period - m.fault_time;
    }  // still outside at the last sample: not recovered
  }
  m.unusable_allocations = result.unusable_allocations;
  m.wall_seconds = result.wall_seconds;
  return m;
}

SimulationMetrics ComputeMetrics(const SimulationResult& result, const SimulationConfig& config,
                                 const Vehicle& vehicle) {
  SimulationMetrics m = ComputeMetrics(result, config);
  m.command_rates = ComputeCommandRates(result, config, vehicle, m.fault_time);
  return m;
}

CommandRates ComputeCommandRates(const SimulationResult& result, const SimulationConfig& config,
                                 const Vehicle& vehicle, double fault_time) {
  CommandRates r;
  const int n = static_cast<int>(vehicle.actuators.size());
  for (const Actuator& a : vehicle.actuators) {
    r.names.push_back(a.name);
    r.fin.push_back(a.type == ActuatorType::kFin);
  }
  Eigen::VectorXd before = Eigen::VectorXd::Zero(n), after = Eigen::VectorXd::Zero(n);
  r.total_variation = Eigen::VectorXd::Zero(n);
  int count_before = 0, count_after = 0;
  for (std::size_t k = 1; k < result.cycles.size(); ++k) {
    const CycleRecord& c = result.cycles[k];
    if (c.command.size() != n || result.cycles[k - 1].command.size() != n) continue;
    const Eigen::VectorXd step = c.command - result.cycles[k - 1].command;
    r.total_variation += step.cwiseAbs();
    const Eigen::VectorXd rate2 = (step / config.control_period).cwiseAbs2();
    if (c.time >= fault_time) {
      after += rate2, ++count_after;
    } else if (c.time >= config.settle_time) {
      before += rate2, ++count_before;
    }
  }
  r.rms_before_fault = count_before > 0 ? Eigen::VectorXd((before / count_before).cwiseSqrt()) : before;
  r.rms_after_fault = count_after > 0 ? Eigen::VectorXd((after / count_after).cwiseSqrt()) : after;
  double fins = 0, sum_before = 0, sum_after = 0;
  for (int j = 0; j < n; ++j) {
    if (!r.fin[static_cast<std::size_t>(j)]) continue;
    ++fins;
    sum_before += r.rms_before_fault[j] * r.rms_before_fault[j];
    sum_after += r.rms_after_fault[j] * r.rms_after_fault[j];
    r.fins_total_variation += r.total_variation[j];
  }
  if (fins > 0) {
    r.fins_rms_before_fault = std::sqrt(sum_before / fins);
    r.fins_rms_after_fault = std::sqrt(sum_after / fins);
  }
  return r;
}

nlohmann::json ToJson(const CommandRates& r) {
  nlohmann::json per_actuator = nlohmann::json::object();
  for (std::size_t j = 0; j < r.names.size(); ++j) {
    const int i = static_cast<int>(j);
    per_actuator[r.names[j]] = {{"rms_before_fault", r.rms_before_fault[i]},
                                {"rms_after_fault", r.rms_after_fault[i]},
                                {"total_variation", r.total_variation[i]}};
  }
  return {{"unit", "command unit per s (N/s thrusters, rad/s fins); total_variation in the command unit"},
          {"fins_rms_before_fault_rad_per_s", r.fins_rms_before_fault},
          {"fins_rms_after_fault_rad_per_s", r.fins_rms_after_fault},
          {"fins_total_variation_rad", r.fins_total_variation},
          {"per_actuator", per_actuator}};
}

nlohmann::json ToJson(const SimulationMetrics& m) {
  nlohmann::json axes = nlohmann::json::object();
  const char* names[] = {"X", "Y", "Z", "M", "N"};
  for (int i = 0; i < 5; ++i) axes[names[i]] = m.allocation_error_rms_per_axis_after_fault[i];
  nlohmann::json out = {{"fault_time_s", m.fault_time},
          {"tracking_before_fault", ToJson(m.before_fault)},
          {"tracking_after_fault", ToJson(m.after_fault)},
          {"allocation_error_rms", m.allocation_error_rms},
          {"allocation_error_peak", m.allocation_error_peak},
          {"allocation_error_rms_after_fault", m.allocation_error_rms_after_fault},
          {"allocation_error_rms_per_axis_after_fault", axes},
          {"time_in_saturation_s", m.time_in_saturation},
          {"recovery_time_s", m.recovery_time ? nlohmann::json(*m.recovery_time) : nlohmann::json(nullptr)},
          {"recovery_horizon_s", m.recovery_horizon},
          {"status_cycles", {{"exact", m.exact_cycles}, {"best-effort", m.best_effort_cycles},
                             {"other", m.other_status_cycles}}},
          {"unusable_allocations", m.unusable_allocations},
          {"iterations", {{"mean", m.mean_iterations}, {"max", m.max_iterations}}},
          {"wall_seconds", m.wall_seconds}};
  if (m.command_rates) out["command_rate"] = ToJson(*m.command_rates);
  return out;
}

void WriteCsv(const SimulationResult& result, const Vehicle& vehicle, std::ostream& out) {
  const double period = result.cycles.size() > 1 ? result.cycles[1].time - result.cycles[0].time : 0.0;
  const char* states[] = {"u", "v", "w", "q", "r", "x", "y", "z", "theta", "psi"};
  const char* axes[] = {"X", "Y", "Z", "M", "N"};
  out << "t";
  for (const char* s : states) out << ',' << s;
  out << ",u_ref,z_ref,psi_ref";
  for (const char* prefix : {"tau_d_", "tau_alloc_", "tau_cmd_", "tau_plant_"}) {
    for (const char* a : axes) out << ',' << prefix << a;
  }
  for (const char* prefix : {"cmd_", "out_", "f_"}) {
    for (const Actuator& a : vehicle.actuators) out << ',' << prefix << a.name;
  }
  out << ",status,iterations,saturated,fin_rate_rms\n";
  out << std::setprecision(10);
  const CycleRecord* previous = nullptr;
  for (const CycleRecord& c : result.cycles) {
    out << c.time;
    for (int i = 0; i < kAuvStateSize; ++i) out << ',' << c.state[i];
    out << ',' << c.reference.surge.value << ',' << c.reference.depth.value << ',' << c.reference.yaw.value;
    for (const Wrench5* w : {&c.tau_demanded, &c.tau_allocated, &c.tau_commanded, &c.tau_plant}) {
      for (int i = 0; i < 5; ++i) out << ',' << (*w)[i];
    }
    for (const Eigen::VectorXd* v : {&c.command, &c.output, &c.effectiveness}) {
      for (int i = 0; i < v->size(); ++i) out << ',' << (*v)[i];
    }
    out << ',' << ToString(c.status) << ',' << c.iterations << ',' << (c.saturated ? 1 : 0) << ','
        << FinRateRms(vehicle, previous, c, period) << '\n';
    previous = &c;
  }
}

}  // namespace ftalloc::reference
