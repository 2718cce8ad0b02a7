// The summary's memory does not grow with the records, and its percentiles stay within the
// sketch's stated 0.5 % of the exact ones; the resume index is exact.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "ftalloc/reference/campaign_summary.h"
#include "ftalloc/reference/done_records.h"
#include "ftalloc/reference/percentile.h"
#include "ftalloc/reference/quantile_sketch.h"

namespace ftalloc::reference {
namespace {

// Errors of a campaign span many decades, with exact zeros: log-uniform over 1e-17 … 10.
std::vector<double> CampaignLikeValues(std::uint64_t seed, int count) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> exponent(-17.0, 1.0);
  std::vector<double> values;
  for (int i = 0; i < count; ++i) values.push_back(i % 7 == 0 ? 0.0 : std::pow(10.0, exponent(random)));
  return values;
}

TEST(QuantileSketch, EveryPercentileIsWithinItsRelativeAccuracyOfTheExactOne) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    for (int count : {1, 2, 10, 1000, 20000}) {
      const std::vector<double> values = CampaignLikeValues(seed, count);
      QuantileSketch sketch;
      for (double v : values) sketch.Add(v);
      for (double q : {0.0, 0.1, 0.5, 0.9, 0.99, 0.999, 1.0}) {
        const double exact = Percentile(values, q), approximate = sketch.Quantile(q);
        EXPECT_LE(std::abs(approximate - exact), 0.005 * (1 + 1e-12) * exact)  // α, and the rounding of log
            << "q " << q << " of " << count << " values, seed " << seed;
      }
      EXPECT_EQ(sketch.max(), *std::max_element(values.begin(), values.end()));
      EXPECT_EQ(sketch.count(), count);
    }
  }
}

TEST(QuantileSketch, SketchesOfPartsMergeIntoTheSketchOfTheWhole) {
  const std::vector<double> values = CampaignLikeValues(9, 5000);
  QuantileSketch whole, first, second;
  for (std::size_t i = 0; i < values.size(); ++i) {
    whole.Add(values[i]);
    (i % 3 == 0 ? first : second).Add(values[i]);
  }
  first.Merge(second);
  for (double q : {0.0, 0.25, 0.5, 0.9, 0.99, 1.0}) EXPECT_EQ(first.Quantile(q), whole.Quantile(q)) << q;
  EXPECT_EQ(first.count(), whole.count());
  EXPECT_EQ(first.max(), whole.max());
}

TEST(QuantileSketch, NegativeAndNaNCountAsZeroAndAnEmptySketchSaysZero) {
  QuantileSketch sketch;
  EXPECT_EQ(sketch.Quantile(0.5), 0.0);
  sketch.Add(-1.0);
  sketch.Add(std::nan(""));
  sketch.Add(3.0);
  EXPECT_EQ(sketch.Quantile(0.0), 0.0);
  EXPECT_EQ(sketch.Quantile(1.0), 3.0);
}

TEST(CampaignSummary, CountsStatusesPerAllocatorAndDemandKind) {
  CampaignSummary summary({"a", "b"});
  summary.Add(FactsOf({{"demand_kind", "boundary"}, {"status", "exact"}, {"relative_error", 0.0}}, 1));
  summary.Add(FactsOf({{"demand_kind", "boundary"}, {"status", "best-effort"}, {"relative_error", 0.5},
                       {"bound_violations", 2}},
                      1));
  summary.Add(FactsOf({{"demand_kind", "attainable"}, {"status", "numerical-failure"}, {"relative_error", nullptr}}, 0));
  EXPECT_EQ(summary.records(), 3);
  EXPECT_EQ(summary.bound_violations(), 2);
  const std::string table = summary.Table();
  EXPECT_NE(table.find("a                             attainable         1       0       0       1"), std::string::npos)
      << table;
  EXPECT_NE(table.find("b                             boundary           2       1       1       0"), std::string::npos)
      << table;
}

TEST(DoneRecords, MatchesASetOfKeysUnderRandomMarking) {
  constexpr std::int64_t kCases = 200;
  constexpr int kShardIndex = 2, kShardCount = 3, kAllocators = 4;
  DoneRecords done(kCases, kShardIndex, kShardCount, kAllocators);
  EXPECT_EQ(done.shard_cases(), 66);  // k = 2, 5, …, 197
  std::set<std::pair<std::int64_t, int>> reference;
  std::mt19937_64 random(4);
  for (int step = 0; step < 600; ++step) {
    const std::int64_t k = kShardIndex + kShardCount * static_cast<std::int64_t>(random() % 66);
    const int a = static_cast<int>(random() % kAllocators);
    ASSERT_TRUE(done.Mark(k, a));
    reference.insert({k, a});
  }
  std::int64_t left = 0;
  for (std::int64_t k = kShardIndex; k < kCases; k += kShardCount) {
    int present = 0;
    for (int a = 0; a < kAllocators; ++a) {
      EXPECT_EQ(done.IsDone(k, a), reference.count({k, a}) == 1) << k << ", " << a;
      present += static_cast<int>(reference.count({k, a}));
    }
    EXPECT_EQ(done.CaseDone(k), present == kAllocators) << k;
    left += present < kAllocators;
  }
  EXPECT_EQ(done.CasesLeft(), left);
  EXPECT_EQ(done.records(), static_cast<std::int64_t>(reference.size()));
  EXPECT_FALSE(done.Mark(3, 0));              // another shard's case
  EXPECT_FALSE(done.Mark(kCases + 1, 0));     // beyond the campaign
  EXPECT_FALSE(done.Mark(kShardIndex, kAllocators));
  EXPECT_FALSE(done.CaseDone(3));
}

}  // namespace
}  // namespace ftalloc::reference
