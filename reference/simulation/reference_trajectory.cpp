#include "ftalloc/reference/reference_trajectory.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ftalloc::reference {

ReferenceChannel::ReferenceChannel(double initial, std::vector<ReferenceChange> changes)
    : initial_(initial), changes_(std::move(changes)) {
  std::stable_sort(changes_.begin(), changes_.end(),
                   [](const ReferenceChange& a, const ReferenceChange& b) { return a.time < b.time; });
}

ReferenceSample ReferenceChannel::At(double t) const {
  ReferenceSample s{initial_, 0.0, 0.0};
  for (const ReferenceChange& c : changes_) {
    if (t < c.time) break;
    const double from = s.value;  // the blend starts from wherever the previous change reached
    const double elapsed = t - c.time;
    if (c.duration <= 0.0 || elapsed >= c.duration) {
      s = {c.value, 0.0, 0.0};
      continue;
    }
    // r = from + Δ (1 − cos(πs))/2, s = elapsed/duration.
    const double w = std::numbers::pi / c.duration, delta = c.value - from;
    s.value = from + 0.5 * delta * (1.0 - std::cos(w * elapsed));
    s.rate = 0.5 * delta * w * std::sin(w * elapsed);
    s.acceleration = 0.5 * delta * w * w * std::cos(w * elapsed);
  }
  return s;
}

}  // namespace ftalloc::reference
