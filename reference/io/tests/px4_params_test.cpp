// The PX4 importer: each test airframe (data/vehicles/px4) gives the B that PX4's formula gives,
// computed here from the file's parameters without the importer; each class of bad input is
// refused naming the line and the parameter.
#include "ftalloc/reference/px4_params.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>
#include <regex>
#include <sstream>

#include "ftalloc/reference/vehicle_json.h"

namespace ftalloc::reference {
namespace {

const std::string kPx4Dir = std::string(FTALLOC_DATA_DIR) + "/vehicles/px4/";

std::string ReadFile(const std::string& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// "NAME VALUE" of every CA_ setting in either line form; the test files set each name once.
std::map<std::string, double> ReadIndependently(const std::string& text) {
  static const std::regex kSetting(R"(^\s*(?:\d+\s+\d+\s+|param\s+set(?:-default)?\s+)(CA_[A-Z0-9_]+)\s+(\S+))");
  std::map<std::string, double> values;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) {
    std::smatch match;
    if (std::regex_search(line, match, kSetting)) values[match[1]] = std::stod(match[2]);
  }
  return values;
}

double Value(const std::map<std::string, double>& values, const std::string& name, double px4_default) {
  const auto it = values.find(name);
  return it == values.end() ? px4_default : it->second;
}

// PX4's effectiveness, rows [roll pitch yaw Fx Fy Fz]: rotor column [CT·(r × a) − CT·KM·a; CT·a]
// with a normalized (KM = 0 on fixed-wing rotors and on a standard VTOL's non-upward rotors),
// control surface column [TRQ_R TRQ_P TRQ_Y 0 0 0]; flaps and airbrakes are left out.
Eigen::MatrixXd Px4Effectiveness(const std::map<std::string, double>& v) {
  const int airframe = static_cast<int>(Value(v, "CA_AIRFRAME", 0));
  const int rotors = static_cast<int>(Value(v, "CA_ROTOR_COUNT", 0));
  const int surfaces = airframe == 0 ? 0 : static_cast<int>(Value(v, "CA_SV_CS_COUNT", 0));
  std::vector<Eigen::Matrix<double, 6, 1>> columns;
  for (int i = 0; i < rotors; ++i) {
    const std::string p = "CA_ROTOR" + std::to_string(i) + "_";
    const Eigen::Vector3d r(Value(v, p + "PX", 0), Value(v, p + "PY", 0), Value(v, p + "PZ", 0));
    Eigen::Vector3d a(Value(v, p + "AX", 0), Value(v, p + "AY", 0), Value(v, p + "AZ", -1));
    if (airframe == 1) a = Eigen::Vector3d(1, 0, 0);
    a /= a.norm();
    const double ct = Value(v, p + "CT", 6.5);
    double km = Value(v, p + "KM", 0.05);
    const bool upwards = std::abs(a.x()) < 0.1 && std::abs(a.y()) < 0.1 && a.z() < -0.5;
    if (airframe == 1 || (airframe == 2 && !upwards)) km = 0;
    Eigen::Matrix<double, 6, 1> column;
    column << ct * r.cross(a) - ct * km * a, ct * a;
    columns.push_back(column);
  }
  for (int i = 0; i < surfaces; ++i) {
    const std::string p = "CA_SV_CS" + std::to_string(i) + "_";
    const int type = static_cast<int>(Value(v, p + "TYPE", 1));
    if (type >= 9 && type <= 11) continue;
    Eigen::Matrix<double, 6, 1> column;
    column << Value(v, p + "TRQ_R", 0), Value(v, p + "TRQ_P", 0), Value(v, p + "TRQ_Y", 0), 0, 0, 0;
    columns.push_back(column);
  }
  Eigen::MatrixXd B(6, static_cast<int>(columns.size()));
  for (std::size_t j = 0; j < columns.size(); ++j) B.col(static_cast<int>(j)) = columns[j];
  return B;
}

// ftalloc's axis X Y Z K M N → PX4's row.
int Px4Row(Axis axis) {
  static const int kRows[] = {3, 4, 5, 0, 1, 2};
  return kRows[static_cast<int>(axis)];
}

bool Import(const std::string& text, const std::string& source, Vehicle* vehicle, std::string* error,
            std::vector<std::string>* warnings = nullptr, nlohmann::json* written = nullptr) {
  nlohmann::json value;
  std::vector<std::string> ignored;
  if (!VehicleFromPx4(text, {"imported", source}, &value, error, warnings ? warnings : &ignored)) return false;
  if (written) *written = value;
  return ParseVehicle(value, source, vehicle, error);
}

struct Airframe {
  std::string file;
  int actuators;
  std::vector<std::string> axes;
};

void PrintTo(const Airframe& airframe, std::ostream* out) { *out << airframe.file; }

class Px4Airframe : public ::testing::TestWithParam<Airframe> {};

TEST_P(Px4Airframe, EffectivenessIsPx4sFormulaEntryByEntry) {
  const std::string text = ReadFile(kPx4Dir + GetParam().file);
  ASSERT_FALSE(text.empty()) << GetParam().file;
  Vehicle vehicle;
  std::string error;
  ASSERT_TRUE(Import(text, GetParam().file, &vehicle, &error)) << error;
  const Eigen::MatrixXd px4 = Px4Effectiveness(ReadIndependently(text));
  const Eigen::MatrixXd B = vehicle.Effectiveness();
  ASSERT_EQ(B.cols(), GetParam().actuators);
  ASSERT_EQ(px4.cols(), B.cols());
  std::vector<std::string> axes;
  std::vector<bool> allocated(6, false);
  for (int i = 0; i < vehicle.axis_count(); ++i) {
    const Axis axis = vehicle.axes[static_cast<std::size_t>(i)];
    axes.push_back(AxisName(axis));
    allocated[static_cast<std::size_t>(Px4Row(axis))] = true;
    for (int j = 0; j < B.cols(); ++j) {
      EXPECT_NEAR(B(i, j), px4(Px4Row(axis), j), 1e-12) << AxisName(axis) << ", actuator " << j;
    }
  }
  EXPECT_EQ(axes, GetParam().axes);
  for (int row = 0; row < 6; ++row) {  // the axes left out are the ones no actuator reaches
    if (!allocated[static_cast<std::size_t>(row)]) {
      EXPECT_EQ(px4.row(row).cwiseAbs().maxCoeff(), 0.0) << row;
    }
  }
  for (const Actuator& a : vehicle.actuators) {
    EXPECT_EQ(a.lower, a.type == ActuatorType::kRotor ? 0.0 : -1.0) << a.name;
    EXPECT_EQ(a.upper, 1.0) << a.name;
  }
}

TEST_P(Px4Airframe, ImportIsDeterministic) {
  const std::string text = ReadFile(kPx4Dir + GetParam().file);
  nlohmann::json first, second;
  std::string error;
  std::vector<std::string> warnings;
  ASSERT_TRUE(VehicleFromPx4(text, {"v", GetParam().file}, &first, &error, &warnings)) << error;
  ASSERT_TRUE(VehicleFromPx4(text, {"v", GetParam().file}, &second, &error, &warnings)) << error;
  EXPECT_EQ(first.dump(2), second.dump(2));
  EXPECT_TRUE(warnings.empty()) << warnings.front();
}

INSTANTIATE_TEST_SUITE_P(
    TestAirframes, Px4Airframe,
    ::testing::Values(Airframe{"quadrotor_x.params", 4, {"Z", "K", "M", "N"}},
                      Airframe{"hexarotor_x.sh", 6, {"Z", "K", "M", "N"}},
                      Airframe{"octorotor_coaxial.sh", 8, {"Z", "K", "M", "N"}},
                      Airframe{"standard_vtol.params", 9, {"X", "Z", "K", "M", "N"}}),
    [](const auto& info) { return info.param.file.substr(0, info.param.file.find('.')); });

// Motor 1 of a quadrotor X, front right and counter-clockwise: lifts (Z < 0), rolls left, pitches
// up and yaws the body clockwise; by hand from CT = 6.5, r = (0.15, 0.15, 0), KM = 0.05 (the file
// holds float32 values, hence 1e-6).
TEST(Px4Import, QuadrotorMotorOneByHand) {
  Vehicle v;
  std::string error;
  ASSERT_TRUE(Import(ReadFile(kPx4Dir + "quadrotor_x.params"), "q", &v, &error)) << error;
  const Eigen::MatrixXd B = v.Effectiveness();
  EXPECT_NEAR(B(0, 0), -6.5, 1e-6);
  EXPECT_NEAR(B(1, 0), -0.15 * 6.5, 1e-6);
  EXPECT_NEAR(B(2, 0), 0.15 * 6.5, 1e-6);
  EXPECT_NEAR(B(3, 0), 0.05 * 6.5, 1e-6);
}

TEST(Px4Import, NotesStateEachDefaultTaken) {
  nlohmann::json value;
  std::string error;
  std::vector<std::string> warnings;
  ASSERT_TRUE(VehicleFromPx4(ReadFile(kPx4Dir + "hexarotor_x.sh"), {"h", "h.sh"}, &value, &error, &warnings));
  const std::string notes = value["notes"].dump();
  EXPECT_NE(notes.find("CA_ROTORn_AZ not set for n = 0, 1, 2, 3, 4, 5: PX4's default -1"), std::string::npos) << notes;
  EXPECT_NE(notes.find("CA_ROTORn_PZ not set for n = 0, 1, 2, 3, 4, 5: PX4's default 0"), std::string::npos) << notes;
  EXPECT_EQ(notes.find("CA_ROTORn_CT not set"), std::string::npos) << notes;
  EXPECT_EQ(value["sources"][0], "h.sh");
}

TEST(Px4Import, StandardVtolPusherHasNoReactionTorque) {
  Vehicle v;
  std::string error;
  ASSERT_TRUE(Import(ReadFile(kPx4Dir + "standard_vtol.params"), "s", &v, &error)) << error;
  const int pusher = v.ActuatorIndex("m5");
  ASSERT_GE(pusher, 0);
  EXPECT_EQ(v.actuators[static_cast<std::size_t>(pusher)].moment_coefficient, 0.0);
  EXPECT_EQ(v.Effectiveness()(0, pusher), 40.0);  // X
  EXPECT_GE(v.ActuatorIndex("cs1-left-aileron"), 0);
  EXPECT_GE(v.ActuatorIndex("cs4-rudder"), 0);
}

TEST(Px4Import, FixedWingRotorsPointForwardAndFlapsAreLeftOut) {
  const std::string text =
      "param set CA_AIRFRAME 1\nparam set CA_ROTOR_COUNT 1\nparam set CA_ROTOR0_AZ -1\nparam set CA_SV_CS_COUNT 2\n"
      "param set CA_SV_CS0_TYPE 4\nparam set CA_SV_CS0_TRQ_Y 1\nparam set CA_SV_CS1_TYPE 9\n";
  Vehicle v;
  std::string error;
  ASSERT_TRUE(Import(text, "fw.sh", &v, &error)) << error;
  ASSERT_EQ(v.actuator_count(), 2);
  EXPECT_EQ(v.actuators[0].direction, Eigen::Vector3d::UnitX());
  EXPECT_EQ(v.actuators[0].moment_coefficient, 0.0);
  EXPECT_EQ(v.actuators[1].name, "cs1-rudder");
}

std::string ImportError(const std::string& text, const std::string& source = "t.sh") {
  Vehicle v;
  std::string error;
  EXPECT_FALSE(Import(text, source, &v, &error)) << text;
  return error;
}

void ExpectError(const std::string& text, const std::string& expected, const std::string& source = "t.sh") {
  const std::string error = ImportError(text, source);
  EXPECT_NE(error.find(expected), std::string::npos) << "expected '" << expected << "' in: " << error;
}

TEST(Px4ImportErrors, UnsupportedAirframeSaysWhichAreRead) {
  ExpectError("param set CA_ROTOR_COUNT 4\nparam set CA_AIRFRAME 3\n",
              "t.sh:2: CA_AIRFRAME 3 (tiltrotor VTOL) is not supported: the importer reads 0 (multirotor), "
              "1 (fixed-wing) and 2 (standard VTOL)");
  ExpectError("param set CA_AIRFRAME 42\n", "t.sh:1: CA_AIRFRAME 42 (not a CA_AIRFRAME value)");
}

TEST(Px4ImportErrors, MissingOrZeroRotorCount) {
  ExpectError("param set CA_ROTOR0_PX 1\n", "t.sh: CA_ROTOR_COUNT: not set (PX4's default is 0); a multirotor");
  ExpectError("param set CA_AIRFRAME 2\nparam set CA_ROTOR_COUNT 0\n", "t.sh:2: CA_ROTOR_COUNT is 0; a standard VTOL");
  ExpectError("param set CA_ROTOR_COUNT 13\n", "t.sh:1: CA_ROTOR_COUNT 13: PX4 allows 0 to 12");
  ExpectError("param set CA_AIRFRAME 1\n", "t.sh: no actuators");
}

TEST(Px4ImportErrors, ValuesThatAreNotFiniteNumbers) {
  ExpectError("param set CA_ROTOR_COUNT 1\nparam set CA_ROTOR0_PX abc\n", "t.sh:2: CA_ROTOR0_PX: \"abc\" is not a number");
  ExpectError("param set CA_ROTOR_COUNT 1\nparam set CA_ROTOR0_PY 0.1x\n", "t.sh:2: CA_ROTOR0_PY: \"0.1x\" is not");
  ExpectError("1\t1\tCA_ROTOR0_CT\tnan\t9\n", "t.params:1: CA_ROTOR0_CT: \"nan\" is not a finite number", "t.params");
  ExpectError("param set CA_ROTOR0_KM inf\n", "t.sh:1: CA_ROTOR0_KM: \"inf\" is not a finite number");
  ExpectError("param set CA_ROTOR_COUNT 4.5\n", "t.sh:1: CA_ROTOR_COUNT: \"4.5\" must be an integer");
}

TEST(Px4ImportErrors, RotorWithZeroAxisOrThrust) {
  ExpectError("param set CA_ROTOR_COUNT 2\nparam set CA_ROTOR0_AX 0\nparam set CA_ROTOR0_AZ 0\n",
              "t.sh:3: CA_ROTOR0_AX/AY/AZ: rotor 0's thrust axis is zero");
  ExpectError("param set CA_ROTOR_COUNT 2\nparam set CA_ROTOR1_CT 0\n",
              "t.sh:2: CA_ROTOR1_CT 0: the thrust coefficient must be > 0");
}

TEST(Px4ImportErrors, ControlSurfaceTypeOutsidePx4s) {
  ExpectError("param set CA_AIRFRAME 1\nparam set CA_SV_CS_COUNT 1\nparam set CA_SV_CS0_TYPE 13\n",
              "t.sh:3: CA_SV_CS0_TYPE 13 is not a PX4 control surface type (1-12)");
  ExpectError("param set CA_AIRFRAME 1\nparam set CA_SV_CS_COUNT 9\n", "t.sh:2: CA_SV_CS_COUNT 9: PX4 allows 0 to 8");
  ExpectError("param set CA_AIRFRAME 1\nparam set CA_SV_CS_COUNT 1\n", "t.sh: every actuator's column is zero");
}

TEST(Px4ImportErrors, EmptyFileOrNeitherFormat) {
  ExpectError("# a comment\n\n   \n", "t.sh: empty: no parameters");
  ExpectError("{\"name\": \"v\", \"axes\": [\"X\"]}\n", "t.sh: neither a QGroundControl parameter file");
  ExpectError("set MIXER quad_x\n", "neither a QGroundControl parameter file");
}

TEST(Px4ImportErrors, MalformedLinesOfEitherForm) {
  ExpectError("1\t1\tCA_ROTOR_COUNT\t4\n", "t.params:1: expected 5 fields", "t.params");
  ExpectError("1\t1\tCA_ROTOR_COUNT\t4\tfloat\n", "t.params:1: CA_ROTOR_COUNT: type \"float\" is not a MAVLink",
              "t.params");
  ExpectError("param set CA_ROTOR_COUNT\n", "t.sh:1: CA_ROTOR_COUNT: expected \"param set NAME VALUE\"");
  ExpectError("param set-default\n", "t.sh:1: expected \"param set-default NAME VALUE\"");
}

std::vector<std::string> ImportWarnings(const std::string& text, const std::string& source, Vehicle* v) {
  std::string error;
  std::vector<std::string> warnings;
  EXPECT_TRUE(Import(text, source, v, &error, &warnings)) << error;
  return warnings;
}

bool Contains(const std::vector<std::string>& lines, const std::string& expected) {
  for (const std::string& line : lines) {
    if (line.find(expected) != std::string::npos) return true;
  }
  return false;
}

TEST(Px4ImportWarnings, ScriptIndexBeyondCountWarnsAndIsIgnored) {
  Vehicle v;
  const auto warnings = ImportWarnings("param set CA_ROTOR_COUNT 1\nparam set CA_ROTOR1_PX 1\n", "t.sh", &v);
  EXPECT_TRUE(Contains(warnings, "t.sh:2: CA_ROTOR1_PX: index 1 is beyond CA_ROTOR_COUNT 1; ignored"));
  EXPECT_EQ(v.actuator_count(), 1);
  // A QGC export lists every instance: its unused ones pass silently.
  EXPECT_TRUE(ImportWarnings("1 1 CA_ROTOR_COUNT 1 6\n1 1 CA_ROTOR1_PX 1 9\n", "t.params", &v).empty());
}

TEST(Px4ImportWarnings, LastSettingWinsAndParamSetBeatsSetDefault) {
  Vehicle v;
  auto warnings = ImportWarnings(
      "param set CA_ROTOR_COUNT 1\nparam set CA_ROTOR0_PY 1\nparam set CA_ROTOR0_PY 2\n"
      "param set CA_ROTOR0_PX 3\nparam set-default CA_ROTOR0_PX 4\n",
      "t.sh", &v);
  EXPECT_TRUE(Contains(warnings, "t.sh:3: CA_ROTOR0_PY: 2 replaces 1 from line 2 (the last setting wins)"));
  EXPECT_TRUE(Contains(warnings, "t.sh:5: CA_ROTOR0_PX: param set-default 4 ignored: line 4 sets 3"));
  EXPECT_EQ(v.actuators[0].position, Eigen::Vector3d(3, 2, 0));
}

TEST(Px4ImportWarnings, UnrelatedParametersAndShellLinesAreIgnored) {
  Vehicle v;
  const auto warnings = ImportWarnings(
      ". ${R}etc/init.d/rc.mc_defaults\nset MIXER skip\nparam set MC_ROLL_P abc\nparam set-default SYS_X\n"
      "param set CA_ROTOR_COUNT 1\nparam set CA_ROTOR0_TILT 1\n",
      "t.sh", &v);
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(v.actuator_count(), 1);
}

TEST(Px4ImportWarnings, MultirotorControlSurfacesAreIgnored) {
  Vehicle v;
  const auto warnings = ImportWarnings("param set CA_ROTOR_COUNT 1\nparam set CA_SV_CS_COUNT 2\n", "t.sh", &v);
  EXPECT_TRUE(Contains(warnings, "t.sh:2: CA_SV_CS_COUNT 2: PX4's multirotor allocation has no control surfaces"));
  EXPECT_EQ(v.actuator_count(), 1);
}

}  // namespace
}  // namespace ftalloc::reference
