// Campaign cases are a function of (seed, k); a run gives one record per allocator.
#include "ftalloc/reference/campaign.h"

#include <gtest/gtest.h>

#include "ftalloc/reference/all_allocators.h"
#include "shipped_vehicles.h"

namespace ftalloc::reference {
namespace {

std::vector<Vehicle> Shipped() { return {LoadShippedVehicle("bluerov2_heavy"), LoadShippedVehicle("paper_auv")}; }

TEST(Campaign, CaseDependsOnlyOnSeedAndIndex) {
  const auto vehicles = Shipped();
  CampaignOptions options;
  options.seed = 7;
  const CampaignCase a = MakeCampaignCase(vehicles, options, 41);
  MakeCampaignCase(vehicles, options, 3);  // nothing carried between calls
  const CampaignCase b = MakeCampaignCase(vehicles, options, 41);
  EXPECT_EQ(a.vehicle, b.vehicle);
  EXPECT_EQ(a.demand_kind, b.demand_kind);
  EXPECT_EQ(a.tau, b.tau);
  ASSERT_EQ(a.health.size(), b.health.size());
  for (std::size_t j = 0; j < a.health.size(); ++j) {
    EXPECT_EQ(a.health[j].effectiveness, b.health[j].effectiveness);
    EXPECT_EQ(a.health[j].range, b.health[j].range);
    EXPECT_EQ(a.health[j].stuck, b.health[j].stuck);
  }
  options.seed = 8;
  const Eigen::VectorXd other = MakeCampaignCase(vehicles, options, 41).tau;  // may be another vehicle's
  EXPECT_TRUE(other.size() != a.tau.size() || other != a.tau);
}

TEST(Campaign, DrawsEveryFaultKindAndDemandKindAndVehicle) {
  const auto vehicles = Shipped();
  CampaignOptions options;
  int failed = 0, partial = 0, congested = 0, stuck = 0, kinds[3] = {0, 0, 0}, per_vehicle[2] = {0, 0};
  for (int k = 0; k < 200; ++k) {
    const CampaignCase c = MakeCampaignCase(vehicles, options, k);
    ++per_vehicle[c.vehicle];
    kinds[c.demand_kind == "attainable" ? 0 : c.demand_kind == "boundary" ? 1 : 2]++;
    for (const ActuatorHealth& h : c.health) {
      failed += h.effectiveness == 0.0;
      partial += h.effectiveness > 0.0 && h.effectiveness < 1.0;
      congested += h.range < 1.0;
      stuck += h.stuck.has_value();
    }
  }
  EXPECT_GT(failed, 0);
  EXPECT_GT(partial, 0);
  EXPECT_GT(congested, 0);
  EXPECT_GT(stuck, 0);
  for (int n : kinds) EXPECT_GT(n, 20);
  for (int n : per_vehicle) EXPECT_GT(n, 50);
}

TEST(Campaign, RunGivesOneRecordPerAllocatorWithinBounds) {
  CampaignRunner runner;
  std::string error;
  ASSERT_TRUE(runner.Init(Shipped(), CampaignOptions{}, AllAllocators(), &error)) << error;
  const auto& allocators = runner.options().allocators;
  ASSERT_EQ(allocators, AllAllocators().names());
  for (int k = 0; k < 5; ++k) {
    const auto records = runner.Run(k, {});
    ASSERT_EQ(records.size(), allocators.size());
    for (std::size_t a = 0; a < records.size(); ++a) {
      EXPECT_EQ(records[a]["allocator"], allocators[a]);
      EXPECT_EQ(records[a]["case"], k);
      if (records[a]["bound_violations"].is_number()) {
        EXPECT_EQ(records[a]["bound_violations"], 0);
      }
    }
    std::vector<bool> skip(allocators.size(), true);
    skip[1] = false;
    const auto one = runner.Run(k, skip);
    ASSERT_EQ(one.size(), 1u);
    nlohmann::json a = one[0], b = records[1];
    a.erase("latency_us");
    b.erase("latency_us");
    EXPECT_EQ(a, b);
  }
}

TEST(Campaign, UnknownAllocatorIsNamed) {
  CampaignRunner runner;
  CampaignOptions options;
  options.allocators = {"active-set-sls", "no-such"};
  std::string error;
  EXPECT_FALSE(runner.Init(Shipped(), options, AllAllocators(), &error));
  EXPECT_NE(error.find("'no-such'"), std::string::npos) << error;
}

}  // namespace
}  // namespace ftalloc::reference
