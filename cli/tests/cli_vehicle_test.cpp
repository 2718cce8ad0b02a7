// Vehicle files through the command line: every class of mistake exits 2 naming the file and
// the JSON path of the bad field; warnings go to standard error and the command runs; every
// example kind runs through margins; from-csv and import --px4 write files that load, and every
// imported PX4 test airframe runs through compare, margins and recommend.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_runner.h"

namespace ftalloc::cli_test {
namespace {

using nlohmann::json;

const std::string kExamples = std::string(FTALLOC_DATA_DIR) + "/vehicles/examples/";
const std::string kPx4 = std::string(FTALLOC_DATA_DIR) + "/vehicles/px4/";

json Valid() {
  json thruster = {{"name", "a"}, {"type", "thruster"}, {"position", {0, 1, 0}}, {"direction", {1, 0, 0}},
                   {"lower", -1}, {"upper", 1}};
  json other = thruster;
  other["name"] = "b";
  other["position"] = {0, -1, 0};
  return {{"name", "v"}, {"axes", {"X", "N"}}, {"actuators", {thruster, other}}};
}

// Writes `text` to a temporary vehicle file and runs `<command> --vehicle FILE`.
CommandRun RunWithVehicleText(const std::string& command, const std::string& text, const std::string& file_name) {
  const std::string file = TempPath(file_name);
  WriteAll(file, text);
  CommandRun run = Ftalloc(command + " --vehicle " + file);
  std::filesystem::remove(file);
  return run;
}

void ExpectTextRefused(const std::string& text, const std::string& named, const std::string& file_name = "v.json") {
  for (const char* command : {"margins --demands 2", "compare --demands 2 --allocators active-set-wls"}) {
    const CommandRun run = RunWithVehicleText(command, text, file_name);
    EXPECT_EQ(run.exit_code, 2) << command << "\n" << run.err;
    EXPECT_NE(run.err.find(file_name + ": " + named), std::string::npos)
        << command << ": expected '" << named << "' in\n" << run.err;
  }
}

void ExpectRefused(const json& value, const std::string& named) { ExpectTextRefused(value.dump(), named); }

TEST(CliVehicle, MalformedJsonNamesWhereParsingStopped) {
  ExpectTextRefused(R"({"name": "v", "axes": ["X"], "actuators": [{"name": "a", "lower": -1,]})",
                "actuators[0]");
  ExpectTextRefused(R"({"name": "v", "axes": ["X"], "actuators": [{"name": "a", "upper": 1e999}]})",
                "actuators[0].upper: malformed JSON");
}

TEST(CliVehicle, WrongTypeNamesTheField) {
  json j = Valid();
  j["actuators"][1]["position"] = "origin";
  ExpectRefused(j, "actuators[1].position: expected an array of numbers, got string");
}

TEST(CliVehicle, MissingRequiredKeyNamesIt) {
  json j = Valid();
  j["actuators"][0].erase("direction");
  ExpectRefused(j, "actuators[0].direction: missing (required in a thruster)");
}

TEST(CliVehicle, UnknownKeyNamesItsPathAndTheNearestValidKey) {
  json j = Valid();
  j["nominal_sped"] = 1.0;
  ExpectRefused(j, "nominal_sped: unknown key (did you mean \"nominal_speed\"?)");
  j = Valid();
  j["actuators"][1]["uper"] = 1.0;
  ExpectRefused(j, "actuators[1].uper: unknown key (did you mean \"upper\"?)");
}

TEST(CliVehicle, OutOfRangeNumberNamesTheField) {
  json j = Valid();
  j["nominal_speed"] = -2.0;
  ExpectRefused(j, "nominal_speed: must be >= 0");
  j = Valid();
  j["fault_cases"] = {{{"name", "f"}, {"health", {{"a", {{"effectiveness", -0.5}}}}}}};
  ExpectRefused(j, "fault_cases[0].health.a.effectiveness: must be in [0, 1]");
}

TEST(CliVehicle, LowerAboveUpperNamesTheBound) {
  json j = Valid();
  j["actuators"][0]["lower"] = 5;
  ExpectRefused(j, "actuators[0].lower: lower > upper");
}

TEST(CliVehicle, WrongArrayLengthNamesTheArray) {
  json j = Valid();
  j["actuators"][0]["position"] = {0, 1, 0, 0};
  ExpectRefused(j, "actuators[0].position: expected 3 numbers [x, y, z], got 4");
  j = {{"name", "v"}, {"axes", {"X", "N"}}, {"B", {{1, 1}, {1, -1}}}, {"lower", {-1, -1, -1}}, {"upper", {1, 1}}};
  ExpectRefused(j, "lower: expected 2 numbers (one per column of B), got 3");
}

TEST(CliVehicle, EmptyActuatorListIsRefused) {
  json j = Valid();
  j["actuators"] = json::array();
  ExpectRefused(j, "actuators: expected a non-empty array of actuators");
}

TEST(CliVehicle, UnknownActuatorTypeIsRefusedNamingTheKinds) {
  json j = Valid();
  j["actuators"][0]["type"] = "jet";
  ExpectRefused(j, "actuators[0].type: \"jet\" is not thruster, fin, rotor, control_surface or azimuth_thruster");
}

TEST(CliVehicle, ACsvGivenWhereJsonIsExpectedPointsAtFromCsv) {
  ExpectTextRefused("1, 0, 0.5\n0, 1, -0.5\n", "malformed JSON", "b.csv");
  const CommandRun run = RunWithVehicleText("margins --demands 2", "1, 0\n0, 1\n", "b.csv");
  EXPECT_NE(run.err.find("ftalloc vehicle from-csv"), std::string::npos) << run.err;
}

TEST(CliVehicle, WarningsGoToStandardErrorAndTheCommandRuns) {
  json j = Valid();
  j["axes"] = {"X", "Y", "N"};
  const CommandRun run = RunWithVehicleText("margins --demands 2", j.dump(), "v.json");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("ftalloc margins: warning: "), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("axes[1]: no actuator reaches axis Y"), std::string::npos) << run.err;
}

TEST(CliVehicle, EveryExampleKindLoadsAndRunsThroughMargins) {
  for (const char* name : {"thruster_rov", "fin_auv", "rotor_quadrotor_x", "control_surface_plane",
                           "azimuth_vessel", "raw_matrix"}) {
    const std::string file = kExamples + name + ".json";
    const CommandRun check = Ftalloc("vehicle check " + file);
    EXPECT_EQ(check.exit_code, 0) << name << "\n" << check.err;
    EXPECT_TRUE(check.err.empty()) << name << ": " << check.err;
    const CommandRun margins = Ftalloc("margins --demands 4 --vehicle " + file);
    EXPECT_EQ(margins.exit_code, 0) << name << "\n" << margins.err;
  }
}

TEST(CliVehicle, CheckPrintsTheQuadrotorsSignedYawRow) {
  const CommandRun run = Ftalloc("vehicle check " + kExamples + "rotor_quadrotor_x.json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("N           0.325        0.325       -0.325       -0.325"), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("priorities:"), std::string::npos) << "the example gives none";
}

TEST(CliVehicle, CheckPrintsTheAxisPrioritiesHighestFirst) {
  const CommandRun run =
      Ftalloc("vehicle check " + std::string(FTALLOC_DATA_DIR) + "/vehicles/library/quadrotor_x.json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("\npriorities: Z K M, then N\n"), std::string::npos) << run.out;
}

TEST(CliVehicle, FromCsvWritesAVehicleThatLoadsWithTheMatrixAndBounds) {
  const std::string csv = TempPath("b.csv"), out = TempPath("b.json");
  WriteAll(csv, "# two thrusters\naxis, port, starboard\nX, 1, 1\nN, 1, -1\n");
  const CommandRun run = Ftalloc("vehicle from-csv " + csv + " --lower=-1,-2 --upper 2 --name boat -o " + out);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json vehicle = json::parse(ReadAll(out));
  EXPECT_EQ(vehicle["name"], "boat");
  EXPECT_EQ(vehicle["B"], json({{1.0, 1.0}, {1.0, -1.0}}));
  EXPECT_EQ(vehicle["lower"], json({-1.0, -2.0}));
  EXPECT_EQ(vehicle["upper"], json({2.0, 2.0}));
  EXPECT_EQ(vehicle["actuator_names"], json({"port", "starboard"}));
  EXPECT_EQ(Ftalloc("margins --demands 2 --vehicle " + out).exit_code, 0);
  std::filesystem::remove(out);
  WriteAll(csv, "1, 2\n3, nope\n");
  const CommandRun bad = Ftalloc("vehicle from-csv " + csv + " --axes X,Y -o " + out);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find(csv + ":2, field 2: \"nope\" is not a finite number"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove(csv);
}

// Imports a PX4 test airframe to a temporary vehicle file; returns its path.
std::string ImportPx4(const std::string& file) {
  const std::string out = TempPath(file + ".json");
  const CommandRun run = Ftalloc("vehicle import --px4 " + kPx4 + file + " -o " + out);
  EXPECT_EQ(run.exit_code, 0) << file << "\n" << run.err;
  EXPECT_TRUE(run.err.empty()) << file << ": " << run.err;
  return out;
}

const char* const kPx4Airframes[] = {"quadrotor_x.params", "hexarotor_x.sh", "octorotor_coaxial.sh",
                                     "standard_vtol.params"};

TEST(CliVehicleImport, EachPx4AirframeImportsAndChecks) {
  for (const char* file : kPx4Airframes) {
    const std::string out = ImportPx4(file);
    const CommandRun check = Ftalloc("vehicle check " + out);
    EXPECT_EQ(check.exit_code, 0) << file << "\n" << check.err;
    EXPECT_NE(check.out.find(" m1 "), std::string::npos) << check.out;
    std::filesystem::remove(out);
  }
}

TEST(CliVehicleImport, ImportIsDeterministicAndTakesTheName) {
  const std::string first = ImportPx4("standard_vtol.params"), second = TempPath("vtol2.json");
  ASSERT_EQ(Ftalloc("vehicle import --px4 " + kPx4 + "standard_vtol.params --name quadplane -o " + second).exit_code,
            0);
  json a = json::parse(ReadAll(first)), b = json::parse(ReadAll(second));
  EXPECT_EQ(a["name"], "standard_vtol");
  EXPECT_EQ(b["name"], "quadplane");
  b["name"] = a["name"];
  EXPECT_EQ(a.dump(), b.dump());
  const std::string first_text = ReadAll(first);
  EXPECT_EQ(first_text, ReadAll(ImportPx4("standard_vtol.params")));  // the same path, written again
  std::filesystem::remove(first);
  std::filesystem::remove(second);
}

TEST(CliVehicleImport, EachImportedAirframeRunsThroughCompareMarginsAndRecommend) {
  for (const char* file : kPx4Airframes) {
    const std::string out = ImportPx4(file);
    for (const std::string command : {"compare --demands 2", "margins --demands 4 --faults all-single",
                                      "recommend --demands 2"}) {
      const CommandRun run = Ftalloc(command + " --vehicle " + out);
      EXPECT_EQ(run.exit_code, 0) << file << ": " << command << "\n" << run.err;
      EXPECT_FALSE(run.out.empty()) << file << ": " << command;
    }
    std::filesystem::remove(out);
  }
}

// Exit 2 naming the line and the parameter; nothing is written.
void ExpectImportRefused(const std::string& text, const std::string& named, const std::string& file_name = "p.sh") {
  const std::string file = TempPath(file_name), out = TempPath("imported.json");
  WriteAll(file, text);
  const CommandRun run = Ftalloc("vehicle import --px4 " + file + " -o " + out);
  EXPECT_EQ(run.exit_code, 2) << text << "\n" << run.err;
  EXPECT_NE(run.err.find(file + named), std::string::npos) << "expected '" << named << "' in\n" << run.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove(file);
}

TEST(CliVehicleImport, BadPx4FilesExitTwoNamingLineAndParameter) {
  ExpectImportRefused("param set CA_ROTOR_COUNT 4\nparam set CA_AIRFRAME 4\n",
                      ":2: CA_AIRFRAME 4 (tailsitter VTOL) is not supported");
  ExpectImportRefused("param set CA_ROTOR0_PX 0.2\n", ": CA_ROTOR_COUNT: not set");
  ExpectImportRefused("1\t1\tCA_ROTOR_COUNT\t4\t6\n1\t1\tCA_ROTOR2_PY\tnan\t9\n",
                      ":2: CA_ROTOR2_PY: \"nan\" is not a finite number", "p.params");
  ExpectImportRefused("param set CA_ROTOR_COUNT 1\nparam set CA_ROTOR0_AZ 0\n",
                      ":2: CA_ROTOR0_AX/AY/AZ: rotor 0's thrust axis is zero");
  ExpectImportRefused("", ": empty: no parameters");
  ExpectImportRefused("X, 1, 0\nN, 0, 1\n", ": neither a QGroundControl parameter file");
}

TEST(CliVehicleImport, ScriptIndexBeyondTheCountWarns) {
  const std::string file = TempPath("beyond.sh"), out = TempPath("beyond.json");
  WriteAll(file, "param set CA_ROTOR_COUNT 1\nparam set CA_ROTOR3_KM -0.05\n");
  const CommandRun run = Ftalloc("vehicle import --px4 " + file + " -o " + out);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("ftalloc vehicle import: warning: " + file +
                         ":2: CA_ROTOR3_KM: index 3 is beyond CA_ROTOR_COUNT 1; ignored"),
            std::string::npos)
      << run.err;
  std::filesystem::remove(file);
  std::filesystem::remove(out);
}

}  // namespace
}  // namespace ftalloc::cli_test
