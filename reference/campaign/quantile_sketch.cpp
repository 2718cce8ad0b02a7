#include "ftalloc/reference/quantile_sketch.h"

#include <algorithm>
#include <cmath>

namespace ftalloc::reference {
namespace {
constexpr double kSmallest = 1e-300;  // below: counted as 0
}

QuantileSketch::QuantileSketch(double relative_accuracy)
    : log_gamma_(std::log((1.0 + relative_accuracy) / (1.0 - relative_accuracy))),
      gamma_((1.0 + relative_accuracy) / (1.0 - relative_accuracy)) {}

int QuantileSketch::BucketOf(double x) const { return static_cast<int>(std::ceil(std::log(x) / log_gamma_)); }

std::int64_t& QuantileSketch::Bucket(int bucket) {
  if (counts_.empty()) {
    offset_ = bucket;
    counts_.assign(1, 0);
  } else if (bucket < offset_) {
    counts_.insert(counts_.begin(), static_cast<std::size_t>(offset_ - bucket), 0);
    offset_ = bucket;
  } else if (bucket >= offset_ + static_cast<int>(counts_.size())) {
    counts_.resize(static_cast<std::size_t>(bucket - offset_ + 1), 0);
  }
  return counts_[static_cast<std::size_t>(bucket - offset_)];
}

void QuantileSketch::Add(double x) {
  if (!(x >= kSmallest)) x = 0.0;  // NaN and negatives too
  min_ = count_ == 0 ? x : std::min(min_, x);
  max_ = count_ == 0 ? x : std::max(max_, x);
  ++count_;
  if (x == 0.0) {
    ++zeros_;
  } else {
    ++Bucket(BucketOf(x));
  }
}

void QuantileSketch::Merge(const QuantileSketch& other) {
  if (other.count_ == 0) return;
  min_ = count_ == 0 ? other.min_ : std::min(min_, other.min_);
  max_ = count_ == 0 ? other.max_ : std::max(max_, other.max_);
  count_ += other.count_;
  zeros_ += other.zeros_;
  for (std::size_t i = 0; i < other.counts_.size(); ++i) {
    if (other.counts_[i] != 0) Bucket(other.offset_ + static_cast<int>(i)) += other.counts_[i];
  }
}

double QuantileSketch::Quantile(double q) const {
  if (count_ == 0) return 0.0;
  const std::int64_t rank =
      std::min(count_ - 1, static_cast<std::int64_t>(q * static_cast<double>(count_)));
  if (rank == count_ - 1) return max_;  // the extremes are kept exactly
  if (rank == 0) return min_;
  if (rank < zeros_) return 0.0;
  std::int64_t seen = zeros_;
  for (std::size_t i = 0; i < counts_.size(); ++i) {
    seen += counts_[i];
    if (seen > rank) {
      const double value = 2.0 * std::pow(gamma_, offset_ + static_cast<int>(i)) / (gamma_ + 1.0);
      return std::clamp(value, min_, max_);
    }
  }
  return max_;
}

}  // namespace ftalloc::reference
