// Sliding-mode controller (the paper's robust extension), on the velocity error of the cascade
// of controller.h: sliding variable s = ν − ν_ref per channel [u v w q r], and
//   τ_d = M (ν̇_ref − C s − K sat(s / Φ)) − n̂(ν, θ)
// with n̂ the nominal model's non-actuator forces (equivalent control), C, K, Φ diagonal, and
// sat the boundary layer against chattering (|s| ≤ Φ: linear, K/Φ per second). ν̇_ref is the
// reference's own acceleration [u̇_ref, 0, z̈_ref, 0, ψ̈_ref]. With K larger than the model error
// per unit mass, s reaches the layer in finite time (the reaching condition s ṡ ≤ −K|s|).
#pragma once

#include "ftalloc/reference/controller.h"

namespace ftalloc::reference {

struct SlidingModeOptions {
  OuterLoopGains outer;
  Velocity5 linear_gain = (Velocity5() << 0.5, 0.5, 0.8, 1.5, 1.0).finished();     // C, 1/s
  Velocity5 switching_gain = (Velocity5() << 0.05, 0.02, 0.05, 0.1, 0.05).finished();  // K, m/s² or rad/s²
  Velocity5 boundary_layer = (Velocity5() << 0.1, 0.05, 0.1, 0.1, 0.05).finished();   // Φ, m/s or rad/s
};

class SlidingModeController final : public Controller {
 public:
  SlidingModeController(const AuvModel& nominal, const SlidingModeOptions& options = {})
      : model_(nominal), options_(options) {}
  std::string_view name() const override { return "sliding-mode"; }
  Wrench5 Compute(const AuvState& measured, const TrackingReference& reference) override;

 private:
  AuvModel model_;
  SlidingModeOptions options_;
};

// ν̇_ref from the reference alone: [u̇_ref, 0, z̈_ref, 0, ψ̈_ref].
Velocity5 ReferenceAcceleration(const TrackingReference& reference);

}  // namespace ftalloc::reference
