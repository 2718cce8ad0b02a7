// `ftalloc margins`: the JSON carries the hand-computed margins of a tiny vehicle; the shipped
// vehicles are the default; bad files exit 2 naming the argument.
#include <gtest/gtest.h>

#include "../../reference/vehicles/tests/tiny_vehicle.h"
#include "cli_runner.h"

namespace ftalloc::cli_test {
namespace {

TEST(CliMargins, JsonHoldsTheHandComputedMarginsOfATinyVehicle) {
  const std::string vehicle = TempPath("tiny.json"), json = TempPath("margins.json");
  WriteAll(vehicle, kTinyVehicleJson);
  const CommandRun run = Ftalloc("margins --vehicle " + vehicle + " --demands 50 --json " + json);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("port failed"), std::string::npos) << run.out;
  const nlohmann::json out = nlohmann::json::parse(ReadAll(json));
  EXPECT_TRUE(out["provenance"].contains("git_commit"));
  const auto& cases = out["vehicles"][0]["cases"];
  ASSERT_EQ(cases.size(), 3u);
  EXPECT_EQ(cases[0]["attainable_share"], 1.0);
  const auto& healthy_n = cases[0]["axes"][1];  // see tiny_vehicle.h and fault_margins_test
  EXPECT_EQ(healthy_n["axis"], "N");
  EXPECT_NEAR(healthy_n["support_max"].get<double>(), 4.0, 1e-12);
  EXPECT_NEAR(healthy_n["pure_max"].get<double>(), 3.0, 1e-6);
  EXPECT_NEAR(healthy_n["pure_min"].get<double>(), -3.0, 1e-6);
  const auto& failed_x = cases[1]["axes"][0];
  EXPECT_NEAR(failed_x["support_max"].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(failed_x["pure_max"].get<double>(), 1.0, 1e-6);
  EXPECT_LT(cases[1]["attainable_share"].get<double>(), 1.0);
}

TEST(CliMargins, DefaultsToTheShippedVehicles) {
  const CommandRun run = Ftalloc("margins --demands 10");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("bluerov2-heavy"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("paper-auv"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("pure_max"), std::string::npos) << run.out;
}

TEST(CliMargins, BadVehicleFileExitsTwoNamingIt) {
  const std::string vehicle = TempPath("broken.json");
  WriteAll(vehicle, R"({"name": "x", "sources": ["s"], "axes": ["Q"], "actuators": []})");
  const CommandRun run = Ftalloc("margins --vehicle " + vehicle);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--vehicle"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("axes[0]"), std::string::npos) << run.err;
  const CommandRun missing = Ftalloc("margins --vehicle /nonexistent.json");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("--vehicle"), std::string::npos) << missing.err;
  EXPECT_EQ(Ftalloc("margins --demands 0").exit_code, 2);
  const CommandRun help = Ftalloc("margins --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("support function"), std::string::npos) << help.out;
}

}  // namespace
}  // namespace ftalloc::cli_test
