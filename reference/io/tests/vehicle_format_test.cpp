// data/vehicles/vehicle.schema.json and the loader's key tables agree; the shipped vehicles, the
// examples and the docs' examples load.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "ftalloc/reference/json_reader.h"
#include "ftalloc/reference/vehicle_format.h"
#include "ftalloc/reference/vehicle_json.h"

namespace ftalloc::reference {
namespace {

const std::string kVehicles = std::string(FTALLOC_DATA_DIR) + "/vehicles";

nlohmann::json Schema() {
  nlohmann::json schema;
  std::string error;
  EXPECT_TRUE(LoadJsonFile(kVehicles + "/vehicle.schema.json", &schema, &error)) << error;
  return schema;
}

std::set<std::string> Keys(const nlohmann::json& properties) {
  std::set<std::string> keys;
  for (const auto& [key, value] : properties.items()) keys.insert(key);
  return keys;
}

std::set<std::string> Strings(const nlohmann::json& array) {
  std::set<std::string> out;
  for (const auto& item : array) out.insert(item.get<std::string>());
  return out;
}

TEST(VehicleFormat, SchemaAndLoaderAcceptTheSameKeysAndRequireTheSameOnes) {
  const nlohmann::json schema = Schema();
  ASSERT_EQ(schema["$schema"], "https://json-schema.org/draft/2020-12/schema");
  for (const FormatObject& object : VehicleFormatObjects()) {
    const nlohmann::json& definition = object.name == "vehicle" ? schema : schema["$defs"][object.name];
    ASSERT_TRUE(definition.is_object()) << object.name << " is not in the schema's $defs";
    EXPECT_EQ(Keys(definition["properties"]), std::set<std::string>(object.keys.begin(), object.keys.end()))
        << object.name;
    EXPECT_EQ(Strings(definition.value("required", nlohmann::json::array())),
              std::set<std::string>(object.required.begin(), object.required.end()))
        << object.name;
    EXPECT_EQ(definition["additionalProperties"], false) << object.name << ": unknown keys must be errors";
  }
}

TEST(VehicleFormat, SchemaListsExactlyTheLoadersActuatorKinds) {
  const nlohmann::json schema = Schema();
  std::set<std::string> kinds;
  for (const auto& choice : schema["$defs"]["actuator"]["oneOf"]) {
    const std::string ref = choice["$ref"].get<std::string>();
    const std::string kind = ref.substr(ref.rfind('/') + 1);
    EXPECT_EQ(schema["$defs"][kind]["properties"]["type"]["const"], kind);
    kinds.insert(kind);
  }
  EXPECT_EQ(kinds, (std::set<std::string>{"thruster", "fin", "rotor", "control_surface", "azimuth_thruster"}));
  for (const std::string& kind : kinds) {
    nlohmann::json actuator = {{"type", kind}};
    std::vector<Actuator> out;
    std::string error;
    // The loader knows the kind: it complains about a missing key, not about the type.
    Vehicle v;
    ParseVehicle({{"name", "v"}, {"axes", {"X"}}, {"actuators", {actuator}}}, "v.json", &v, &error);
    EXPECT_EQ(error.find(".type"), std::string::npos) << kind << ": " << error;
  }
}

std::vector<std::string> JsonFiles(const std::string& directory) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(directory)) {
    if (entry.path().extension() == ".json") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(VehicleFormat, ShippedVehiclesLoadWithoutWarningsAndTheSchemaIsNotOne) {
  std::vector<Vehicle> vehicles;
  std::vector<std::string> warnings;
  std::string error;
  ASSERT_TRUE(LoadVehicles(kVehicles, &vehicles, &error, &warnings)) << error;
  EXPECT_EQ(vehicles.size(), JsonFiles(kVehicles).size() - 1);  // all but vehicle.schema.json
  EXPECT_TRUE(warnings.empty()) << warnings.front();
}

TEST(VehicleFormat, OneExamplePerActuatorKindAndARawMatrixAllLoadWithoutWarnings) {
  const std::vector<std::string> files = JsonFiles(kVehicles + "/examples");
  std::set<std::string> kinds;
  for (const std::string& file : files) {
    Vehicle v;
    std::vector<std::string> warnings;
    std::string error;
    ASSERT_TRUE(LoadVehicle(file, &v, &error, &warnings)) << error;
    EXPECT_TRUE(warnings.empty()) << warnings.front();
    nlohmann::json value;
    ASSERT_TRUE(LoadJsonFile(file, &value, &error));
    if (value.contains("B")) kinds.insert("B");
    for (const auto& a : value.value("actuators", nlohmann::json::array())) kinds.insert(a["type"].get<std::string>());
  }
  EXPECT_EQ(kinds, (std::set<std::string>{"B", "thruster", "fin", "rotor", "control_surface", "azimuth_thruster"}));
}

// Every ```json block of docs/vehicles.md that has "axes" is a complete vehicle and loads, and
// each example file is shown there as it is.
TEST(VehicleFormat, TheDocsExamplesLoadAndAreTheExampleFiles) {
  std::ifstream file(std::string(FTALLOC_DATA_DIR) + "/../docs/vehicles.md");
  ASSERT_TRUE(file);
  std::stringstream text;
  text << file.rdbuf();
  const std::string docs = text.str();
  int loaded = 0;
  std::vector<nlohmann::json> blocks;
  for (std::size_t at = docs.find("```json\n"); at != std::string::npos; at = docs.find("```json\n", at)) {
    const std::size_t start = at + 8, end = docs.find("```", start);
    ASSERT_NE(end, std::string::npos);
    const std::string block = docs.substr(start, end - start);
    at = end + 3;
    nlohmann::json value;
    std::string error;
    ASSERT_TRUE(ParseJsonText(block, "docs/vehicles.md", &value, &error)) << error << "\n" << block;
    if (!value.contains("axes")) continue;
    Vehicle v;
    EXPECT_TRUE(ParseVehicle(value, "docs/vehicles.md", &v, &error)) << error << "\n" << block;
    ++loaded;
    blocks.push_back(value);
  }
  EXPECT_GE(loaded, 6);  // one per actuator kind and the raw matrix
  for (const std::string& file : JsonFiles(kVehicles + "/examples")) {
    nlohmann::json value;
    std::string error;
    ASSERT_TRUE(LoadJsonFile(file, &value, &error)) << error;
    EXPECT_NE(std::find(blocks.begin(), blocks.end(), value), blocks.end()) << file << " is not in docs/vehicles.md";
  }
}

TEST(VehicleFormat, EditDistanceCountsInsertionsDeletionsAndSubstitutions) {
  EXPECT_EQ(EditDistance("nominal_sped", "nominal_speed"), 1);
  EXPECT_EQ(EditDistance("positon", "position"), 1);
  EXPECT_EQ(EditDistance("lower", "upper"), 3);
  EXPECT_EQ(EditDistance("", "abc"), 3);
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);
}

}  // namespace
}  // namespace ftalloc::reference
