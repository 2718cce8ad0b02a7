// The problem JSON format: every malformed field is named in the error.
#include <gtest/gtest.h>

#include <cmath>

#include "ftalloc/reference/json_reader.h"
#include "ftalloc/reference/problem_json.h"

namespace ftalloc::reference {
namespace {

const char* kValid = R"({"B": [[1, 0, 1], [0, 1, -1]], "tau": [0.5, 0.2], "lower": [-1, -1, -1],
  "upper": [1, 1, 1], "preferred": [0, 0, 0], "actuator_weights": [1, 2, 3], "demand_weights": [1, 1],
  "gamma": 1000, "fault_model": "weight-only",
  "health": [{"effectiveness": 0.5}, {"range": 0.5}, {"stuck": 0.25}]})";

TEST(ProblemJson, ParsesEveryField) {
  std::vector<Problem> problems;
  bool was_array = true;
  std::string error;
  ASSERT_TRUE(ParseProblems(nlohmann::json::parse(kValid), &problems, &was_array, &error)) << error;
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_FALSE(was_array);
  const Problem& p = problems[0];
  EXPECT_EQ(p.B.rows(), 2);
  EXPECT_EQ(p.B.cols(), 3);
  EXPECT_DOUBLE_EQ(p.B(1, 2), -1.0);
  EXPECT_DOUBLE_EQ(p.actuator_weight[2], 3.0);
  EXPECT_DOUBLE_EQ(p.gamma, 1000.0);
  EXPECT_EQ(p.fault_model, FaultModel::kWeightOnly);
  ASSERT_EQ(p.health.size(), 3u);
  EXPECT_DOUBLE_EQ(p.health[0].effectiveness, 0.5);
  EXPECT_DOUBLE_EQ(p.health[1].range, 0.5);
  ASSERT_TRUE(p.health[2].stuck.has_value());
  EXPECT_DOUBLE_EQ(*p.health[2].stuck, 0.25);
}

TEST(ProblemJson, RoundTripsThroughProblemToJson) {
  std::vector<Problem> first, second;
  bool was_array = false;
  std::string error;
  ASSERT_TRUE(ParseProblems(nlohmann::json::parse(kValid), &first, &was_array, &error));
  ASSERT_TRUE(ParseProblems(ProblemToJson(first[0]), &second, &was_array, &error)) << error;
  EXPECT_EQ(first[0].B, second[0].B);
  EXPECT_EQ(first[0].tau, second[0].tau);
  EXPECT_EQ(first[0].fault_model, second[0].fault_model);
  EXPECT_EQ(*second[0].health[2].stuck, 0.25);
}

// Rate limits: numbers, null or "inf" (unlimited); the three fields round-trip.
TEST(ProblemJson, ParsesAndRoundTripsRateLimits) {
  nlohmann::json j = nlohmann::json::parse(kValid);
  j["rate_limit"] = nlohmann::json::parse(R"([2.5, null, "inf"])");
  j["previous_command"] = {0.1, -0.2, 0.0};
  j["cycle_time"] = 0.02;
  std::vector<Problem> first, second;
  bool was_array = false;
  std::string error;
  ASSERT_TRUE(ParseProblems(j, &first, &was_array, &error)) << error;
  const Problem& p = first[0];
  ASSERT_TRUE(p.has_rate_limits());
  EXPECT_EQ(p.rate_limit[0], 2.5);
  EXPECT_TRUE(std::isinf(p.rate_limit[1]));
  EXPECT_TRUE(std::isinf(p.rate_limit[2]));
  EXPECT_EQ(p.previous_command[1], -0.2);
  EXPECT_EQ(p.cycle_time, 0.02);
  ASSERT_TRUE(ParseProblems(ProblemToJson(p), &second, &was_array, &error)) << error;
  EXPECT_EQ(second[0].rate_limit, p.rate_limit);
  EXPECT_EQ(second[0].previous_command, p.previous_command);
  EXPECT_EQ(second[0].cycle_time, p.cycle_time);
}

TEST(ProblemJson, RejectsARateThatIsNotANumberNamingTheEntry) {
  nlohmann::json j = nlohmann::json::parse(kValid);
  j["rate_limit"] = nlohmann::json::parse(R"([1, "fast", 2])");
  std::vector<Problem> problems;
  bool was_array = false;
  std::string error;
  EXPECT_FALSE(ParseProblems(j, &problems, &was_array, &error));
  EXPECT_NE(error.find("problem.rate_limit[1]"), std::string::npos) << error;
}

struct Corruption {
  const char* description;
  const char* json_pointer;  // field to replace
  const char* replacement;   // JSON text
  const char* named_field;   // the error must contain this
};

class ProblemJsonRejects : public ::testing::TestWithParam<Corruption> {};

TEST_P(ProblemJsonRejects, NamingTheField) {
  const Corruption& c = GetParam();
  nlohmann::json j = nlohmann::json::parse(kValid);
  if (std::string(c.replacement) == "DELETE") {
    j.erase(std::string(c.json_pointer).substr(1));
  } else {
    j[nlohmann::json::json_pointer(c.json_pointer)] = nlohmann::json::parse(c.replacement);
  }
  nlohmann::json array = nlohmann::json::array({nlohmann::json::parse(kValid), j});
  std::vector<Problem> problems;
  bool was_array = false;
  std::string error;
  EXPECT_FALSE(ParseProblems(array, &problems, &was_array, &error)) << c.description;
  EXPECT_NE(error.find(c.named_field), std::string::npos) << c.description << ": " << error;
}

INSTANTIATE_TEST_SUITE_P(
    Fields, ProblemJsonRejects,
    ::testing::Values(
        Corruption{"string in B", "/B/0/1", "\"x\"", "problems[1].B[0][1]"},
        Corruption{"ragged B", "/B/1", "[1, 2]", "problems[1].B[1]"},
        Corruption{"B not an array", "/B", "3", "problems[1].B"},
        Corruption{"tau missing", "/tau", "DELETE", "problems[1].tau"},
        Corruption{"null in lower", "/lower/2", "null", "problems[1].lower[2]"},
        Corruption{"upper an object", "/upper", "{}", "problems[1].upper"},
        Corruption{"gamma a string", "/gamma", "\"big\"", "problems[1].gamma"},
        Corruption{"health not an array", "/health", "1", "problems[1].health"},
        Corruption{"health entry unknown field", "/health/0/broken", "true", "problems[1].health[0].broken"},
        Corruption{"stuck a string", "/health/2/stuck", "\"yes\"", "problems[1].health[2].stuck"},
        Corruption{"unknown fault model", "/fault_model", "\"magic\"", "problems[1].fault_model"},
        Corruption{"misspelled field", "/actuator_weight", "[1, 1, 1]", "problems[1].actuator_weight"}),
    [](const auto& info) { return "Case" + std::to_string(info.index); });

// nlohmann alone keeps the last of two equal keys; the reader refuses the second, by its path.
TEST(ProblemJson, AKeyGivenTwiceInOneObjectIsRefusedNamingItsPath) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"tau": [1], "tau": [2]})", "tau: key given twice"},
      {R"([{"a": 1}, {"b": {"c": [0, {"d": 1, "d": 2}]}}])", "[1].b.c[1].d: key given twice"},
      {R"({"a": [[], {}, {"x": 1}], "b": {"x": 1, "y": {"x": 2}, "x": 3}})", "b.x: key given twice"},
  };
  for (const auto& [text, expected] : cases) {
    nlohmann::json value;
    std::string error;
    EXPECT_FALSE(ParseJsonText(text, "f.json", &value, &error)) << text;
    EXPECT_NE(error.find(std::string("f.json: ") + expected), std::string::npos) << text << " → " << error;
  }
  nlohmann::json value;
  std::string error;
  EXPECT_TRUE(ParseJsonText(R"({"x": 1, "y": {"x": 2}, "z": [{"x": 3}, {"x": 4}]})", "f.json", &value, &error))
      << error;
  EXPECT_EQ(value["z"][1]["x"], 4);
}

TEST(ProblemJson, MalformedTextSaysWhere) {
  nlohmann::json j;
  std::string error;
  EXPECT_FALSE(ParseJsonText("{\"B\": [[1, 2]", "input.json", &j, &error));
  EXPECT_NE(error.find("input.json"), std::string::npos);
  EXPECT_NE(error.find("malformed JSON"), std::string::npos);
}

// Found by fuzz/json_loaders_fuzzer: nlohmann throws out_of_range, not parse_error, for a
// number beyond double; it escaped ParseJsonText and terminated the program.
TEST(ProblemJson, ANumberBeyondDoubleIsMalformedNotFatal) {
  nlohmann::json j;
  std::string error;
  EXPECT_FALSE(ParseJsonText("{\"tau\": [0.70e0710678]}", "input.json", &j, &error));
  EXPECT_NE(error.find("input.json"), std::string::npos) << error;
}

TEST(ProblemJson, SolutionCarriesTheFieldsOfTheCommandLineFormat) {
  Solution s;
  s.u = Eigen::VectorXd::Ones(3);
  s.tau_achieved = Eigen::VectorXd::Zero(2);
  s.status = Status::kBestEffort;
  s.iterations = 2;
  s.unreachable_axes = 0b10;
  s.SetMessage("hello %d", 7);
  const nlohmann::json j = SolutionToJson("clipped-pseudo-inverse", s);
  EXPECT_EQ(j["allocator"], "clipped-pseudo-inverse");
  EXPECT_EQ(j["status"], "best-effort");
  EXPECT_EQ(j["u"].size(), 3u);
  EXPECT_EQ(j["tau_achieved"].size(), 2u);
  EXPECT_EQ(j["iterations"], 2);
  EXPECT_EQ(j["message"], "hello 7");
  EXPECT_EQ(j["unreachable_axes"], nlohmann::json::array({1}));
}

}  // namespace
}  // namespace ftalloc::reference
