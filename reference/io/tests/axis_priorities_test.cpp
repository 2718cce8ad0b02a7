// Axis priorities in a vehicle file, a problem file and on the command line: groups or levels
// read into one level per row, and each class of mistake refused with its JSON path.
#include <gtest/gtest.h>

#include "ftalloc/reference/axis_priorities.h"
#include "ftalloc/reference/problem_json.h"
#include "ftalloc/reference/vehicle_json.h"

namespace ftalloc::reference {
namespace {

using nlohmann::json;

json Rotor(const std::string& name, double x, double y, double km) {
  return {{"name", name}, {"type", "rotor"}, {"position", {x, y, 0}}, {"axis", {0, 0, -1}},
          {"thrust_coefficient", 1}, {"moment_coefficient", km}, {"lower", 0}, {"upper", 1}};
}

json Quadrotor(const json& priorities) {
  json j = {{"name", "quad"}, {"axes", {"Z", "K", "M", "N"}},
            {"actuators", {Rotor("m1", 1, 1, 0.05), Rotor("m2", -1, -1, 0.05), Rotor("m3", 1, -1, -0.05),
                           Rotor("m4", -1, 1, -0.05)}}};
  if (!priorities.is_null()) j["priorities"] = priorities;
  return j;
}

std::vector<int> Levels(const json& priorities) {
  Vehicle v;
  std::string error;
  EXPECT_TRUE(ParseVehicle(Quadrotor(priorities), "q.json", &v, &error)) << error;
  return v.axis_priority;
}

std::string Refusal(const json& priorities) {
  Vehicle v;
  std::string error;
  EXPECT_FALSE(ParseVehicle(Quadrotor(priorities), "q.json", &v, &error)) << priorities.dump();
  return error;
}

#define EXPECT_REFUSED(priorities, text)                              \
  do {                                                                \
    const std::string refusal = Refusal(priorities);                  \
    EXPECT_NE(refusal.find(text), std::string::npos) << refusal;      \
  } while (false)

TEST(AxisPriorities, GroupsBecomeOneLevelPerAxisHighestFirst) {
  EXPECT_EQ(Levels(json::parse(R"([["Z", "K", "M"], ["N"]])")), (std::vector<int>{0, 0, 0, 1}));
  EXPECT_EQ(Levels(json::parse(R"([["N"], ["K", "M"], ["Z"]])")), (std::vector<int>{2, 1, 1, 0}));
  EXPECT_TRUE(Levels(nullptr).empty()) << "no priorities: none given";
}

TEST(AxisPriorities, LevelsPerAxisReadAsGiven) {
  EXPECT_EQ(Levels(json::parse(R"({"Z": 0, "K": 0, "M": 0, "N": 1})")), (std::vector<int>{0, 0, 0, 1}));
  EXPECT_EQ(Levels(json::parse(R"({"N": 3, "Z": 1, "K": 1, "M": 2})")), (std::vector<int>{1, 1, 2, 3}));
}

TEST(AxisPriorities, AxesNamedNowhereFormALastGroup) {
  EXPECT_EQ(Levels(json::parse(R"([["Z"], ["K", "M"]])")), (std::vector<int>{0, 1, 1, 2}));
  EXPECT_EQ(Levels(json::parse(R"({"Z": 0, "K": 0, "M": 0})")), (std::vector<int>{0, 0, 0, 1}));
}

TEST(AxisPriorities, AnAxisTheVehicleHasNotIsRefusedWithItsPath) {
  EXPECT_REFUSED(json::parse(R"([["Z", "K", "M"], ["Q"]])"),
                 "q.json: priorities[1][0]: \"Q\" is not an axis of this vehicle (Z K M N)");
  EXPECT_REFUSED(json::parse(R"([["Z", "X"]])"), "priorities[0][1]: \"X\" is not an axis of this vehicle");
  EXPECT_REFUSED(json::parse(R"([["Z", 3]])"), "priorities[0][1]: 3 is not an axis of this vehicle");
  EXPECT_REFUSED(json::parse(R"({"Z": 0, "Y": 1})"), "priorities.Y: \"Y\" is not an axis of this vehicle");
}

TEST(AxisPriorities, AnAxisNamedTwiceIsRefused) {
  EXPECT_REFUSED(json::parse(R"([["Z", "K"], ["M", "Z"]])"),
                 "priorities[1][1]: \"Z\" given twice (already at priorities[0][0]");
  EXPECT_REFUSED(json::parse(R"([["N", "N"]])"), "priorities[0][1]: \"N\" given twice");
}

TEST(AxisPriorities, AnEmptyGroupOrListIsRefused) {
  EXPECT_REFUSED(json::parse(R"([["Z", "K", "M"], []])"), "priorities[1]: expected a non-empty array of axes");
  EXPECT_REFUSED(json::array(), "priorities: expected at least one group");
  EXPECT_REFUSED(json::object(), "priorities: expected at least one axis with its level");
}

TEST(AxisPriorities, AWrongShapeOrLevelIsRefused) {
  EXPECT_REFUSED(json("Z,K,M;N"), "priorities: expected groups of axes, highest priority first");
  EXPECT_REFUSED(json::parse(R"([["Z"], "N"])"), "priorities[1]: expected a non-empty array of axes (one group), got string");
  EXPECT_REFUSED(json::parse(R"({"Z": -1})"), "priorities.Z: expected a level, an integer in [0, 1000]");
  EXPECT_REFUSED(json::parse(R"({"Z": 0.5})"), "priorities.Z: expected a level");
}

TEST(AxisPriorities, CommandLineTextReadsLikeTheGroups) {
  const PriorityRows rows = VehiclePriorityRows({"Z", "K", "M", "N"});
  std::vector<int> levels;
  std::string error;
  ASSERT_TRUE(ParseAxisPriorityText("Z,K,M;N", "--priorities", rows, &levels, &error)) << error;
  EXPECT_EQ(levels, (std::vector<int>{0, 0, 0, 1}));
  ASSERT_TRUE(ParseAxisPriorityText(" N ; Z , K ", "--priorities", rows, &levels, &error)) << error;
  EXPECT_EQ(levels, (std::vector<int>{1, 1, 2, 0}));
  EXPECT_FALSE(ParseAxisPriorityText("Z,K,M;Q", "--priorities", rows, &levels, &error));
  EXPECT_NE(error.find("--priorities[1][0]: \"Q\" is not an axis of this vehicle (Z K M N)"), std::string::npos)
      << error;
  EXPECT_FALSE(ParseAxisPriorityText("Z,K;;N", "--priorities", rows, &levels, &error));
  EXPECT_NE(error.find("--priorities[1]: expected a non-empty array"), std::string::npos) << error;
  EXPECT_FALSE(ParseAxisPriorityText("", "--priorities", rows, &levels, &error));
}

json Problem6(const json& priorities) {
  json p = {{"B", json::array()}, {"tau", {0, 0, 0, 0, 0, 0}}, {"lower", {-1}}, {"upper", {1}}};
  for (int i = 0; i < 6; ++i) p["B"].push_back({1.0});
  p["priorities"] = priorities;
  return p;
}

TEST(AxisPriorities, AProblemNamesRowsByIndexOrBySixAxisNames) {
  Problem problem;
  std::vector<int> levels;
  std::string error;
  ASSERT_TRUE(ParseProblem(Problem6(json::parse(R"([["Z", "K", "M"], ["N"]])")), "problem", &problem, &error,
                           &levels)) << error;
  EXPECT_EQ(levels, (std::vector<int>{2, 2, 0, 0, 0, 1})) << "X and Y named nowhere: a group after N";
  ASSERT_TRUE(ParseProblem(Problem6(json::parse(R"([[2, 3, 4], [5, 0, 1]])")), "problem", &problem, &error, &levels));
  EXPECT_EQ(levels, (std::vector<int>{1, 1, 0, 0, 0, 1}));
  json two_rows = {{"B", {{1.0}, {1.0}}}, {"tau", {0, 0}}, {"lower", {-1}}, {"upper", {1}}, {"priorities", {{1}, {0}}}};
  ASSERT_TRUE(ParseProblem(two_rows, "problem", &problem, &error, &levels)) << error;
  EXPECT_EQ(levels, (std::vector<int>{1, 0}));
  two_rows["priorities"] = json::parse(R"([["Z"], [0]])");
  EXPECT_FALSE(ParseProblem(two_rows, "problem", &problem, &error, &levels));
  EXPECT_NE(error.find("problem.priorities[0][0]: \"Z\" is not a row of this problem (0..1)"), std::string::npos)
      << error;
  two_rows["priorities"] = json::parse(R"([[0], [2]])");
  EXPECT_FALSE(ParseProblem(two_rows, "problem", &problem, &error, &levels));
  EXPECT_NE(error.find("problem.priorities[1][0]: 2 is not a row of this problem"), std::string::npos) << error;
}

TEST(AxisPriorities, AProblemWithoutPrioritiesHasNone) {
  Problem problem;
  std::vector<int> levels = {7};
  std::string error;
  json p = Problem6(nullptr);
  p.erase("priorities");
  ASSERT_TRUE(ParseProblem(p, "problem", &problem, &error, &levels)) << error;
  EXPECT_TRUE(levels.empty());
}

}  // namespace
}  // namespace ftalloc::reference
