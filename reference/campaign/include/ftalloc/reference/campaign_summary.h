// A campaign's closing summary, accumulated record by record in memory that does not grow with
// the number of records: per allocator and demand kind, status counts, bound violations and the
// percentiles of the relative error and of the latency (QuantileSketch, within 0.5 %).
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ftalloc/reference/quantile_sketch.h"

namespace ftalloc::reference {

// What one record adds to the summary.
struct CampaignRecordFacts {
  int allocator = 0;    // index into the campaign's allocators
  int demand_kind = 0;  // 0 attainable, 1 boundary, 2 unattainable, 3 another
  int status = 0;       // 0 exact, 1 best-effort, 2 another
  std::optional<double> relative_error;  // absent for an unusable solution
  int bound_violations = 0;
  std::optional<double> latency_us;
};

// The facts of a campaign record whose allocator is allocators[allocator].
CampaignRecordFacts FactsOf(const nlohmann::json& record, int allocator);

class CampaignSummary {
 public:
  CampaignSummary() = default;
  explicit CampaignSummary(std::vector<std::string> allocators);
  void Add(const CampaignRecordFacts& facts);
  std::int64_t records() const { return records_; }
  std::int64_t bound_violations() const { return bound_violations_; }
  // One line per allocator and demand kind, then what the columns mean.
  std::string Table() const;
  // [{"allocator", "demand_kind", "records", "exact", "best_effort", "other", "error_p50", "error_p90",
  //   "error_p99", "error_max", "bound_violations", "latency_p50_us", "latency_p99_us"}], the rows of Table().
  nlohmann::json ToJson() const;

 private:
  struct Total {
    std::array<std::int64_t, 3> status{};  // exact, best-effort, another
    QuantileSketch errors, latency;
    std::int64_t violations = 0;
  };
  std::vector<std::string> allocators_;
  std::vector<std::array<Total, 4>> totals_;  // [allocator][demand kind]
  std::int64_t records_ = 0, bound_violations_ = 0;
};

}  // namespace ftalloc::reference
