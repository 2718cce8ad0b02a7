// Quantiles of a stream in bounded memory, with a relative error bound (the logarithmic buckets
// of DDSketch, Masson, Rim & Lee 2019): bucket i holds the values in (γ^(i−1), γ^i], γ = (1+α)/(1−α),
// and answers with 2γ^i/(γ+1), within α of every value in it. Memory grows with log(max/min) of
// the values, not with their count; sketches of parts add up to the sketch of the whole.
#pragma once

#include <cstdint>
#include <vector>

namespace ftalloc::reference {

class QuantileSketch {
 public:
  QuantileSketch() : QuantileSketch(0.005) {}
  explicit QuantileSketch(double relative_accuracy);

  // x ≥ 0 (a negative or NaN x is counted as 0; values below 1e-300 are 0).
  void Add(double x);
  void Merge(const QuantileSketch& other);  // same relative accuracy

  std::int64_t count() const { return count_; }
  double max() const { return max_; }  // exact; 0 when empty
  // The value of rank ⌊q·n⌋ (0-based, clamped to n − 1) of the sorted values, as Percentile()
  // defines it, within relative_accuracy of the exact one (and within [min, max]); 0 when empty.
  double Quantile(double q) const;

 private:
  int BucketOf(double x) const;
  std::int64_t& Bucket(int bucket);  // created (zero) when absent
  double log_gamma_, gamma_;
  std::vector<std::int64_t> counts_;  // bucket offset_ + i at counts_[i]
  int offset_ = 0;
  std::int64_t zeros_ = 0, count_ = 0;
  double min_ = 0.0, max_ = 0.0;
};

}  // namespace ftalloc::reference
