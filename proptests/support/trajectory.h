// Control-loop trajectories for the warm-start properties: a generated problem, then cycles
// each of which drifts the demand a little, jumps to a new demand of any kind, asks for zero
// (or next to it), or changes one actuator's health — what a warm allocator meets between two
// calls in a loop. B, bounds and weights stay; the health and the demand move.
#pragma once

#include <string>

#include "generators.h"

namespace ftalloc::proptest {

enum class CycleChange { kDrift, kJump, kZero, kHealth };

inline const char* ToString(CycleChange change) {
  switch (change) {
    case CycleChange::kDrift: return "drift";
    case CycleChange::kJump: return "jump";
    case CycleChange::kZero: return "zero";
    case CycleChange::kHealth: return "health";
  }
  return "?";
}

inline DemandKind AnyDemandKind() {
  return *rc::gen::element(DemandKind::kAttainable, DemandKind::kBoundary, DemandKind::kUnattainable);
}

// One actuator fails, degrades, sticks or recovers; never the last working one.
inline std::string ChangeHealth(Problem& p) {
  const int n = p.actuators();
  if (p.health.empty()) p.health.assign(static_cast<std::size_t>(n), ActuatorHealth{});
  const int j = Pick(0, n);
  ActuatorHealth& health = p.health[static_cast<std::size_t>(j)];
  const ActuatorHealth before = health;
  health = ActuatorHealth{};
  std::string what = "actuator " + std::to_string(j) + " ";
  switch (Pick(0, 4)) {
    case 0: health.effectiveness = 0.0; what += "fails"; break;
    case 1: health.effectiveness = *rc::gen::element(0.05, 0.095, 0.5); what += "degrades"; break;
    case 2: health.stuck = Number(p.lower[j], p.upper[j]); what += "sticks"; break;
    default: what += "recovers"; break;
  }
  if (AllFailed(p)) {
    health = before;
    what += " (kept: the last working one)";
  }
  return what;
}

// Moves `p` to the next cycle by `change`; returns a description for the log.
inline std::string NextCycle(Problem& p, CycleChange change) {
  switch (change) {
    case CycleChange::kDrift: {
      Problem target = p;
      GenerateDemand(target, AnyDemandKind());
      p.tau += Number(0.01, 0.2) * (target.tau - p.tau);  // a step towards another demand
      return "drift";
    }
    case CycleChange::kJump: {
      const DemandKind kind = AnyDemandKind();
      GenerateDemand(p, kind);
      return std::string("jump to ") + ToString(kind);
    }
    case CycleChange::kZero: {
      const double scale = *rc::gen::element(0.0, 0.0, 1e-300, 1e-12);
      p.tau *= scale;
      return "zero demand (τ × " + std::to_string(scale) + ")";
    }
    case CycleChange::kHealth: return ChangeHealth(p);
  }
  return "?";
}

inline CycleChange AnyCycleChange() {
  return *rc::gen::element(CycleChange::kDrift, CycleChange::kDrift, CycleChange::kJump, CycleChange::kZero,
                           CycleChange::kHealth);
}

}  // namespace ftalloc::proptest
