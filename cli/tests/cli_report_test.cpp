// `ftalloc report`: the small run of the report_small fixture (see CMakeLists.txt) wrote the page,
// the summary and every figure they reference, from result files with provenance; bad arguments
// exit 2 naming the argument; the generator refuses malformed or missing inputs, naming the file,
// and leaves no page behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <set>

#include "cli_runner.h"
#include "report_fixture.h"

namespace ftalloc::cli_test {
namespace {

namespace fs = std::filesystem;

// thruster_abrupt shortened to 40 s (the fixture's scenario; fast under ASan too).
const std::string kShortScenario = std::string(FTALLOC_SOURCE_DIR) + "/cli/tests/data/report_thruster_abrupt.json";

std::vector<std::string> Matches(const std::string& text, const std::string& pattern) {
  std::vector<std::string> found;
  const std::regex re(pattern);
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it) {
    found.push_back((*it)[1].str());
  }
  return found;
}

bool IsPng(const std::string& path) {
  const std::string bytes = ReadAll(path);
  return bytes.size() > 1000 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

TEST(CliReport, SmallRunWritesThePageTheSummaryAndEveryFigureTheyReference) {
  ASSERT_TRUE(fs::exists(kReport + "/report.html")) << "run through ctest: the report_small_run fixture writes "
                                                    << kReport;
  const std::string html = ReadAll(kReport + "/report.html");
  const std::string md = ReadAll(kReport + "/report.md");
  const auto images = Matches(html, R"(<img src="figures/([^"]+)\")");
  const auto md_images = Matches(md, R"(\]\(figures/([^)]+)\))");
  // 4 page-wide figures + 3 per figure scenario (one here).
  EXPECT_EQ(images.size(), 7u) << html.substr(0, 2000);
  EXPECT_EQ(std::set<std::string>(images.begin(), images.end()),
            std::set<std::string>(md_images.begin(), md_images.end()));
  for (const std::string name : {"latency_cdf_compare.png", "allocation_error.png", "margins.png", "accuracy.png",
                                  "thruster_abrupt_tau.png", "thruster_abrupt_commands.png",
                                  "thruster_abrupt_tracking.png"}) {
    EXPECT_NE(std::find(images.begin(), images.end(), name), images.end()) << name;
  }
  for (const std::string& name : images) EXPECT_TRUE(IsPng(kReport + "/figures/" + name)) << name;
  for (const std::string id : {"vehicles", "selection-bluerov2-heavy", "selection-paper-auv", "allocation-error",
                                "margins-paper-auv", "campaign-0", "paper-claims", "scenario-thruster_abrupt",
                                "accuracy", "footprint", "sources"}) {
    EXPECT_NE(html.find("<table id=\"" + id + "\""), std::string::npos) << id;
  }
  EXPECT_NE(html.find("Latency source: the compare run"), std::string::npos);
  EXPECT_NE(html.find("<title>ftalloc report: fault-tolerant control allocation for bluerov2-heavy, paper-auv</title>"),
            std::string::npos);
  EXPECT_EQ(html.find("Closed-loop scenarios: not run"), std::string::npos);
}

TEST(CliReport, EveryNumberComesFromResultFilesWithProvenance) {
  const nlohmann::json manifest = nlohmann::json::parse(ReadAll(kReport + "/report_inputs.json"));
  const std::string html = ReadAll(kReport + "/report.html");
  EXPECT_NE(html.find(manifest["provenance"]["git_commit"].get<std::string>()), std::string::npos);
  std::vector<std::string> files = {manifest["files"]["compare"], manifest["files"]["margins"],
                                    manifest["files"]["claims"], manifest["files"]["accuracy"],
                                    manifest["files"]["footprints"]};
  for (const auto& f : manifest["files"]["recommend"]) files.push_back(f);
  for (const auto& s : manifest["files"]["scenarios"]) files.push_back(s["metrics"]);
  for (const std::string& f : files) {
    const nlohmann::json document = nlohmann::json::parse(ReadAll(kReport + "/" + f));
    EXPECT_TRUE(document.contains("provenance")) << f;
    EXPECT_NE(html.find(f), std::string::npos) << f << " is not named as a source";
  }
  // The selection table's first row is recommend's rank 1.
  for (const auto& f : manifest["files"]["recommend"]) {
    const nlohmann::json r = nlohmann::json::parse(ReadAll(kReport + "/" + f.get<std::string>()));
    const std::string first = r["ranking"][0]["allocator"];
    const std::string table = html.substr(html.find("<table id=\"selection-" + r["vehicle"].get<std::string>()));
    EXPECT_EQ(table.find("<td>1</td><td>" + first + "</td>"), table.find("<tbody>") + 11) << f;
  }
  // Only the plotted runs have a time series (the rest are metrics only).
  const nlohmann::json metrics =
      nlohmann::json::parse(ReadAll(kReport + "/simulation/thruster_abrupt.metrics.json"));
  int series = 0;
  for (const auto& run : metrics["runs"]) series += run.contains("time_series");
  EXPECT_EQ(series, static_cast<int>(manifest["options"]["figure_runs"].size()));
  EXPECT_GT(metrics["runs"].size(), manifest["options"]["figure_runs"].size());
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(CliReport, FirstScreenAnswersWhichAllocatorPerVehicleWithItsNumbers) {
  const nlohmann::json manifest = nlohmann::json::parse(ReadAll(kReport + "/report_inputs.json"));
  const std::string html = ReadAll(kReport + "/report.html");
  ASSERT_LT(html.find("<section class=\"answer\""), html.find("<h2 id=\"vehicles\""));
  for (const auto& f : manifest["files"]["recommend"]) {
    const nlohmann::json r = nlohmann::json::parse(ReadAll(kReport + "/" + f.get<std::string>()));
    const std::string vehicle = r["vehicle"], first = r["ranking"][0]["allocator"];
    const std::size_t box = html.find("<section class=\"answer\" id=\"answer-" + vehicle + "\"");
    ASSERT_NE(box, std::string::npos) << vehicle;
    const std::string text = html.substr(box, html.find("</section>", box) - box);
    EXPECT_NE(text.find("data-allocator=\"" + first + "\""), std::string::npos) << text;  // budget 1e9: rank 1
    for (const std::string& part : std::vector<std::string>{"Deploy <code>" + first + "</code> on " + vehicle,
                                   "against the budget of <span class=\"num\">1e+09</span>\u00a0µs",
                                   "Fastest within a miss of 0.001", "For a single-precision FPU",
                                   "What the pseudo-inverse with clipping (<code>clipped-pseudo-inverse</code>",
                                   "of the force scale", "Next: benchmark it pinned"}) {
      EXPECT_NE(text.find(part), std::string::npos) << vehicle << ": " << part << "\n" << text;
    }
    // The ranking: five rows open, every reason of each shown; the rest folded in a second table.
    const std::size_t open = html.find("<table id=\"selection-" + vehicle + "\"");
    const std::string top = html.substr(open, html.find("</table>", open) - open);
    EXPECT_EQ(Count(top, "<tr>") - 1, 5) << vehicle;
    std::string reasons;
    for (const auto& reason : r["ranking"][0]["reasons"]) {
      reasons += (reasons.empty() ? "" : "; ") + reason.get<std::string>();
    }
    EXPECT_NE(top.find(reasons), std::string::npos) << reasons;
    const std::size_t rest = html.find("<table id=\"selection-" + vehicle + "-rest\"");
    ASSERT_NE(rest, std::string::npos);
    EXPECT_EQ(Count(html.substr(rest, html.find("</table>", rest) - rest), "<tr>") - 1,
              static_cast<int>(r["ranking"].size()) - 5);
  }
  // Every result file scanned: no number that cannot be right on the fixture's page.
  EXPECT_EQ(html.find("id=\"defects\""), std::string::npos);
  EXPECT_EQ(html.find("⚠ defect"), std::string::npos);
  // One line per allocator family by default; every allocator in the linked figures.
  for (const std::string name : {"latency_cdf_compare_all.png", "allocation_error_all.png"}) {
    EXPECT_NE(html.find("<a href=\"figures/" + name + "\">"), std::string::npos) << name;
    EXPECT_TRUE(IsPng(kReport + "/figures/" + name)) << name;
  }
}

TEST(CliReport, SummaryMarkdownIsAShortJobSummaryWithTheAnswerFirst) {
  const std::string md = ReadAll(kReport + "/report.md");
  std::vector<std::string> lines;
  for (std::size_t at = 0, end; at < md.size(); at = end + 1) {
    end = md.find('\n', at);
    if (end == std::string::npos) end = md.size();
    lines.push_back(md.substr(at, end - at));
  }
  ASSERT_GT(lines.size(), 6u);
  EXPECT_EQ(lines[2], "## Which allocator to deploy");
  EXPECT_EQ(lines[4].rfind("### bluerov2-heavy: deploy `", 0), 0u) << lines[4];
  EXPECT_EQ(lines[6].rfind("Deploy `", 0), 0u) << lines[6];
  EXPECT_LT(lines.size(), 120u);  // a summary, not the page: top five rows per vehicle, figures linked
  EXPECT_LT(md.size(), 40000u);
  EXPECT_EQ(md.find("<table"), std::string::npos);
  EXPECT_NE(md.find("more rows in report.html"), std::string::npos);
}

TEST(CliReport, AnAbsurdNumberIsFlaggedAsADefectAndNotRecommended) {
  const std::string copy = CopyOfReport("absurd");
  const std::string file = copy + "/recommend.bluerov2-heavy.json";
  nlohmann::json r = nlohmann::json::parse(ReadAll(file));
  r["ranking"][0]["fault_excess_max"] = 3.25e+296;  // the issue's 3.22e+296: a floor of 1e-300 in a denominator
  WriteAll(file, r.dump());
  nlohmann::json compare = nlohmann::json::parse(ReadAll(copy + "/compare.json"));
  compare["rows"][0]["mean_error"] = 1.5;  // a miss above the force scale
  WriteAll(copy + "/compare.json", compare.dump());
  const CommandRun run = Generator(copy);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string html = ReadAll(copy + "/report.html"), md = ReadAll(copy + "/report.md");
  const std::string second = r["ranking"][1]["allocator"];
  EXPECT_NE(html.find("id=\"answer-bluerov2-heavy\" data-vehicle=\"bluerov2-heavy\" data-allocator=\"" + second),
            std::string::npos);
  EXPECT_NE(html.find("id=\"defects\""), std::string::npos);
  EXPECT_NE(html.find("recommend.bluerov2-heavy.json: ranking[0].fault_excess_max = 3.25e+296: larger than 1e+100"),
            std::string::npos);
  EXPECT_NE(html.find("compare.json: rows[0].mean_error = 1.5: a fraction of the force scale above 1"),
            std::string::npos);
  EXPECT_NE(html.find("<td>⚠ defect (larger than 1e+100): 3.25e+296</td>"), std::string::npos);
  EXPECT_EQ(html.find("3.2e+296"), std::string::npos);  // never printed as a result
  EXPECT_NE(md.find("cannot be right"), std::string::npos);
}

// --campaign reads a compressed campaign file through; its rows are the summary of every record.
TEST(CliReport, ACampaignFileIsSummarisedPerAllocatorAndDemandKind) {
  const nlohmann::json campaign = nlohmann::json::parse(ReadAll(kReport + "/campaign_0.json"));
  EXPECT_EQ(campaign["records"], 60);  // 30 cases × 2 allocators
  EXPECT_EQ(campaign["expected_records"], 60);
  EXPECT_TRUE(campaign["complete"].get<bool>());
  std::int64_t records = 0;
  for (const auto& row : campaign["rows"]) records += row["records"].get<std::int64_t>();
  EXPECT_EQ(records, 60);
  EXPECT_EQ(campaign["campaign"]["vehicles"][0]["name"], "paper-auv");
  const std::string html = ReadAll(kReport + "/report.html");
  EXPECT_NE(html.find("Monte Carlo campaigns"), std::string::npos);
  EXPECT_NE(html.find("30 cases on paper-auv, seed 1 (complete)"), std::string::npos);
}

TEST(CliReport, ACampaignRecordOutsideItsBoundsIsFlaggedAsADefect) {
  const std::string copy = CopyOfReport("campaign_violation");
  const std::string file = copy + "/campaign_0.json";
  nlohmann::json campaign = nlohmann::json::parse(ReadAll(file));
  campaign["rows"][0]["bound_violations"] = 2;
  WriteAll(file, campaign.dump());
  const CommandRun run = Generator(copy);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string html = ReadAll(copy + "/report.html");
  EXPECT_NE(html.find("campaign_0.json: rows[0].bound_violations = 2: commands outside their bounds"),
            std::string::npos);
  EXPECT_NE(html.find(">⚠ defect (commands outside their bounds): 2</td>"), std::string::npos);
}

TEST(CliReport, BadArgumentsExitTwoNamingTheArgument) {
  const std::string out = " --out " + TempPath("bad_out");
  struct Case {
    std::string arguments, named;
  } cases[] = {
      {"--compare-demands 0", "--compare-demands"},
      {"--vehicle /nonexistent/vehicle.json", "--vehicle"},
      {"--scenarios /nonexistent/scenario.json", "--scenarios"},
      {"--python /nonexistent/python3", "--python"},
      {"--generator /nonexistent/make_report.py", "--generator"},
      {"--bench-json /nonexistent/bench.json", "--bench-json"},
      {"--campaign /nonexistent/campaign.jsonl", "--campaign"},
      {"--campaign " + std::string(FTALLOC_DATA_DIR) + "/vehicles/paper_auv.json", "--campaign: "},
      {"--latency-budget-us -1", "--latency-budget-us"},
      {"--no-such-option", "--no-such-option"},
  };
  for (const Case& c : cases) {
    const CommandRun run = Ftalloc("report" + out + " " + c.arguments);
    EXPECT_EQ(run.exit_code, 2) << c.arguments << ": " << run.err;
    EXPECT_NE(run.err.find(c.named), std::string::npos) << c.arguments << ": " << run.err;
  }
  EXPECT_FALSE(fs::exists(TempPath("bad_out") + "/report.html"));
}

TEST(CliReport, BadScenarioOrFigureScenarioExitsTwoBeforeAnyPage) {
  const std::string bad = TempPath("bad_scenario.json");
  WriteAll(bad, "{\"name\": \"x\", ");
  const std::string out = TempPath("bad_scenario_out");
  const std::string fast = " --compare-demands 1 --margin-demands 1 --recommend-demands 1 --out " + out;
  CommandRun run = Ftalloc("report" + fast + " --scenarios " + bad);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("bad_scenario.json"), std::string::npos) << run.err;
  run = Ftalloc("report" + fast + " --scenarios " + kShortScenario + " --figure-scenarios thruster_slow");
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("--figure-scenarios"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(out + "/report.html"));
}

// The short scenario cut to 5 s and one run, renamed, the vehicle by absolute path (it is written
// elsewhere).
std::string TinyScenario() {
  nlohmann::json scenario = nlohmann::json::parse(ReadAll(kShortScenario));
  scenario["name"] = "tiny";  // not a default figure scenario: no figure runs needed
  scenario["vehicle"] = Vehicle("paper_auv");
  scenario["duration"] = 5.0;
  scenario["faults"][0]["start"] = 3.0;
  scenario["runs"] = nlohmann::json::array({scenario["runs"][3]});  // pi-qp
  const std::string file = TempPath("tiny_scenario.json");
  WriteAll(file, scenario.dump());
  return file;
}

TEST(CliReport, AFailingGeneratorFailsTheCommandAndLeavesNoPage) {
  const std::string generator = TempPath("failing_generator.py");
  WriteAll(generator, "import sys\nsys.exit(3)\n");
  const std::string out = TempPath("failing_generator_out");
  fs::create_directories(out);
  WriteAll(out + "/report.html", "<html>an earlier page</html>");
  // --accuracy-cases 1: the accuracy study at its default 40 cases takes minutes under ASan.
  const CommandRun run = Ftalloc("report --compare-demands 1 --margin-demands 1 --recommend-demands 1 --accuracy-cases 1"
                                 " --out " + out + " --vehicle " + Vehicle("paper_auv") + " --scenarios " + TinyScenario() +
                                 " --generator " + generator);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("failed (exit 3)"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(out + "/report.html"));
}

TEST(CliReport, GeneratorNamesAMalformedFileAndWritesNoPage) {
  const std::string copy = CopyOfReport("malformed");
  WriteAll(copy + "/compare.json", ReadAll(copy + "/compare.json").substr(0, 500));  // cut mid-document
  const CommandRun run = Generator(copy);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find(copy + "/compare.json: not valid JSON"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(copy + "/report.html"));  // the old page was removed, no new one written
  EXPECT_FALSE(fs::exists(copy + "/report.md"));
}

TEST(CliReport, GeneratorNamesAMissingFileOrFieldOrBadTimeSeries) {
  std::string copy = CopyOfReport("missing");
  fs::remove(copy + "/margins.json");
  CommandRun run = Generator(copy);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find(copy + "/margins.json: missing"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(copy + "/report.html"));

  copy = CopyOfReport("field");
  nlohmann::json claims = nlohmann::json::parse(ReadAll(copy + "/claims.json"));
  claims["claims"][0].erase("verdict");
  WriteAll(copy + "/claims.json", claims.dump());
  run = Generator(copy);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("claims.json: claims[0].verdict: missing"), std::string::npos) << run.err;

  copy = CopyOfReport("vehicles");
  nlohmann::json manifest = nlohmann::json::parse(ReadAll(copy + "/report_inputs.json"));
  manifest.erase("vehicles");
  WriteAll(copy + "/report_inputs.json", manifest.dump());
  run = Generator(copy);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("report_inputs.json: vehicles: missing"), std::string::npos) << run.err;

  copy = CopyOfReport("claims_without_scenarios");
  manifest = nlohmann::json::parse(ReadAll(copy + "/report_inputs.json"));
  manifest["files"]["claims"] = nullptr;  // scenarios listed, claims not
  WriteAll(copy + "/report_inputs.json", manifest.dump());
  run = Generator(copy);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("files.claims: expected with scenarios and null without them"), std::string::npos)
      << run.err;

  copy = CopyOfReport("accuracy");
  nlohmann::json accuracy = nlohmann::json::parse(ReadAll(copy + "/accuracy.json"));
  accuracy["rows"][1]["error_max"] = "large";
  WriteAll(copy + "/accuracy.json", accuracy.dump());
  run = Generator(copy);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("accuracy.json: rows[1].error_max: expected a number"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(copy + "/report.html"));

  copy = CopyOfReport("series");
  const std::string csv = copy + "/simulation/thruster_abrupt.pi-qp.csv";
  WriteAll(csv, ReadAll(csv) + "1,2,3\n");
  run = Generator(copy);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("thruster_abrupt.pi-qp.csv: line"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(copy + "/report.html"));
}

TEST(CliReport, GeneratorDrawsABenchmarkRunWhenThereIsOne) {
  const std::string copy = CopyOfReport("bench");
  nlohmann::json bench = {{"context", {{"host_name", "test"}, {"date", "2026-12-13"}, {"num_cpus", 2}}},
                          {"benchmarks", nlohmann::json::array()}};
  int k = 0;
  for (const std::string allocator : {"active-set-sls", "pseudo-inverse"}) {
    for (const std::string set : {"vehicle/paper-auv/healthy", "cold-set/(5,8)"}) {
      const double base = 100.0 * ++k;
      bench["benchmarks"].push_back({{"name", allocator + "/" + set + "/manual_time"}, {"run_type", "iteration"},
                                     {"p50_ns", base}, {"p90_ns", 2 * base}, {"p99_ns", 3 * base},
                                     {"p999_ns", 4 * base}, {"max_ns", 5 * base},
                                     {"p50_per_llt_factor_solve", 1.5}});
    }
  }
  WriteAll(copy + "/bench.json", bench.dump());
  nlohmann::json manifest = nlohmann::json::parse(ReadAll(copy + "/report_inputs.json"));
  manifest["files"]["bench"] = "bench.json";
  WriteAll(copy + "/report_inputs.json", manifest.dump());
  const CommandRun run = Generator(copy);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string html = ReadAll(copy + "/report.html");
  EXPECT_TRUE(IsPng(copy + "/figures/latency_cdf_bench.png"));
  EXPECT_NE(html.find("Latency source: the benchmark run bench.json"), std::string::npos);
  EXPECT_NE(html.find("<table id=\"bench-vehicle\""), std::string::npos);
  EXPECT_NE(html.find("<td>400 / 1200 (1.50×)</td>"), std::string::npos);  // pseudo-inverse on the vehicle set

  bench["benchmarks"][0].erase("p99_ns");
  WriteAll(copy + "/bench.json", bench.dump());
  const CommandRun bad = Generator(copy);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("bench.json: benchmarks[0] (active-set-sls/vehicle/paper-auv/healthy).p99_ns: missing"),
            std::string::npos)
      << bad.err;
}

}  // namespace
}  // namespace ftalloc::cli_test
