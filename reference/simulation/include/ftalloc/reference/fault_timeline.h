// Plant-side actuator faults over time: abrupt (a step at t_f, 150 s in the paper) and slowly
// varying (a linear ramp or an exponential decay), total or partial, for thrusters (thrust → 0)
// and fin servos (torque → 0). These are simulator inputs, not allocator concerns (DESIGN.md).
#pragma once

#include <string>
#include <vector>

#include "ftalloc/reference/actuators.h"

namespace ftalloc::reference {

enum class FaultProfile {
  kAbrupt,  // f = f_end for t ≥ t_f
  kRamp,    // f falls linearly from 1 to f_end over [t_f, t_f + duration]
  kDecay,   // f = f_end + (1 − f_end) exp(−(t − t_f) / duration) for t ≥ t_f
};
const char* ToString(FaultProfile profile);  // "abrupt", "ramp", "decay"
bool ParseFaultProfile(const std::string& text, FaultProfile* out);

struct FaultEvent {
  int actuator = 0;                 // column of the vehicle's B
  FaultProfile profile = FaultProfile::kAbrupt;
  double start = 150.0;             // t_f, s
  double duration = 0.0;            // s: ramp length or decay time constant (unused by abrupt)
  double final_effectiveness = 0.0; // f_end ∈ [0, 1]; 0 = thrust (or fin torque) lost entirely
  double bias = 0.0;                // b_δ (rad) or thrust bias (N) from t_f on, eq. 3/4
};

class FaultTimeline {
 public:
  FaultTimeline() = default;
  explicit FaultTimeline(std::vector<FaultEvent> events) : events_(std::move(events)) {}

  const std::vector<FaultEvent>& events() const { return events_; }
  // Product of every event's effectiveness per actuator (several events on one actuator
  // compound), and the sum of their biases, at time t.
  ActuatorCondition At(double t, int actuator_count) const;
  // The earliest t_f, or +∞ without events.
  double FirstFaultTime() const;

  // Effectiveness of one event at time t.
  static double Effectiveness(const FaultEvent& event, double t);

 private:
  std::vector<FaultEvent> events_;
};

}  // namespace ftalloc::reference
