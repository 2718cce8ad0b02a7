// `ftalloc --plugin`: a plugin's allocators join every command; a broken plugin's out-of-contract
// answers make the command exit 3 with the defect and a problem that replays it; its crash
// names the allocator and the problem; a library that is not a plugin is refused.
#include <csignal>
#include <string>

#include "cli_runner.h"

namespace ftalloc::cli_test {
namespace {

const std::string kPlugin = FTALLOC_TEST_PLUGIN;
const std::string kBroken = FTALLOC_BROKEN_PLUGIN;

// 3 axes, 4 actuators; with `failed`, actuator 1 has failed and the demand saturates the rest.
std::string ProblemFile(bool failed) {
  const std::string path = TempPath(failed ? "failed.json" : "healthy.json");
  WriteAll(path, std::string(R"({"B": [[1, 0.5, -0.3, 0.2], [0, 1, 0.4, -0.6], [0.2, -0.1, 1, 0.3]],
                   "lower": [-1, -1, -1, -1], "upper": [1, 1, 1, 1], )") +
                     (failed ? R"("tau": [1.6, -1.5, 1.2], "health": [{}, {"effectiveness": 0}, {}, {}]})"
                             : R"("tau": [0.3, -0.2, 0.4]})"));
  return path;
}

TEST(CliPlugin, ThePluginsAllocatorsAreListed) {
  for (const std::string& arguments : {"--plugin " + kPlugin + " list --json", "list --json --plugin=" + kPlugin}) {
    const CommandRun run = Ftalloc(arguments);
    ASSERT_EQ(run.exit_code, 0) << arguments << ": " << run.err;
    bool found = false;
    for (const auto& entry : nlohmann::json::parse(run.out)) found |= entry["name"] == "c-redistributed-pseudo-inverse";
    EXPECT_TRUE(found) << run.out;
  }
  const CommandRun from_environment = Ftalloc("list", "FTALLOC_PLUGINS=/nonexistent/skipped.so::" + kPlugin);
  EXPECT_EQ(from_environment.exit_code, 2);  // every entry is loaded: the first fails
  EXPECT_NE(from_environment.err.find("FTALLOC_PLUGINS: plugin /nonexistent/skipped.so"), std::string::npos);
  const CommandRun listed = Ftalloc("list", "FTALLOC_PLUGINS=:" + kPlugin + ":");
  EXPECT_EQ(listed.exit_code, 0) << listed.err;
  EXPECT_NE(listed.out.find("c-redistributed-pseudo-inverse"), std::string::npos);
}

TEST(CliPlugin, SolvesWithAPluginAllocator) {
  const CommandRun run = Ftalloc("--plugin " + kPlugin + " solve --allocator c-redistributed-pseudo-inverse " +
                                 ProblemFile(false));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto result = nlohmann::json::parse(run.out);
  EXPECT_EQ(result["status"], "exact");
  EXPECT_EQ(result["allocator"], "c-redistributed-pseudo-inverse");
}

TEST(CliPlugin, ComparesAPluginWithTheBuiltIns) {
  const CommandRun run = Ftalloc("--plugin " + kPlugin +
                                 " compare --allocators c-redistributed-pseudo-inverse,redistributed-pseudo-inverse");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("c-redistributed-pseudo-inverse"), std::string::npos);
}

TEST(CliPlugin, ABrokenPluginsDefectsExitThreeWithAProblemThatReplaysThem) {
  const CommandRun run = Ftalloc("--plugin " + kBroken + " compare --allocators broken-leaves-bounds");
  EXPECT_EQ(run.exit_code, 3) << run.err;
  const std::string head = "ftalloc: plugin defect: allocator 'broken-leaves-bounds' of " + kBroken + " gave ";
  ASSERT_NE(run.err.find(head), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("outside ["), std::string::npos) << run.err;
  const std::size_t json_start = run.err.find("{\"notes\"");
  ASSERT_NE(json_start, std::string::npos) << run.err;
  const std::string replay = TempPath("replay.json");
  WriteAll(replay, run.err.substr(json_start));
  const CommandRun again = Ftalloc("--plugin " + kBroken + " solve --allocator broken-leaves-bounds " + replay);
  EXPECT_EQ(again.exit_code, 3) << again.err;
  EXPECT_EQ(nlohmann::json::parse(again.out)["status"], "numerical-failure") << again.out;
  EXPECT_NE(again.err.find(head + "1 defective answer; the first: returned u["), std::string::npos) << again.err;
}

TEST(CliPlugin, NaNFromAPluginIsItsDefect) {
  const std::string problem = TempPath("nan.json");
  WriteAll(problem, R"({"B": [[1, 0.5], [0, 1]], "lower": [-1, -1], "upper": [1, 1], "tau": [0.8, 0.1]})");
  const CommandRun run = Ftalloc("--plugin " + kBroken + " solve --allocator broken-nan " + problem);
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_NE(run.err.find("the first: returned u[0] = nan"), std::string::npos) << run.err;
  EXPECT_EQ(nlohmann::json::parse(run.out)["status"], "numerical-failure");
}

TEST(CliPlugin, ACrashNamesThePluginAndTheProblem) {
  const CommandRun run = Ftalloc("--plugin " + kBroken + " solve --allocator broken-crash " + ProblemFile(true));
  EXPECT_TRUE(run.exit_code == -1 || run.exit_code == 128 + SIGSEGV) << run.exit_code;
  EXPECT_NE(run.err.find("plugin defect: allocator 'broken-crash' of " + kBroken +
                         " crashed (Segmentation fault) on this problem:\n{\"notes\""),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("\"health\": [{\"effectiveness\": 1}, {\"effectiveness\": 0}"), std::string::npos) << run.err;
}

TEST(CliPlugin, RefusesWhatIsNotAPlugin) {
  const CommandRun missing = Ftalloc("--plugin /nonexistent/libnothing.so list");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("ftalloc: --plugin: plugin /nonexistent/libnothing.so: "), std::string::npos) << missing.err;
  const CommandRun not_a_plugin = Ftalloc(std::string("--plugin ") + FTALLOC_C_LIBRARY + " list");
  EXPECT_EQ(not_a_plugin.exit_code, 2);
  EXPECT_NE(not_a_plugin.err.find("exports no ftalloc_plugin_register"), std::string::npos) << not_a_plugin.err;
  const CommandRun no_path = Ftalloc("list --plugin");
  EXPECT_EQ(no_path.exit_code, 2);
  EXPECT_NE(no_path.err.find("--plugin: needs the path"), std::string::npos) << no_path.err;
}

}  // namespace
}  // namespace ftalloc::cli_test
