#include "ftalloc/reference/sliding_mode_controller.h"

#include <algorithm>

namespace ftalloc::reference {

Velocity5 ReferenceAcceleration(const TrackingReference& reference) {
  Velocity5 a;
  a << reference.surge.acceleration, 0.0, reference.depth.acceleration, 0.0, reference.yaw.acceleration;
  return a;
}

Wrench5 SlidingModeController::Compute(const AuvState& x, const TrackingReference& reference) {
  const Velocity5 nu = x.head<5>();
  const Velocity5 s = nu - VelocityReference(x, reference, options_.outer);
  Velocity5 a = ReferenceAcceleration(reference);
  for (int i = 0; i < 5; ++i) {
    const double saturated = std::clamp(s[i] / options_.boundary_layer[i], -1.0, 1.0);
    a[i] -= options_.linear_gain[i] * s[i] + options_.switching_gain[i] * saturated;
  }
  // Equivalent control with the nominal model (no current known: ν_r = ν); sway: feedforward only.
  Wrench5 tau = model_.MassMatrix() * a - model_.NonActuatorForces(nu, nu, x[kPitch]);
  tau[kSwayAxis] = SwayFeedforward(model_, x, reference);
  return tau;
}

}  // namespace ftalloc::reference
