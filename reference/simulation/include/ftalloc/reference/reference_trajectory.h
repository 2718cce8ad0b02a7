// The reference a controller tracks: surge speed, depth and heading, each a sequence of
// changes blended smoothly (half-cosine over a stated duration) so that the reference, its
// rate and its acceleration are all defined.
#pragma once

#include <vector>

namespace ftalloc::reference {

struct ReferenceChange {
  double time = 0.0;      // s, when the change starts
  double value = 0.0;     // the new value (m/s, m or rad)
  double duration = 0.0;  // s over which the half-cosine blend runs (0 = a step)
};

// One channel: value r(t), rate ṙ(t), acceleration r̈(t).
struct ReferenceSample {
  double value = 0.0, rate = 0.0, acceleration = 0.0;
};

class ReferenceChannel {
 public:
  ReferenceChannel() = default;
  // Changes sorted by time; before the first, the value is `initial`.
  ReferenceChannel(double initial, std::vector<ReferenceChange> changes);
  ReferenceSample At(double t) const;
  const std::vector<ReferenceChange>& changes() const { return changes_; }

 private:
  double initial_ = 0.0;
  std::vector<ReferenceChange> changes_;
};

struct TrackingReference {
  ReferenceSample surge;  // u_ref, m/s
  ReferenceSample depth;  // z_ref, m (down positive)
  ReferenceSample yaw;    // ψ_ref, rad
};

struct ReferenceTrajectory {
  ReferenceChannel surge, depth, yaw;
  TrackingReference At(double t) const { return {surge.At(t), depth.At(t), yaw.At(t)}; }
};

}  // namespace ftalloc::reference
