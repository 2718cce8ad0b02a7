// Per-solve latency as a distribution: every sample goes into a buffer reserved up front (no
// allocation while timing); percentiles are read once at the end (DESIGN.md, "Measuring
// speed": Google Benchmark's own statistics are across repetitions, not solves).
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <vector>

namespace ftalloc::bench {

struct LatencyPercentiles {
  // ns per solve; nearest rank: the ⌈q·N⌉-th smallest of N samples.
  double p50 = 0, p90 = 0, p99 = 0, p999 = 0, max = 0;
  std::size_t samples = 0;
};

class LatencyRecorder {
 public:
  using Clock = std::chrono::steady_clock;

  explicit LatencyRecorder(std::size_t capacity) { samples_ns_.reserve(capacity); }

  // Past the capacity, samples are counted in dropped() but not kept.
  void Add(double ns) noexcept {
    if (samples_ns_.size() < samples_ns_.capacity()) {
      samples_ns_.push_back(ns);
    } else {
      ++dropped_;
    }
  }
  void Add(Clock::time_point start, Clock::time_point stop) noexcept {
    Add(std::chrono::duration<double, std::nano>(stop - start).count());
  }

  std::size_t dropped() const noexcept { return dropped_; }

  // Sorts the samples in place.
  LatencyPercentiles Summarize() {
    LatencyPercentiles p;
    p.samples = samples_ns_.size();
    if (samples_ns_.empty()) return p;
    std::sort(samples_ns_.begin(), samples_ns_.end());
    const std::size_t n = samples_ns_.size();
    auto rank = [&](double q) {
      std::size_t r = static_cast<std::size_t>(q * static_cast<double>(n) + 0.999999);
      return samples_ns_[std::clamp<std::size_t>(r, 1, n) - 1];
    };
    p.p50 = rank(0.50);
    p.p90 = rank(0.90);
    p.p99 = rank(0.99);
    p.p999 = rank(0.999);
    p.max = samples_ns_.back();
    return p;
  }

 private:
  std::vector<double> samples_ns_;
  std::size_t dropped_ = 0;
};

}  // namespace ftalloc::bench
