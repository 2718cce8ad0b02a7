#include "ftalloc/reference/fault_timeline.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ftalloc::reference {

const char* ToString(FaultProfile profile) {
  switch (profile) {
    case FaultProfile::kAbrupt: return "abrupt";
    case FaultProfile::kRamp: return "ramp";
    case FaultProfile::kDecay: return "decay";
  }
  return "?";
}

bool ParseFaultProfile(const std::string& text, FaultProfile* out) {
  for (FaultProfile p : {FaultProfile::kAbrupt, FaultProfile::kRamp, FaultProfile::kDecay}) {
    if (text == ToString(p)) {
      *out = p;
      return true;
    }
  }
  return false;
}

double FaultTimeline::Effectiveness(const FaultEvent& e, double t) {
  if (t < e.start) return 1.0;
  const double elapsed = t - e.start;
  switch (e.profile) {
    case FaultProfile::kAbrupt:
      return e.final_effectiveness;
    case FaultProfile::kRamp:
      if (e.duration <= 0.0 || elapsed >= e.duration) return e.final_effectiveness;
      return 1.0 + (e.final_effectiveness - 1.0) * elapsed / e.duration;
    case FaultProfile::kDecay:
      if (e.duration <= 0.0) return e.final_effectiveness;
      return e.final_effectiveness + (1.0 - e.final_effectiveness) * std::exp(-elapsed / e.duration);
  }
  return 1.0;
}

ActuatorCondition FaultTimeline::At(double t, int actuator_count) const {
  ActuatorCondition c{Eigen::VectorXd::Ones(actuator_count), Eigen::VectorXd::Zero(actuator_count)};
  for (const FaultEvent& e : events_) {
    if (e.actuator < 0 || e.actuator >= actuator_count) continue;
    c.effectiveness[e.actuator] *= Effectiveness(e, t);
    if (t >= e.start) c.bias[e.actuator] += e.bias;
  }
  return c;
}

double FaultTimeline::FirstFaultTime() const {
  double first = std::numeric_limits<double>::infinity();
  for (const FaultEvent& e : events_) first = std::min(first, e.start);
  return first;
}

}  // namespace ftalloc::reference
