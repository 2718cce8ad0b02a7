#include "ftalloc/health.h"

#include <cmath>

namespace ftalloc {

std::string_view ToString(FaultModel model) noexcept {
  switch (model) {
    case FaultModel::kWeightOnly: return "weight-only";
    case FaultModel::kEffectivenessAware: return "effectiveness-aware";
  }
  return "unknown";
}

std::optional<FaultModel> ParseFaultModel(std::string_view text) noexcept {
  if (text == "weight-only") return FaultModel::kWeightOnly;
  if (text == "effectiveness-aware") return FaultModel::kEffectivenessAware;
  return std::nullopt;
}

double InverseFaultWeight(double effectiveness) noexcept {
  if (effectiveness <= 0.0) return 0.0;
  if (effectiveness == 1.0) return 1.0;  // exp(0), the healthy actuator, without the call
  // ω = exp(1 − 1/f): for f → 0⁺, 1/f → +∞ (or overflows to +inf) and exp(−∞) = 0.
  return std::exp(1.0 - 1.0 / effectiveness);
}

}  // namespace ftalloc
