// `ftalloc report`'s deployment section: the shipped Cortex-M measurements
// (data/deployment/cortex_m.json) copied as they are and drawn, a malformed or absent shipped
// file, and the generator refusing a deployment.json with a missing field.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "report_fixture.h"

namespace ftalloc::cli_test {
namespace {

namespace fs = std::filesystem;

// The shipped Cortex-M measurements are copied as they are and drawn: every allocator of every
// target in its table, then the allocator recommended for each part.
TEST(CliReport, TheDeploymentSectionShowsEveryAllocatorAndTheRecommendationPerPart) {
  const nlohmann::json manifest = nlohmann::json::parse(ReadAll(kReport + "/report_inputs.json"));
  ASSERT_EQ(manifest["files"]["deployment"], "deployment.json") << manifest["files"].dump();
  const std::string copied = ReadAll(kReport + "/deployment.json");
  EXPECT_EQ(copied, ReadAll(std::string(FTALLOC_DATA_DIR) + "/deployment/cortex_m.json"));
  const nlohmann::json deployment = nlohmann::json::parse(copied);
  const std::string html = ReadAll(kReport + "/report.html");
  const std::size_t section =
      html.find("<h2 id=\"deployment\">Deployment on a flight controller: Cortex-M under QEMU");
  ASSERT_NE(section, std::string::npos);
  EXPECT_GT(section, html.find("<h2 id=\"footprint\""));
  EXPECT_NE(html.find(deployment["provenance"]["emulator"].get<std::string>(), section), std::string::npos);
  for (const auto& target : deployment["targets"]) {
    const std::size_t table = html.find("<table id=\"deployment-" + target["target"].get<std::string>() + "\"");
    ASSERT_NE(table, std::string::npos) << target["target"];
    const std::size_t next = html.find("<h3", table);  // the folded rows end before the next table
    const std::string rows = html.substr(table, next - table);
    for (const auto& a : target["allocators"]) {
      EXPECT_NE(rows.find("<tr><td>" + a["allocator"].get<std::string>() + "</td>"), std::string::npos)
          << a["allocator"];
    }
    for (const auto& part : target["recommendation"]) {
      if (!part.contains("recommended")) continue;
      EXPECT_NE(rows.find("fits an " + part["part"].get<std::string>() + ": <code>" +
                          part["recommended"].get<std::string>() + "</code>"),
                std::string::npos)
          << part.dump();
    }
  }
}

// A data directory with a malformed deployment file fails the report before any engine runs;
// one without the file gives files.deployment = null (a generator that draws nothing stands in).
TEST(CliReport, TheShippedDeploymentFileIsCheckedAndMayBeAbsent) {
  const std::string data = TempPath("deployment_data");
  fs::remove_all(data);
  fs::create_directories(data + "/deployment");
  const std::string file = data + "/deployment/cortex_m.json";
  const std::string report = "report --compare-demands 1 --margin-demands 1 --recommend-demands 1 --accuracy-cases 1"
                             " --vehicle " + Vehicle("paper_auv") + " --out " + TempPath("deployment_out");
  const std::string with_data = "FTALLOC_DATA_DIR=" + data;
  WriteAll(file, "{\"format\": ");
  CommandRun run = Ftalloc(report, with_data);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("deployment: " + file + ": not valid JSON"), std::string::npos) << run.err;
  WriteAll(file, R"({"format": "ftalloc-deployment/0", "targets": []})");
  run = Ftalloc(report, with_data);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find(file + ": format: expected ftalloc-deployment/1, got \"ftalloc-deployment/0\""),
            std::string::npos)
      << run.err;

  fs::remove(file);
  const std::string generator = TempPath("silent_generator.py");
  WriteAll(generator, "import sys\nsys.exit(0)\n");
  run = Ftalloc(report + " --generator " + generator, with_data);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json manifest = nlohmann::json::parse(ReadAll(TempPath("deployment_out") + "/report_inputs.json"));
  EXPECT_TRUE(manifest["files"]["deployment"].is_null()) << manifest["files"].dump();
  EXPECT_FALSE(fs::exists(TempPath("deployment_out") + "/deployment.json"));
}

TEST(CliReport, GeneratorNamesAMissingDeploymentFieldAndWritesNoPage) {
  const std::string copy = CopyOfReport("deployment_field");
  nlohmann::json deployment = nlohmann::json::parse(ReadAll(copy + "/deployment.json"));
  deployment["targets"][0]["allocators"][1].erase("stack_bytes");
  WriteAll(copy + "/deployment.json", deployment.dump());
  CommandRun run = Generator(copy);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find(copy + "/deployment.json: targets[0].allocators[1].stack_bytes: missing"), std::string::npos)
      << run.err;
  EXPECT_FALSE(fs::exists(copy + "/report.html"));

  deployment["provenance"].erase("emulator");
  WriteAll(copy + "/deployment.json", deployment.dump());
  run = Generator(copy);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("deployment.json: provenance.emulator: missing"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace ftalloc::cli_test
