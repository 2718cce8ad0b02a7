// A motion controller: from the measured state and the reference, the generalized force
// τ_d = [X Y Z M N] it demands of the allocator.
#pragma once

#include <string_view>

#include "ftalloc/reference/auv_model.h"
#include "ftalloc/reference/reference_trajectory.h"

namespace ftalloc::reference {

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string_view name() const = 0;
  virtual Wrench5 Compute(const AuvState& measured, const TrackingReference& reference) = 0;
};

// Heading error ψ − ψ_ref wrapped to (−π, π].
double WrapAngle(double angle);

// The velocity a controller tracks, from the reference and the kinematics (both controllers use
// it). Depth is changed by pitching, as a torpedo vehicle does (heaving through the water at
// zero pitch costs the Munk moment M_uw·u·w): the depth loop asks ż_d = ż_ref − λ_z e_z, which at
// w = 0 needs θ_d = −atan(ż_d / u) (from ż = −u sinθ + w cosθ), limited to ±max_pitch; then
// q_ref = −λ_θ (θ − θ_d), w_ref = 0 (the vertical thrusters hold the net buoyancy and stop heave),
// u_ref from the reference, yaw rate r_ref = (ψ̇_ref − λ_ψ e_ψ) cosθ (ψ̇ = r / cosθ), v_ref = 0.
struct OuterLoopGains {
  double depth = 0.15;      // λ_z, 1/s
  double pitch = 0.6;       // λ_θ, 1/s
  double yaw = 0.4;         // λ_ψ, 1/s
  double max_pitch = 0.26;  // rad (15°)
};
// Sway has no feedback: both controllers demand only the sway force a coordinated turn of the
// reference needs, −n̂_Y(ν_ff) + [M ν̇_ref]_Y at ν_ff = (u_ref, 0, 0, 0, ψ̇_ref cosθ) (the
// centripetal −m u r and Y_ur u r), so the rudders work in the reference's turns. Not from the
// measured heading error: the rudders' sway force comes with a yaw moment of the opposite sign
// (N = −0.638 m · Y), and sway feedback through r_ref turned the heading loop unstable once a
// stern thruster failed ({X, Y, N} then have rank 2). The vehicle's sway is passively stable
// (Y_uv u v, Y_v|v|).
inline constexpr int kSwayAxis = 1;

Velocity5 VelocityReference(const AuvState& measured, const TrackingReference& reference,
                            const OuterLoopGains& gains);
// τ_Y of both controllers (see kSwayAxis).
double SwayFeedforward(const AuvModel& nominal, const AuvState& measured, const TrackingReference& reference);

}  // namespace ftalloc::reference
