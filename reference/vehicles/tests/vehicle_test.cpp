// Effectiveness matrices computed from geometry, checked against published numbers.
#include <gtest/gtest.h>

#include "ftalloc/reference/json_reader.h"
#include "ftalloc/reference/vehicle_json.h"
#include "shipped_vehicles.h"

namespace ftalloc::reference {
namespace {

Vehicle Load(const std::string& name) { return LoadShippedVehicle(name); }

TEST(Vehicle, BlueRov2HeavyGeometryReproducesThePublishedMatrix) {
  const Vehicle v = Load("bluerov2_heavy");
  ASSERT_TRUE(v.published_effectiveness.has_value());
  const Eigen::MatrixXd B = v.Effectiveness();
  ASSERT_EQ(B.rows(), 6);
  ASSERT_EQ(B.cols(), 8);
  // The published matrix has 3-4 significant digits (0.707 for 1/√2, 0.1888): 5e-4 absolute
  // is half a unit in the last digit of the coarsest entry.
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 8; ++j) {
      EXPECT_NEAR(B(i, j), (*v.published_effectiveness)(i, j), 5e-4) << "row " << i << " col " << j;
    }
  }
}

TEST(Vehicle, BlueRov2HeavyHasAsymmetricT200Bounds) {
  const Vehicle v = Load("bluerov2_heavy");
  for (const Actuator& a : v.actuators) {
    EXPECT_DOUBLE_EQ(a.lower, -40.2);
    EXPECT_DOUBLE_EQ(a.upper, 51.5);
  }
}

TEST(Vehicle, PaperAuvFinPairsReproducePresteroCoefficients) {
  const Vehicle v = Load("paper_auv");
  ASSERT_EQ(v.axis_count(), 5);  // X Y Z M N
  ASSERT_EQ(v.actuator_count(), 8);
  const double speed = 1.5;  // m/s; Prestero's coefficients multiply u²
  const Eigen::MatrixXd B = v.Effectiveness(speed);
  const double u2 = speed * speed;
  const int Y = 1, Z = 2, M = 3, N = 4;
  const int rudder_upper = v.ActuatorIndex("rudder-upper"), rudder_lower = v.ActuatorIndex("rudder-lower");
  const int plane_port = v.ActuatorIndex("stern-plane-port");
  const int plane_starboard = v.ActuatorIndex("stern-plane-starboard");
  // Prestero: Y_uuδr = 9.64, N_uuδr = −6.15, Z_uuδs = −9.64, M_uuδs = −6.15 (per pair).
  EXPECT_NEAR(B(Y, rudder_upper) + B(Y, rudder_lower), 9.64 * u2, 1e-9);
  EXPECT_NEAR(B(N, rudder_upper) + B(N, rudder_lower), -6.15 * u2, 0.01 * u2);
  EXPECT_NEAR(B(Z, plane_port) + B(Z, plane_starboard), -9.64 * u2, 1e-9);
  EXPECT_NEAR(B(M, plane_port) + B(M, plane_starboard), -6.15 * u2, 0.01 * u2);
}

TEST(Vehicle, FinColumnsScaleWithSpeedSquaredAndThrustersDoNot) {
  const Vehicle v = Load("paper_auv");
  const Eigen::MatrixXd slow = v.Effectiveness(0.5), fast = v.Effectiveness(1.0);
  for (int j = 0; j < v.actuator_count(); ++j) {
    const double expected = v.actuators[j].type == ActuatorType::kFin ? 4.0 : 1.0;
    EXPECT_NEAR((fast.col(j) - expected * slow.col(j)).norm(), 0.0, 1e-12 * fast.col(j).norm())
        << v.actuators[j].name;
  }
}

TEST(Vehicle, PaperAuvSternThrustersGiveSurgeAndDifferentialYaw) {
  const Vehicle v = Load("paper_auv");
  const Eigen::MatrixXd B = v.Effectiveness();
  const int port = v.ActuatorIndex("stern-port"), starboard = v.ActuatorIndex("stern-starboard");
  EXPECT_DOUBLE_EQ(B(0, port), 1.0);
  EXPECT_DOUBLE_EQ(B(0, starboard), 1.0);
  EXPECT_NEAR(B(4, port), -B(4, starboard), 1e-15);
  EXPECT_GT(B(4, port), 0.0);  // port thruster pushes the bow to starboard: +N
}

TEST(Vehicle, FaultCasesNameExistingActuators) {
  for (const char* name : {"paper_auv", "bluerov2_heavy"}) {
    const Vehicle v = Load(name);
    EXPECT_GE(v.fault_cases.size(), 4u) << name;
    for (const FaultCase& f : v.fault_cases) {
      EXPECT_EQ(f.health.size(), v.actuators.size()) << f.name;
    }
  }
}

TEST(VehicleJson, RejectsAnUnknownActuatorInAFaultCaseNamingIt) {
  nlohmann::json j = nlohmann::json::parse(R"({"name": "v", "sources": ["s"], "axes": ["X"],
      "actuators": [{"name": "a", "type": "thruster", "position": [0,0,0], "direction": [1,0,0],
                     "lower": -1, "upper": 1}],
      "fault_cases": [{"name": "f", "health": {"b": {"effectiveness": 0}}}]})");
  Vehicle v;
  std::string error;
  EXPECT_FALSE(ParseVehicle(j, "v.json", &v, &error));
  EXPECT_NE(error.find("fault_cases[0].health.b"), std::string::npos) << error;
}

TEST(VehicleJson, RejectsAZeroDirectionAndAnUnknownAxis) {
  Vehicle v;
  std::string error;
  nlohmann::json j = nlohmann::json::parse(R"({"name": "v", "sources": ["s"], "axes": ["X"],
      "actuators": [{"name": "a", "type": "thruster", "position": [0,0,0], "direction": [0,0,0],
                     "lower": -1, "upper": 1}]})");
  EXPECT_FALSE(ParseVehicle(j, "v.json", &v, &error));
  EXPECT_NE(error.find("actuators[0].direction"), std::string::npos) << error;
  j["axes"] = {"Q"};
  EXPECT_FALSE(ParseVehicle(j, "v.json", &v, &error));
  EXPECT_NE(error.find("axes[0]"), std::string::npos) << error;
}

TEST(VehicleJson, MissingFileIsAnErrorNotACrash) {
  Vehicle v;
  std::string error;
  EXPECT_FALSE(LoadVehicle("/nonexistent/vehicle.json", &v, &error));
  EXPECT_NE(error.find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace ftalloc::reference
