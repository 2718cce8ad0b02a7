// Per-actuator health and the two fault models of the paper's Section 4 (eqs. 31–33).
#pragma once

#include <optional>
#include <string_view>

namespace ftalloc {

// One actuator's health, as the allocator is told it.
struct ActuatorHealth {
  // Fault factor f ∈ [0, 1] (eq. 31): the fraction of nominal effect the actuator still
  // produces. 1 = healthy, 0 = failed (the actuator is removed from the problem).
  double effectiveness = 1.0;
  // Usable fraction of the command range, 1 − s ∈ (0, 1] (s is the paper's congestion,
  // eq. 33): bounds become range · [lower, upper].
  double range = 1.0;
  // Stuck-at command (beyond the paper). A stuck actuator still produces column_i · stuck;
  // that contribution is moved into τ and the actuator is no longer free.
  std::optional<double> stuck;
};

// How a known fault enters the allocation problem.
enum class FaultModel {
  // The paper's model: B is left nominal and the fault only changes the priority weights
  // w_i = exp(1/f_i − 1) (eq. 32), so the allocator avoids degraded actuators.
  kWeightOnly,
  // The priority weights of kWeightOnly and, in addition, B_eff = B · diag(f): the allocator
  // knows a degraded actuator produces only f_i of its nominal effect.
  kEffectivenessAware,
};

std::string_view ToString(FaultModel model) noexcept;
// Parses "weight-only" / "effectiveness-aware"; nullopt otherwise.
std::optional<FaultModel> ParseFaultModel(std::string_view text) noexcept;

// Inverse priority weight ω = exp(1 − 1/f) = 1/w (eq. 32 inverted). w overflows a double for
// f < 0.0014; ω falls smoothly to 0 instead (exp of a large negative number underflows to 0),
// and ω(0) = 0 exactly. ω(1) = 1.
double InverseFaultWeight(double effectiveness) noexcept;

}  // namespace ftalloc
