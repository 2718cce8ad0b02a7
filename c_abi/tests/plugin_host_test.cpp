// Plugins loaded into a registry: a sound one answers like a built-in allocator; a broken one's
// out-of-bounds and NaN answers become numerical failures recorded as its defects, with a
// problem that replays them; its crash prints the problem before the process dies.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "allocation_counter.h"
#include "ftalloc/reference/json_reader.h"
#include "ftalloc/reference/problem_json.h"
#include "ftalloc/registry.h"
#include "plugin_defects.h"
#include "plugin_host.h"

namespace ftalloc::plugins {
namespace {

Registry& PluginRegistry() {
  static Registry* registry = [] {
    auto* r = new Registry;
    std::string error;
    EXPECT_TRUE(LoadPlugin(FTALLOC_TEST_PLUGIN, *r, &error)) << error;
    EXPECT_TRUE(LoadPlugin(FTALLOC_BROKEN_PLUGIN, *r, &error)) << error;
    return r;
  }();
  return *registry;
}

// 3 axes, 5 actuators, bounds [−1, 1]; τ inside the attainable set.
Problem SmallProblem() {
  Problem p;
  p.B.resize(3, 5);
  p.B << 1.0, 0.5, -0.3, 0.2, 0.0,  //
      0.0, 1.0, 0.4, -0.6, 0.3,     //
      0.2, -0.1, 1.0, 0.3, -0.8;
  p.lower = Eigen::VectorXd::Constant(5, -1.0);
  p.upper = Eigen::VectorXd::Constant(5, 1.0);
  p.tau = Eigen::Vector3d(0.3, -0.2, 0.4);
  return p;
}

// The same with actuator 1 failed and a demand that saturates the rest.
Problem FailedAndSaturated() {
  Problem p = SmallProblem();
  p.health.assign(5, ActuatorHealth{});
  p.health[1].effectiveness = 0.0;
  p.tau = Eigen::Vector3d(1.6, -1.5, 1.2);
  return p;
}

TEST(PluginHost, RegistersThePluginsAllocatorsWithTheirTraits) {
  const RegisteredAllocator* entry = PluginRegistry().Find("c-redistributed-pseudo-inverse");
  ASSERT_NE(entry, nullptr);
  EXPECT_EQ(entry->traits.solves, ProblemClass::kHeuristic);
  EXPECT_TRUE(entry->traits.allocation_free);
  EXPECT_NE(entry->summary.find("C plugin"), std::string::npos);
  EXPECT_NE(PluginRegistry().Find("broken-leaves-bounds"), nullptr);
}

TEST(PluginHost, ASoundPluginAnswersThroughTheInterface) {
  auto allocator = PluginRegistry().Create("c-redistributed-pseudo-inverse");
  ASSERT_NE(allocator, nullptr);
  Solution solution;
  const Problem p = SmallProblem();
  EXPECT_EQ(allocator->allocate(p, &solution), Status::kExact) << solution.message();
  EXPECT_LT((p.B * solution.u - p.tau).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((solution.tau_achieved - p.tau).cwiseAbs().maxCoeff(), 1e-9);
  const Problem failed = FailedAndSaturated();
  allocator->allocate(failed, &solution);
  EXPECT_TRUE(solution.IsUsable()) << solution.message();
  EXPECT_EQ(solution.u[1], 0.0);
  EXPECT_TRUE((solution.u.array() >= -1.0).all() && (solution.u.array() <= 1.0).all());
}

TEST(PluginHost, APluginAllocatorIsAllocationFreeAfterItsFirstCall) {
  auto allocator = PluginRegistry().Create("c-redistributed-pseudo-inverse");
  Solution solution;
  const Problem a = SmallProblem(), b = FailedAndSaturated();
  allocator->allocate(a, &solution);
  testing::ScopedAllocationCounter counter;
  for (int k = 0; k < 10; ++k) {
    allocator->allocate(a, &solution);
    allocator->allocate(b, &solution);
  }
  EXPECT_EQ(counter.count(), 0u);
}

TEST(PluginHost, LoadingALibraryTwiceRegistersItOnce) {
  const std::size_t before = PluginRegistry().entries().size();
  std::string error;
  EXPECT_TRUE(LoadPlugin(FTALLOC_TEST_PLUGIN, PluginRegistry(), &error)) << error;
  EXPECT_EQ(PluginRegistry().entries().size(), before);
}

TEST(PluginHost, RefusesWhatIsNotAPlugin) {
  Registry registry;
  std::string error;
  EXPECT_FALSE(LoadPlugin("/nonexistent/libnothing.so", registry, &error));
  EXPECT_NE(error.find("plugin /nonexistent/libnothing.so"), std::string::npos) << error;
  EXPECT_FALSE(LoadPlugin(FTALLOC_C_LIBRARY, registry, &error));  // a library, but no plugin
  EXPECT_NE(error.find("exports no ftalloc_plugin_register"), std::string::npos) << error;
  EXPECT_TRUE(registry.entries().empty());
}

TEST(PluginHost, RefusesANameAlreadyTaken) {
  Registry registry;
  ASSERT_TRUE(registry.Add(PluginRegistry().Find("c-redistributed-pseudo-inverse")->create));
  std::string error;
  EXPECT_FALSE(LoadPlugin(FTALLOC_TEST_PLUGIN, registry, &error));
  EXPECT_NE(error.find("'c-redistributed-pseudo-inverse': the name is taken"), std::string::npos) << error;
  EXPECT_EQ(registry.entries().size(), 1u);
}

// The defect becomes a numerical failure with u inside the box, recorded with a problem that
// `ftalloc solve` reads and on which the plugin fails again.
void ExpectDefectReplays(const std::string& name, const Problem& problem, const std::string& what) {
  auto allocator = PluginRegistry().Create(name);
  ASSERT_NE(allocator, nullptr);
  Solution solution;
  const long before = PluginDefectCount();
  EXPECT_EQ(allocator->allocate(problem, &solution), Status::kNumericalFailure);
  EXPECT_EQ(PluginDefectCount(), before + 1);
  EXPECT_NE(std::string(solution.message()).find("plugin defect: " + name + " " + what), std::string::npos)
      << solution.message();
  EXPECT_TRUE((solution.u.array() >= problem.lower.array()).all() && (solution.u.array() <= problem.upper.array()).all());

  char* text = nullptr;
  std::size_t length = 0;
  std::FILE* out = open_memstream(&text, &length);
  PrintPluginDefects(out);
  std::fclose(out);
  const std::string report(text, length);
  std::free(text);
  const std::string head = "allocator '" + name + "' of " FTALLOC_BROKEN_PLUGIN;
  const std::size_t at = report.find(head);
  ASSERT_NE(at, std::string::npos) << report;
  const std::size_t json_start = report.find("{\"notes\"", at);
  const std::size_t json_end = report.find("]}", json_start);
  ASSERT_NE(json_end, std::string::npos) << report;
  nlohmann::json json;
  std::string error;
  ASSERT_TRUE(reference::ParseJsonText(report.substr(json_start, json_end + 2 - json_start), "report", &json, &error))
      << error;
  std::vector<Problem> replay;
  bool was_array = false;
  ASSERT_TRUE(reference::ParseProblems(json, &replay, &was_array, &error)) << error;
  EXPECT_EQ(allocator->allocate(replay[0], &solution), Status::kNumericalFailure) << solution.message();
}

TEST(PluginDefects, LeavingTheBoundsIsThePluginsDefect) {
  ExpectDefectReplays("broken-leaves-bounds", FailedAndSaturated(), "returned u[");
}

TEST(PluginDefects, NaNIsThePluginsDefect) {
  Problem p = SmallProblem();
  p.tau[0] = 0.8;
  ExpectDefectReplays("broken-nan", p, "returned u[0] = nan");
}

TEST(PluginDefects, TheBrokenPluginIsSoundWhereItsDefectDoesNotApply) {
  for (const char* name : {"broken-leaves-bounds", "broken-nan", "broken-crash"}) {
    auto allocator = PluginRegistry().Create(name);
    Solution solution;
    EXPECT_EQ(allocator->allocate(SmallProblem(), &solution), Status::kExact) << name << ": " << solution.message();
  }
}

TEST(PluginDefectsDeathTest, ACrashPrintsTheAllocatorAndItsProblem) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  auto allocator = PluginRegistry().Create("broken-crash");
  Solution solution;
  const Problem p = FailedAndSaturated();
  EXPECT_DEATH(allocator->allocate(p, &solution),
               "plugin defect: allocator 'broken-crash' of .*libftalloc_test_broken_plugin.so crashed "
               "\\(Segmentation fault\\) on this problem:.*\"B\": \\[\\[1, 0, -0.2");
}

}  // namespace
}  // namespace ftalloc::plugins
