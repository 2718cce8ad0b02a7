#include "ftalloc/reference/controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ftalloc::reference {

double WrapAngle(double angle) {
  const double two_pi = 2.0 * std::numbers::pi;
  angle = std::fmod(angle + std::numbers::pi, two_pi);
  if (angle <= 0.0) angle += two_pi;
  return angle - std::numbers::pi;
}

Velocity5 VelocityReference(const AuvState& x, const TrackingReference& ref, const OuterLoopGains& g) {
  const double theta = x[kPitch];
  const double z_rate = ref.depth.rate - g.depth * (x[kDepth] - ref.depth.value);
  const double pitch_demand = std::clamp(-std::atan2(z_rate, std::max(x[kSurge], 0.2)), -g.max_pitch, g.max_pitch);
  Velocity5 nu;
  nu[0] = ref.surge.value;
  nu[1] = 0.0;
  nu[2] = 0.0;
  nu[3] = -g.pitch * (theta - pitch_demand);
  nu[4] = (ref.yaw.rate - g.yaw * WrapAngle(x[kYaw] - ref.yaw.value)) * std::cos(theta);
  return nu;
}

double SwayFeedforward(const AuvModel& nominal, const AuvState& x, const TrackingReference& ref) {
  Velocity5 nu_ff;
  nu_ff << ref.surge.value, 0.0, 0.0, 0.0, ref.yaw.rate * std::cos(x[kPitch]);
  Velocity5 a_ff;
  a_ff << ref.surge.acceleration, 0.0, 0.0, 0.0, ref.yaw.acceleration;
  return (nominal.MassMatrix() * a_ff - nominal.NonActuatorForces(nu_ff, nu_ff, x[kPitch]))[kSwayAxis];
}

}  // namespace ftalloc::reference
