// GenerateFaultCases: every single and double failure, named, counted and limited.
#include "ftalloc/reference/generated_fault_cases.h"

#include <gtest/gtest.h>

#include "ftalloc/reference/vehicle_json.h"

namespace ftalloc::reference {
namespace {

Vehicle Library(const std::string& name) {
  Vehicle v;
  std::string error;
  EXPECT_TRUE(LoadVehicle(std::string(FTALLOC_DATA_DIR) + "/vehicles/library/" + name + ".json", &v, &error))
      << error;
  return v;
}

TEST(GeneratedFaultCases, ParsesTheTwoKindsOnly) {
  GeneratedFaults kind;
  EXPECT_TRUE(ParseGeneratedFaults("all-single", &kind));
  EXPECT_EQ(kind, GeneratedFaults::kAllSingle);
  EXPECT_TRUE(ParseGeneratedFaults("all-pairs", &kind));
  EXPECT_EQ(kind, GeneratedFaults::kAllPairs);
  EXPECT_FALSE(ParseGeneratedFaults("all", &kind));
}

TEST(GeneratedFaultCases, SinglesThenPairsInColumnOrder) {
  const Vehicle v = Library("quadrotor_x");
  std::vector<FaultCase> cases;
  std::string error;
  ASSERT_TRUE(GenerateFaultCases(v, GeneratedFaults::kAllPairs, 1000, &cases, &error)) << error;
  ASSERT_EQ(cases.size(), 4u + 6u);
  EXPECT_EQ(cases[0].name, "m1-failed");
  EXPECT_EQ(cases[3].name, "m4-failed");
  EXPECT_EQ(cases[4].name, "m1-and-m2-failed");
  EXPECT_EQ(cases[9].name, "m3-and-m4-failed");
  ASSERT_EQ(cases[6].name, "m1-and-m4-failed");
  for (int j = 0; j < 4; ++j) {
    const ActuatorHealth& h = cases[6].health[static_cast<std::size_t>(j)];
    EXPECT_EQ(h.effectiveness, j == 0 || j == 3 ? 0.0 : 1.0);
    EXPECT_EQ(h.range, 1.0);
    EXPECT_FALSE(h.stuck.has_value());
  }
}

TEST(GeneratedFaultCases, AnAzimuthsTwoCommandsFailTogether) {
  const Vehicle v = Library("offshore_vessel");  // 3 thrusters, 2 azimuths = 7 columns
  const std::vector<PhysicalActuator> physical = PhysicalActuators(v);
  ASSERT_EQ(physical.size(), 5u);
  EXPECT_EQ(physical[3].name, "azimuth-forward");
  EXPECT_EQ(physical[3].columns, (std::vector<int>{3, 4}));
  std::vector<FaultCase> cases;
  std::string error;
  ASSERT_TRUE(GenerateFaultCases(v, GeneratedFaults::kAllPairs, 1000, &cases, &error)) << error;
  ASSERT_EQ(cases.size(), 5u + 10u);
  EXPECT_EQ(cases[4].name, "azimuth-aft-failed");
  EXPECT_EQ(cases[4].health[5].effectiveness, 0.0);
  EXPECT_EQ(cases[4].health[6].effectiveness, 0.0);
  EXPECT_EQ(cases[14].name, "azimuth-forward-and-azimuth-aft-failed");
}

TEST(GeneratedFaultCases, AnInscribedPolygonAzimuthsCommandsFailTogether) {
  Vehicle v;
  std::string error;
  const nlohmann::json j = {{"name", "v"},
                            {"axes", {"X", "Y", "N"}},
                            {"actuators",
                             {{{"name", "bow"}, {"type", "thruster"}, {"position", {30, 0, 0}}, {"direction", {0, 1, 0}},
                               {"lower", -1}, {"upper", 1}},
                              {{"name", "az"}, {"type", "azimuth_thruster"}, {"position", {-30, 0, 0}},
                               {"max_thrust", 2}, {"approximation", "inscribed_polygon"}, {"sides", 12}}}}};
  ASSERT_TRUE(ParseVehicle(j, "v.json", &v, &error)) << error;
  const std::vector<PhysicalActuator> physical = PhysicalActuators(v);
  ASSERT_EQ(physical.size(), 2u);
  EXPECT_EQ(physical[1].name, "az");
  EXPECT_EQ(physical[1].columns, (std::vector<int>{1, 2, 3, 4, 5, 6}));
}

TEST(GeneratedFaultCases, RefusesMoreThanTheLimitNamingTheCount) {
  const Vehicle v = Library("octorotor_coaxial");
  std::vector<FaultCase> cases;
  std::string error;
  EXPECT_TRUE(GenerateFaultCases(v, GeneratedFaults::kAllPairs, 36, &cases, &error)) << error;
  EXPECT_EQ(cases.size(), 36u);
  EXPECT_FALSE(GenerateFaultCases(v, GeneratedFaults::kAllPairs, 35, &cases, &error));
  EXPECT_NE(error.find("36 fault cases"), std::string::npos) << error;
  EXPECT_NE(error.find("--max-fault-cases 35"), std::string::npos) << error;
}

}  // namespace
}  // namespace ftalloc::reference
