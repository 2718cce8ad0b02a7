// data/vehicles/library: every file loads without warnings, and a few physical facts per vehicle.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <filesystem>
#include <string>
#include <vector>

#include "ftalloc/reference/generated_fault_cases.h"
#include "ftalloc/reference/vehicle_json.h"

namespace ftalloc::reference {
namespace {

const std::string kLibrary = std::string(FTALLOC_DATA_DIR) + "/vehicles/library/";

Vehicle LoadLibraryVehicle(const std::string& name) {
  Vehicle v;
  std::string error;
  std::vector<std::string> warnings;
  EXPECT_TRUE(LoadVehicle(kLibrary + name + ".json", &v, &error, &warnings)) << error;
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  return v;
}

// B with each column scaled by the case's effectiveness (0: the actuator is gone).
Eigen::MatrixXd FaultedEffectiveness(const Vehicle& v, const FaultCase& fault) {
  Eigen::MatrixXd B = v.Effectiveness();
  for (int j = 0; j < v.actuator_count(); ++j) B.col(j) *= fault.health[static_cast<std::size_t>(j)].effectiveness;
  return B;
}

int Rank(const Eigen::MatrixXd& B) { return static_cast<int>(Eigen::FullPivLU<Eigen::MatrixXd>(B).rank()); }

// The largest force/moment along row i with the others free: Σ_j max(B_ij l_j, B_ij u_j).
double SupportMax(const Vehicle& v, int row) {
  const Eigen::MatrixXd B = v.Effectiveness();
  double sum = 0.0;
  for (int j = 0; j < v.actuator_count(); ++j) sum += std::max(B(row, j) * v.Lower()(j), B(row, j) * v.Upper()(j));
  return sum;
}

std::vector<FaultCase> Generated(const Vehicle& v, GeneratedFaults kind) {
  std::vector<FaultCase> cases;
  std::string error;
  EXPECT_TRUE(GenerateFaultCases(v, kind, 1000, &cases, &error)) << error;
  return cases;
}

TEST(VehicleLibrary, EveryFileLoadsWithoutWarningsAndCitesSources) {
  std::vector<Vehicle> vehicles;
  std::string error;
  std::vector<std::string> warnings;
  ASSERT_TRUE(LoadVehicles(kLibrary, &vehicles, &error, &warnings)) << error;
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_EQ(vehicles.size(), 7u);
  for (const Vehicle& v : vehicles) {
    EXPECT_FALSE(v.sources.empty()) << v.name;
    EXPECT_EQ(Rank(v.Effectiveness()), v.axis_count()) << v.name << ": every axis allocated is reachable";
  }
}

TEST(VehicleLibrary, QuadrotorXHasRankFourAndPx4YawSigns) {
  const Vehicle v = LoadLibraryVehicle("quadrotor_x");
  const Eigen::MatrixXd B = v.Effectiveness();  // rows Z K M N
  ASSERT_EQ(B.rows(), 4);
  EXPECT_EQ(Rank(B), 4);
  // Motors 1, 2 counter-clockwise (KM > 0), 3, 4 clockwise: N row CT·KM·(+1, +1, −1, −1).
  EXPECT_GT(B(3, 0), 0.0);
  EXPECT_GT(B(3, 1), 0.0);
  EXPECT_LT(B(3, 2), 0.0);
  EXPECT_LT(B(3, 3), 0.0);
  for (int j = 0; j < 4; ++j) EXPECT_LT(B(0, j), 0.0) << "every rotor lifts (−z in FRD)";
  // Motor 1 front right: rolls left (K < 0), pitches up (M > 0).
  EXPECT_LT(B(1, 0), 0.0);
  EXPECT_GT(B(2, 0), 0.0);
  for (const FaultCase& f : Generated(v, GeneratedFaults::kAllSingle)) {
    EXPECT_EQ(Rank(FaultedEffectiveness(v, f)), 3) << f.name << ": a quadrotor loses an axis";
  }
}

TEST(VehicleLibrary, HexarotorXKeepsRankFourAfterEverySingleMotorFailure) {
  const Vehicle v = LoadLibraryVehicle("hexarotor_x");
  EXPECT_EQ(Rank(v.Effectiveness()), 4);
  const std::vector<FaultCase> singles = Generated(v, GeneratedFaults::kAllSingle);
  ASSERT_EQ(singles.size(), 6u);
  for (const FaultCase& f : singles) EXPECT_EQ(Rank(FaultedEffectiveness(v, f)), 4) << f.name;
  // Hover weight 24.5 N is within the thrust left by any five motors (5 · 9 N).
  EXPECT_GT(-5.0 * v.Effectiveness()(0, 0), 24.5);
}

TEST(VehicleLibrary, OctorotorCoaxialKeepsRankFourAfterEveryDoubleFailure) {
  const Vehicle v = LoadLibraryVehicle("octorotor_coaxial");
  const std::vector<FaultCase> cases = Generated(v, GeneratedFaults::kAllPairs);
  ASSERT_EQ(cases.size(), 8u + 28u);
  for (const FaultCase& f : cases) EXPECT_EQ(Rank(FaultedEffectiveness(v, f)), 4) << f.name;
  // On each arm the two rotors spin against each other: opposite yaw signs.
  const Eigen::MatrixXd B = v.Effectiveness();
  EXPECT_LT(B(3, 0) * B(3, 5), 0.0);  // front right: m1 upper, m6 lower
}

TEST(VehicleLibrary, StandardVtolHoverAndForwardFlight) {
  const Vehicle hover = LoadLibraryVehicle("standard_vtol_hover");
  EXPECT_EQ(Rank(hover.Effectiveness()), 5);  // X Z K M N
  const Eigen::MatrixXd H = hover.Effectiveness();
  for (int j = 0; j < 4; ++j) EXPECT_DOUBLE_EQ(H(0, j), 0.0) << "lift rotors give no X";
  EXPECT_GT(H(0, 4), 0.0) << "the pusher pushes forward";
  const Vehicle forward = LoadLibraryVehicle("standard_vtol_forward");
  const Eigen::MatrixXd F = forward.Effectiveness();  // rows X K M N
  EXPECT_EQ(Rank(F), 4);
  EXPECT_LT(F(1, 0), 0.0);  // left aileron TRQ_R < 0 (PX4)
  EXPECT_GT(F(1, 1), 0.0);  // right aileron TRQ_R > 0
  EXPECT_LT(F(1, 1) * F(3, 1), 0.0) << "adverse yaw opposes the roll";
  EXPECT_GT(F(2, 2), 0.0);  // elevator TRQ_P > 0
  EXPECT_GT(F(3, 3), 0.0);  // rudder TRQ_Y > 0
}

TEST(VehicleLibrary, BlueRov2ReachesFiveAxesAndLosesNoneToOneThruster) {
  const Vehicle v = LoadLibraryVehicle("bluerov2");
  EXPECT_EQ(Rank(v.Effectiveness()), 5);  // X Y Z K N
  for (const FaultCase& f : Generated(v, GeneratedFaults::kAllSingle)) {
    const int expected = f.name == "T5-failed" || f.name == "T6-failed" ? 4 : 5;  // Z and K share two thrusters
    EXPECT_EQ(Rank(FaultedEffectiveness(v, f)), expected) << f.name;
  }
}

TEST(VehicleLibrary, OffshoreVesselHasSurgeSwayAndYawAuthority) {
  const Vehicle v = LoadLibraryVehicle("offshore_vessel");
  ASSERT_EQ(v.axis_count(), 3);  // X Y N
  EXPECT_EQ(Rank(v.Effectiveness()), 3);
  // Surge: two mains ahead (2 · 490 kN) and both azimuths' x component (2 · 150/√2 kN).
  EXPECT_NEAR(SupportMax(v, 0), 980e3 + 2 * 150e3 / std::sqrt(2.0), 1.0);
  // Sway: tunnel and both azimuths' y component.
  EXPECT_NEAR(SupportMax(v, 1), 110e3 + 2 * 150e3 / std::sqrt(2.0), 1.0);
  EXPECT_GT(SupportMax(v, 2), 0.0);
  // An azimuth is one physical actuator: its generated failure takes both commands.
  const std::vector<FaultCase> singles = Generated(v, GeneratedFaults::kAllSingle);
  ASSERT_EQ(singles.size(), 5u);
  for (const FaultCase& f : singles) EXPECT_EQ(Rank(FaultedEffectiveness(v, f)), 3) << f.name;
}

}  // namespace
}  // namespace ftalloc::reference
