// The vehicle loader: each kind read from JSON, and each class of mistake refused with the
// JSON path of the bad field.
#include <gtest/gtest.h>

#include <cmath>

#include "ftalloc/reference/json_reader.h"
#include "ftalloc/reference/vehicle_csv.h"
#include "ftalloc/reference/vehicle_json.h"

namespace ftalloc::reference {
namespace {

using nlohmann::json;

json Thruster(const std::string& name) {
  return {{"name", name}, {"type", "thruster"}, {"position", {0, 0, 0}}, {"direction", {1, 0, 0}},
          {"lower", -1}, {"upper", 1}};
}

json Valid() { return {{"name", "v"}, {"axes", {"X"}}, {"actuators", {Thruster("a"), Thruster("b")}}}; }

std::string Refusal(const json& value) {
  Vehicle v;
  std::string error;
  EXPECT_FALSE(ParseVehicle(value, "v.json", &v, &error)) << value.dump();
  return error;
}

#define EXPECT_REFUSED(value, text)                                          \
  do {                                                                       \
    const std::string refusal = Refusal(value);                              \
    EXPECT_NE(refusal.find(text), std::string::npos) << refusal;             \
    EXPECT_EQ(refusal.rfind("v.json: ", 0), 0u) << "names the file first: " << refusal; \
  } while (false)

TEST(VehicleJson, SourcesAreOptional) {
  Vehicle v;
  std::string error;
  EXPECT_TRUE(ParseVehicle(Valid(), "v.json", &v, &error)) << error;
  EXPECT_TRUE(v.sources.empty());
}

TEST(VehicleJson, UnknownKeyNamesItsPathAndSuggestsTheNearestKey) {
  json j = Valid();
  j["nominal_sped"] = 1.0;
  EXPECT_REFUSED(j, "v.json: nominal_sped: unknown key (did you mean \"nominal_speed\"?)");
  j = Valid();
  j["actuators"][1]["positon"] = j["actuators"][1]["position"];
  j["actuators"][1].erase("position");
  EXPECT_REFUSED(j, "actuators[1].positon: unknown key (did you mean \"position\"?)");
  j = Valid();
  j["actuators"][0]["lift_coefficient"] = 1.0;  // a fin's key on a thruster
  EXPECT_REFUSED(j, "actuators[0].lift_coefficient: unknown key");
  j = Valid();
  j["actuators"][0]["torque_coefficient"] = 1.0;  // the issue's dropped key
  EXPECT_REFUSED(j, "actuators[0].torque_coefficient: unknown key");
  j = Valid();
  j["fault_cases"] = {{{"name", "f"}, {"health", {{"a", {{"efectiveness", 0.0}}}}}}};
  EXPECT_REFUSED(j, "fault_cases[0].health.a.efectiveness: unknown key (did you mean \"effectiveness\"?)");
}

TEST(VehicleJson, AKeyFarFromEveryValidOneGetsNoSuggestionButTheList) {
  json j = Valid();
  j["colour"] = "red";
  const std::string refusal = Refusal(j);
  EXPECT_EQ(refusal.find("did you mean"), std::string::npos) << refusal;
  EXPECT_NE(refusal.find("vehicle keys: $schema, name"), std::string::npos) << refusal;
}

TEST(VehicleJson, WrongTypeNamesTheField) {
  json j = Valid();
  j["actuators"][1]["lower"] = "-1";
  EXPECT_REFUSED(j, "actuators[1].lower: expected a number, got string");
  j = Valid();
  j["name"] = 3;
  EXPECT_REFUSED(j, "name: expected a string");
  j = Valid();
  j["actuators"] = {{"a"}};
  EXPECT_REFUSED(j, "actuators[0]: expected an actuator object");
  EXPECT_REFUSED(json::array(), "expected a vehicle object, got array");
}

TEST(VehicleJson, MissingRequiredKeyNamesIt) {
  json j = Valid();
  j["actuators"][0].erase("upper");
  EXPECT_REFUSED(j, "actuators[0].upper: missing (required in a thruster)");
  j = Valid();
  j.erase("axes");
  EXPECT_REFUSED(j, "axes: missing");
  j = Valid();
  j.erase("actuators");
  EXPECT_REFUSED(j, "actuators: missing (or give a raw matrix B)");
  j = Valid();
  j["actuators"][0].erase("type");
  EXPECT_REFUSED(j, "actuators[0].type: missing");
}

TEST(VehicleJson, NonFiniteOrOutOfRangeNumbersNameTheField) {
  json j = Valid();
  j["actuators"][0]["position"][2] = std::nan("");  // only a json built in code can hold NaN
  EXPECT_REFUSED(j, "actuators[0].position: every entry must be finite");
  j = Valid();
  j["nominal_speed"] = -1.0;
  EXPECT_REFUSED(j, "nominal_speed: must be >= 0");
  j = Valid();
  j["fault_cases"] = {{{"name", "f"}, {"health", {{"b", {{"effectiveness", 1.5}}}}}}};
  EXPECT_REFUSED(j, "fault_cases[0].health.b.effectiveness: must be in [0, 1]");
  j["fault_cases"][0]["health"]["b"] = {{"range", 0.0}};
  EXPECT_REFUSED(j, "fault_cases[0].health.b.range: must be in (0, 1]");
  std::string error;
  json parsed;
  EXPECT_FALSE(ParseJsonText(R"({"actuators": [{"lower": 1e999}]})", "v.json", &parsed, &error));
  EXPECT_NE(error.find("actuators[0].lower: malformed JSON"), std::string::npos) << error;
}

TEST(VehicleJson, LowerAboveUpperNamesTheBound) {
  json j = Valid();
  j["actuators"][1]["lower"] = 2;
  EXPECT_REFUSED(j, "actuators[1].lower: lower > upper");
}

TEST(VehicleJson, WrongArrayLengthNamesTheArray) {
  json j = Valid();
  j["actuators"][0]["direction"] = {1, 0};
  EXPECT_REFUSED(j, "actuators[0].direction: expected 3 numbers");
  j = Valid();
  j["published_effectiveness"] = {{"rows", {{1.0}}}};
  EXPECT_REFUSED(j, "published_effectiveness.rows: must be axes × actuators (1 × 2), got 1 × 1");
}

TEST(VehicleJson, EmptyActuatorListAndEmptyAxesAreRefused) {
  json j = Valid();
  j["actuators"] = json::array();
  EXPECT_REFUSED(j, "actuators: expected a non-empty array of actuators, got an empty array");
  j = Valid();
  j["axes"] = json::array();
  EXPECT_REFUSED(j, "axes: expected a non-empty array");
}

TEST(VehicleJson, UnknownActuatorTypeListsTheKinds) {
  json j = Valid();
  j["actuators"][0]["type"] = "propeller";
  EXPECT_REFUSED(j, "actuators[0].type: \"propeller\" is not thruster, fin, rotor, control_surface or azimuth_thruster");
}

TEST(VehicleJson, ARotorThatPullsOrHasNoThrustIsRefused) {
  json rotor = {{"name", "r"}, {"type", "rotor"}, {"position", {0, 0, 0}}, {"axis", {0, 0, -1}},
                {"thrust_coefficient", 5.0}, {"moment_coefficient", 0.05}, {"lower", -1}, {"upper", 1}};
  json j = {{"name", "v"}, {"axes", {"Z"}}, {"actuators", {rotor}}};
  EXPECT_REFUSED(j, "actuators[0].lower: a rotor only pushes along its axis");
  j["actuators"][0]["lower"] = 0;
  j["actuators"][0]["thrust_coefficient"] = 0;
  EXPECT_REFUSED(j, "actuators[0].thrust_coefficient: must be > 0");
}

TEST(VehicleJson, AzimuthThrusterIsTwoCommandsBoxedInsideOrAroundItsDisc) {
  json azimuth = {{"name", "az"}, {"type", "azimuth_thruster"}, {"position", {-30, -5, 0}}, {"max_thrust", 100.0}};
  json j = {{"name", "v"}, {"axes", {"X", "Y", "N"}}, {"actuators", {azimuth}}};
  Vehicle v;
  std::string error;
  ASSERT_TRUE(ParseVehicle(j, "v.json", &v, &error)) << error;
  ASSERT_EQ(v.actuator_count(), 2);
  EXPECT_EQ(v.actuators[0].name, "az.Fx");
  EXPECT_EQ(v.actuators[1].name, "az.Fy");
  const Eigen::MatrixXd B = v.Effectiveness();
  // Fx at r = (−30, −5): N = r_x·0 − r_y·1 = 5; Fy: N = r_x·1 = −30.
  EXPECT_EQ(B, (Eigen::MatrixXd(3, 2) << 1, 0, 0, 1, 5, -30).finished());
  for (const Actuator& a : v.actuators) {
    EXPECT_DOUBLE_EQ(a.upper, 100.0 / std::sqrt(2.0));  // the inscribed square: a corner is on the disc
    EXPECT_DOUBLE_EQ(a.lower, -a.upper);
    EXPECT_LE(std::hypot(a.upper, a.upper), 100.0 * (1 + 1e-15));
  }
  j["actuators"][0]["approximation"] = "circumscribed_box";
  ASSERT_TRUE(ParseVehicle(j, "v.json", &v, &error)) << error;
  EXPECT_DOUBLE_EQ(v.actuators[0].upper, 100.0);
  j["actuators"][0]["approximation"] = "octagon";
  EXPECT_REFUSED(j, "actuators[0].approximation: \"octagon\" is not inscribed_square, inscribed_polygon or "
                    "circumscribed_box");
  j["actuators"][0]["approximation"] = "circumscribed_box";
  j["actuators"][0]["sides"] = 8;
  EXPECT_REFUSED(j, "actuators[0].sides: only with \"approximation\": \"inscribed_polygon\"");
}

// sides = 2p: p commands along θ_k = k·180°/p, each ±F sin(π/2p); their sum is the regular
// 2p-gon with its vertices on the disc (circumradius F, inradius F cos(π/2p)).
TEST(VehicleJson, AzimuthInscribedPolygonIsHalfAsManyCommandsAsSides) {
  json azimuth = {{"name", "az"},       {"type", "azimuth_thruster"},       {"position", {-30, -5, 0}},
                  {"max_thrust", 100.0}, {"approximation", "inscribed_polygon"}};
  json j = {{"name", "v"}, {"axes", {"X", "Y", "N"}}, {"actuators", {azimuth}}};
  Vehicle v;
  std::string error;
  ASSERT_TRUE(ParseVehicle(j, "v.json", &v, &error)) << error;  // default: an octagon
  ASSERT_EQ(v.actuator_count(), 4);
  const char* names[] = {"az.F0", "az.F45", "az.F90", "az.F135"};
  const Eigen::MatrixXd B = v.Effectiveness();
  for (int k = 0; k < 4; ++k) {
    const Actuator& a = v.actuators[static_cast<std::size_t>(k)];
    EXPECT_EQ(a.name, names[k]);
    EXPECT_EQ(a.physical_actuator, "az");
    EXPECT_DOUBLE_EQ(a.upper, 100.0 * std::sin(M_PI / 8));
    EXPECT_DOUBLE_EQ(a.lower, -a.upper);
    const double angle = k * M_PI / 4;
    EXPECT_NEAR(B(0, k), std::cos(angle), 1e-15);
    EXPECT_NEAR(B(1, k), std::sin(angle), 1e-15);
    EXPECT_NEAR(B(2, k), -30.0 * std::sin(angle) + 5.0 * std::cos(angle), 1e-13);  // r_x d_y − r_y d_x
  }
  // A vertex of the octagon (every command at its bound, signs of cos(θ_k − 22.5°)) is on the disc.
  Eigen::Vector2d vertex = Eigen::Vector2d::Zero();
  for (int k = 0; k < 4; ++k) vertex += v.actuators[static_cast<std::size_t>(k)].upper * B.block<2, 1>(0, k) *
                                        (std::cos(k * M_PI / 4 - M_PI / 8) > 0 ? 1.0 : -1.0);
  EXPECT_NEAR(vertex.norm(), 100.0, 1e-12);
  j["actuators"][0]["sides"] = 12;
  ASSERT_TRUE(ParseVehicle(j, "v.json", &v, &error)) << error;
  EXPECT_EQ(v.actuator_count(), 6);
  EXPECT_EQ(v.actuators[1].name, "az.F30");
  for (const json& sides : {json(7), json(2), json(38), json(8.5), json("8")}) {
    j["actuators"][0]["sides"] = sides;
    EXPECT_FALSE(ParseVehicle(j, "v.json", &v, &error)) << sides;
    EXPECT_NE(error.find("actuators[0].sides: "), std::string::npos) << error;
  }
  // A health entry may name the azimuth: it applies to every one of its commands.
  j["actuators"][0]["sides"] = 8;
  j["fault_cases"] = {{{"name", "az failed"}, {"health", {{"az", {{"effectiveness", 0.0}}}}}}};
  ASSERT_TRUE(ParseVehicle(j, "v.json", &v, &error)) << error;
  for (const ActuatorHealth& h : v.fault_cases[0].health) EXPECT_EQ(h.effectiveness, 0.0);
}

TEST(VehicleJson, RawMatrixGivesBBoundsAndNamesAsWritten) {
  json j = {{"name", "v"}, {"axes", {"X", "N"}}, {"B", {{1, 1, 0}, {1, -1, 1}}}, {"lower", {-1, -1, -1}},
            {"upper", {2, 2, 1}}, {"actuator_names", {"port", "starboard", "bow"}}};
  Vehicle v;
  std::string error;
  ASSERT_TRUE(ParseVehicle(j, "v.json", &v, &error)) << error;
  EXPECT_EQ(v.Effectiveness(), (Eigen::MatrixXd(2, 3) << 1, 1, 0, 1, -1, 1).finished());
  EXPECT_EQ(v.Effectiveness(7.0), v.Effectiveness());
  EXPECT_EQ(v.Lower(), Eigen::Vector3d(-1, -1, -1));
  EXPECT_EQ(v.Upper(), Eigen::Vector3d(2, 2, 1));
  EXPECT_EQ(v.ActuatorIndex("bow"), 2);
  j.erase("actuator_names");
  ASSERT_TRUE(ParseVehicle(j, "v.json", &v, &error)) << error;
  EXPECT_EQ(v.actuators[2].name, "u3");
}

TEST(VehicleJson, RawMatrixMistakesNameTheField) {
  const json good = {{"name", "v"}, {"axes", {"X", "N"}}, {"B", {{1, 1}, {1, -1}}}, {"lower", {-1, -1}},
                     {"upper", {1, 1}}};
  json j = good;
  j["B"][1] = {1};
  EXPECT_REFUSED(j, "B[1]: has 1 entries, row 0 has 2");
  j = good;
  j["B"] = {{1, 1}};
  EXPECT_REFUSED(j, "B: has 1 rows, axes has 2");
  j = good;
  j["upper"] = {1};
  EXPECT_REFUSED(j, "upper: expected 2 numbers (one per column of B), got 1");
  j = good;
  j["lower"][1] = 3;
  EXPECT_REFUSED(j, "lower[1]: lower > upper");
  j = good;
  j.erase("lower");
  EXPECT_REFUSED(j, "lower: missing (required with B)");
  j = good;
  j["actuators"] = {Thruster("a")};
  EXPECT_REFUSED(j, "B: give either actuators or B, not both");
  j = Valid();
  j["lower"] = {0};
  EXPECT_REFUSED(j, "lower: only with a raw matrix B");
}

TEST(VehicleJson, WarnsAboutAnAxisNoActuatorReachesAndAZeroColumn) {
  json j = Valid();
  j["axes"] = {"X", "Y", "N"};
  j["actuators"][1]["position"] = {0, 0, 0};
  json fin = {{"name", "fin"}, {"type", "fin"}, {"position", {-1, 0, 0}}, {"direction", {0, 1, 0}},
              {"lift_coefficient", 2.0}, {"lower", -0.2}, {"upper", 0.2}};
  j["actuators"].push_back(fin);  // at nominal_speed 0 a fin does nothing
  Vehicle v;
  std::string error;
  std::vector<std::string> warnings;
  ASSERT_TRUE(ParseVehicle(j, "v.json", &v, &error, &warnings)) << error;
  ASSERT_EQ(warnings.size(), 3u);
  EXPECT_EQ(warnings[0], "v.json: axes[1]: no actuator reaches axis Y (B at nominal_speed 0 m/s)");
  EXPECT_EQ(warnings[1], "v.json: axes[2]: no actuator reaches axis N (B at nominal_speed 0 m/s)");
  EXPECT_EQ(warnings[2], "v.json: actuator \"fin\": its column of B is zero, it moves no axis (B at nominal_speed 0 m/s)");
  j["nominal_speed"] = 1.0;
  warnings.clear();
  ASSERT_TRUE(ParseVehicle(j, "v.json", &v, &error, &warnings)) << error;
  EXPECT_TRUE(warnings.empty()) << warnings.front();
}

TEST(VehicleJson, DuplicateActuatorNamesIncludingAnAzimuthsCommandsAreRefused) {
  json j = Valid();
  j["actuators"][1]["name"] = "a";
  EXPECT_REFUSED(j, "actuators[1].name: \"a\" used twice");
  json azimuth = {{"name", "az"}, {"type", "azimuth_thruster"}, {"position", {0, 0, 0}}, {"max_thrust", 1.0}};
  j = Valid();
  j["actuators"][1]["name"] = "az.Fy";
  j["actuators"].push_back(azimuth);
  EXPECT_REFUSED(j, "actuators[2].name: \"az.Fy\" used twice");
}

Vehicle LoadExample(const std::string& name) {
  Vehicle v;
  std::string error;
  EXPECT_TRUE(LoadVehicle(std::string(FTALLOC_DATA_DIR) + "/vehicles/examples/" + name + ".json", &v, &error))
      << error;
  return v;
}

TEST(VehicleJson, QuadrotorExampleFromRotorsHasPx4sColumns) {
  const Vehicle v = LoadExample("rotor_quadrotor_x");  // axes Z K M N
  const Eigen::MatrixXd B = v.Effectiveness();
  ASSERT_EQ(B.rows(), 4);
  ASSERT_EQ(B.cols(), 4);
  // Motor 1 at (0.177, 0.177, 0), axis (0, 0, −1), CT 6.5, KM 0.05 (counter-clockwise).
  EXPECT_DOUBLE_EQ(B(0, 0), -6.5);
  EXPECT_DOUBLE_EQ(B(1, 0), -6.5 * 0.177);
  EXPECT_DOUBLE_EQ(B(2, 0), 6.5 * 0.177);
  EXPECT_DOUBLE_EQ(B(3, 0), 6.5 * 0.05);
  const double yaw_signs[] = {1, 1, -1, -1};  // motors 1, 2 counter-clockwise; 3, 4 clockwise
  for (int j = 0; j < 4; ++j) EXPECT_DOUBLE_EQ(B(3, j), yaw_signs[j] * 6.5 * 0.05) << j;
  EXPECT_EQ(v.Lower(), Eigen::Vector4d::Zero());
  EXPECT_EQ(v.Upper(), Eigen::Vector4d::Ones());
}

TEST(VehicleJson, ControlSurfaceExampleColumnsAreForceThenTorque) {
  const Vehicle v = LoadExample("control_surface_plane");  // axes Z K M N
  const Eigen::MatrixXd B = v.Effectiveness();
  EXPECT_EQ(B.col(v.ActuatorIndex("aileron-left")), Eigen::Vector4d(0, -2, 0, 0));
  EXPECT_EQ(B.col(v.ActuatorIndex("aileron-right")), Eigen::Vector4d(0, 2, 0, 0));
  EXPECT_EQ(B.col(v.ActuatorIndex("elevator")), Eigen::Vector4d(-4, 0, 3, 0));
  EXPECT_EQ(B.col(v.ActuatorIndex("rudder")), Eigen::Vector4d(0, 0, 0, 1.5));
  EXPECT_EQ(v.Lower(), -Eigen::Vector4d::Ones());
}

TEST(VehicleCsv, ReadsHeaderRowLabelsAndBounds) {
  CsvVehicleOptions options;
  options.name = "m";
  options.source = "b.csv";
  options.upper = {2.0, 3.0};
  json vehicle;
  std::string error;
  ASSERT_TRUE(VehicleFromCsv("# B of a boat\n,port,starboard\nX, 1, 1\nN, 0.5, -0.5\n", options, &vehicle, &error))
      << error;
  EXPECT_EQ(vehicle["axes"], json({"X", "N"}));
  EXPECT_EQ(vehicle["B"], json({{1.0, 1.0}, {0.5, -0.5}}));
  EXPECT_EQ(vehicle["lower"], json({-1.0, -1.0}));
  EXPECT_EQ(vehicle["upper"], json({2.0, 3.0}));
  EXPECT_EQ(vehicle["actuator_names"], json({"port", "starboard"}));
  Vehicle v;
  EXPECT_TRUE(ParseVehicle(vehicle, "b.csv", &v, &error)) << error;
}

TEST(VehicleCsv, SixUnlabelledRowsAreXYZKMNAndOtherCountsNeedAxes) {
  CsvVehicleOptions options;
  options.source = "b.csv";
  json vehicle;
  std::string error;
  ASSERT_TRUE(VehicleFromCsv("1,0\n0,1\n0,0\n0,0\n0,0\n1,-1\n", options, &vehicle, &error)) << error;
  EXPECT_EQ(vehicle["axes"], json({"X", "Y", "Z", "K", "M", "N"}));
  EXPECT_FALSE(VehicleFromCsv("1,0\n0,1\n", options, &vehicle, &error));
  EXPECT_NE(error.find("B has 2 rows; name their axes"), std::string::npos) << error;
  EXPECT_FALSE(VehicleFromCsv("1,0\n0,x\n", options, &vehicle, &error));
  EXPECT_NE(error.find("b.csv:2, field 2: \"x\" is not a finite number"), std::string::npos) << error;
  options.lower = {0, 0, 0};
  EXPECT_FALSE(VehicleFromCsv("X,1,0\nY,0,1\n", options, &vehicle, &error));
  EXPECT_NE(error.find("--lower: give one number or 2"), std::string::npos) << error;
}

}  // namespace
}  // namespace ftalloc::reference
