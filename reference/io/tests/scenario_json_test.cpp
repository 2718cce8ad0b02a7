// Scenario files: the shipped ones load, bad ones are refused with the field named.
#include <gtest/gtest.h>

#include <filesystem>

#include "ftalloc/reference/all_allocators.h"
#include "ftalloc/reference/scenario_json.h"

namespace ftalloc::reference {
namespace {

nlohmann::json Minimal() {
  return nlohmann::json::parse(R"({"name": "m", "vehicle": ")" + std::string(FTALLOC_DATA_DIR) +
                               R"(/vehicles/paper_auv.json", "runs": [{"allocator": "pseudo-inverse-qp"}]})");
}

std::string ErrorOf(const nlohmann::json& j) {
  Scenario s;
  std::string error;
  EXPECT_FALSE(ParseScenario(j, ".", AllAllocators(), &s, &error));
  return error;
}

TEST(ScenarioJson, EveryShippedScenarioLoads) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(FTALLOC_DATA_DIR) + "/scenarios")) {
    if (entry.path().extension() != ".json") continue;
    Scenario s;
    std::string error;
    EXPECT_TRUE(LoadScenario(entry.path().string(), AllAllocators(), &s, &error)) << error;
    EXPECT_FALSE(s.runs.empty());
    ++count;
  }
  EXPECT_GE(count, 6);
}

TEST(ScenarioJson, AStarRunExpandsToEveryRegisteredAllocator) {
  nlohmann::json j = Minimal();
  j["runs"] = {{{"controller", "sliding-mode"}, {"allocator", "*"}}};
  Scenario s;
  std::string error;
  ASSERT_TRUE(ParseScenario(j, ".", AllAllocators(), &s, &error)) << error;
  EXPECT_EQ(s.runs.size(), AllAllocators().names().size());
}

TEST(ScenarioJson, ErrorsNameTheField) {
  struct Case {
    const char* pointer;
    nlohmann::json value;
    const char* expected;
  };
  const Case cases[] = {
      {"/duration", -1, "scenario.duration"},
      {"/control_period", "fast", "scenario.control_period"},
      {"/runs/0/allocator", "no-such-allocator", "scenario.runs[0].allocator"},
      {"/runs/0/controller", "pid", "scenario.runs[0].controller"},
      {"/runs/0/constrained", "yes", "scenario.runs[0].constrained"},
      {"/faults", nlohmann::json::array({{{"actuator", "jet"}}}), "scenario.faults[0].actuator"},
      {"/faults", nlohmann::json::array({{{"actuator", "stern-port"}, {"profile", "ramp"}}}),
       "scenario.faults[0].duration"},
      {"/faults", nlohmann::json::array({{{"actuator", "stern-port"}, {"effectiveness", 1.5}}}),
       "scenario.faults[0].effectiveness"},
      {"/plant", {{"current", {0.1, 0.2}}}, "scenario.plant.current"},
      {"/reference", {{"depth", {{"changes", {{{"time", 1}}}}}}}, "scenario.reference.depth.changes[0]"},
      {"/initial", {{"speed", 1}}, "scenario.initial.speed"},
      {"/durration", 10, "scenario.durration: unknown field"},
      {"/vehicle", "/nonexistent/vehicle.json", "scenario.vehicle"},
  };
  for (const Case& c : cases) {
    nlohmann::json j = Minimal();
    j[nlohmann::json::json_pointer(c.pointer)] = c.value;
    const std::string error = ErrorOf(j);
    EXPECT_NE(error.find(c.expected), std::string::npos) << c.pointer << " → " << error;
  }
  nlohmann::json j = Minimal();
  j.erase("runs");
  EXPECT_NE(ErrorOf(j).find("scenario.runs"), std::string::npos);
}

// The limits of simulator.h bound a run's memory and time; each violation names its field.
TEST(ScenarioJson, TimingOutsideItsLimitsIsRefusedNamingTheField) {
  struct Case {
    double duration, integration_step, control_period;
    const char* expected;
  };
  const Case cases[] = {
      {1e308, 0.01, 0.05, "scenario.duration"},
      {1e20, 0.01, 0.05, "scenario.duration"},
      {kMaxDuration * 1.01, 0.01, 0.05, "scenario.duration"},
      {0.0, 0.01, 0.05, "scenario.duration"},
      {20, 5e-324, 0.05, "scenario.integration_step"},
      {20, kMinIntegrationStep / 2, 0.05, "scenario.integration_step"},
      {20, 2.0, 2.0, "scenario.integration_step"},
      {20, 0.01, 0.005, "scenario.control_period"},
      {20, 0.01, 40, "scenario.control_period"},
      {kMaxDuration, 0.01, 0.01, "scenario.control_period"},        // 1e7 control cycles
      {kMaxDuration, kMinIntegrationStep, 1.0, "scenario.integration_step"},  // 1e11 steps
  };
  for (const Case& c : cases) {
    nlohmann::json j = Minimal();
    j["duration"] = c.duration;
    j["integration_step"] = c.integration_step;
    j["control_period"] = c.control_period;
    const std::string error = ErrorOf(j);
    EXPECT_NE(error.find(c.expected), std::string::npos) << c.duration << " " << c.integration_step << " → " << error;
  }
  nlohmann::json longest = Minimal();
  longest["duration"] = kMaxDuration;
  longest["integration_step"] = 0.01;
  longest["control_period"] = kMaxDuration / kMaxControlCycles;
  Scenario s;
  std::string error;
  EXPECT_TRUE(ParseScenario(longest, ".", AllAllocators(), &s, &error)) << error;
}

}  // namespace
}  // namespace ftalloc::reference
