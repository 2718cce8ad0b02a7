// `ftalloc campaign`: shards merged equal one run, interrupted runs resume losing nothing,
// foreign files and bad arguments are refused with the argument named.
#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <regex>
#include <sstream>

#include "cli_runner.h"

namespace ftalloc::cli_test {
namespace {

// Small, but with a warm-start allocator (state must not cross cases) and every fault kind.
std::string Campaign(int cases = 24, int seed = 5) {
  return "campaign --vehicle " + Vehicle("paper_auv") + " --vehicle " + Vehicle("bluerov2_heavy") +
         " --cases " + std::to_string(cases) + " --seed " + std::to_string(seed) +
         " --fault-probability 0.4 --allocators active-set-sls,warm-active-set-wls,redistributed-pseudo-inverse";
}
const std::string kCampaign = Campaign();

struct Records {
  nlohmann::json header;
  std::vector<nlohmann::json> records;  // in file order, without latency_us (measured)
};

// Only complete (newline-terminated) lines: a run killed mid-write leaves a partial last line,
// which `campaign` itself drops on resume.
Records Read(const std::string& path) {
  Records r;
  std::string text = ReadAll(path);
  text.erase(text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1);
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    nlohmann::json value = nlohmann::json::parse(line);
    if (value["type"] == "header") {
      r.header = value;
      continue;
    }
    value.erase("latency_us");
    r.records.push_back(value);
  }
  return r;
}

// Records keyed by (case, allocator), for comparing files whose order may differ.
std::map<std::pair<long, std::string>, nlohmann::json> ByCase(const Records& r) {
  std::map<std::pair<long, std::string>, nlohmann::json> out;
  for (const auto& record : r.records) out[{record["case"].get<long>(), record["allocator"]}] = record;
  return out;
}

std::string Unsharded() {
  static const std::string path = [] {
    const std::string p = TempPath("full.jsonl");
    std::remove(p.c_str());
    const CommandRun run = Ftalloc(kCampaign + " --output " + p);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return p;
  }();
  return path;
}

TEST(CliCampaign, WritesAHeaderAndOneRecordPerCaseAndAllocator) {
  const Records r = Read(Unsharded());
  EXPECT_EQ(r.header["format"], "ftalloc-campaign/1");
  EXPECT_EQ(r.header["campaign"]["seed"], 5);
  EXPECT_TRUE(r.header["provenance"].contains("git_commit"));
  ASSERT_EQ(r.records.size(), 24u * 3u);
  std::map<std::string, int> kinds;
  for (const auto& record : r.records) {
    for (const char* key : {"case", "vehicle", "health", "demand_kind", "tau", "allocator", "status", "error",
                            "effort", "bound_violations", "iterations"}) {
      EXPECT_TRUE(record.contains(key)) << key;
    }
    if (record["bound_violations"].is_number()) {
      EXPECT_EQ(record["bound_violations"], 0);
    }
    // Interior demands only: on a vertex of a faulted box SLS may stop 1e-7 short (best-effort).
    if (record["allocator"] == "active-set-sls" && record["demand_kind"] == "attainable") {
      EXPECT_EQ(record["status"], "exact") << record.dump();
    }
    ++kinds[record["demand_kind"]];
  }
  EXPECT_EQ(kinds.size(), 3u);
}

TEST(CliCampaign, ShardsMergedEqualAnUnshardedRun) {
  std::string inputs;
  for (int i = 0; i < 3; ++i) {
    const std::string shard = TempPath("shard" + std::to_string(i) + ".jsonl");
    std::remove(shard.c_str());
    const CommandRun run = Ftalloc(kCampaign + " --shard " + std::to_string(i) + "/3 --output " + shard);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    for (const auto& record : Read(shard).records) EXPECT_EQ(record["case"].get<int>() % 3, i);
    inputs += " " + shard;
  }
  const std::string merged = TempPath("merged.jsonl");
  const CommandRun merge = Ftalloc("campaign merge " + merged + inputs + inputs);  // duplicates too
  ASSERT_EQ(merge.exit_code, 0) << merge.err;
  EXPECT_NE(merge.out.find("72 of 72 record(s)"), std::string::npos) << merge.out;
  EXPECT_NE(merge.out.find("warm-active-set-wls"), std::string::npos) << merge.out;
  EXPECT_NE(merge.out.find("err_p99"), std::string::npos) << merge.out;
  const Records full = Read(Unsharded()), combined = Read(merged);
  EXPECT_EQ(combined.records, full.records);  // same records, same order (case, allocator)
  EXPECT_EQ(combined.header["campaign"], full.header["campaign"]);
}

// The file is the same whatever --jobs, byte for byte but for latency_us and the creation time.
TEST(CliCampaign, AnyNumberOfWorkersWritesTheSameBytes) {
  const std::regex measured(R"re("(latency_us|created_utc)":[^,}]*)re");
  std::string expected;
  for (const std::string jobs : {"1", "2", "5"}) {
    const std::string path = TempPath("jobs" + jobs + ".jsonl");
    std::remove(path.c_str());
    const CommandRun run = Ftalloc(kCampaign + " --jobs " + jobs + " --output " + path);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const std::string text = std::regex_replace(ReadAll(path), measured, "");
    if (expected.empty()) expected = text;
    EXPECT_EQ(text, expected) << "--jobs " << jobs;
    EXPECT_NE(text.find("pinned to one CPU"), std::string::npos);  // the header says how latency_us is measured
  }
}

TEST(CliCampaign, ACompressedShardResumesAndMergesIntoThePlainRecords) {
  const std::string shard = TempPath("compressed.jsonl.zst");
  std::remove(shard.c_str());
  ASSERT_EQ(Ftalloc(kCampaign + " --compress zstd --output " + shard).exit_code, 0);
  const std::string bytes = ReadAll(shard);
  EXPECT_EQ(bytes.substr(0, 4), std::string("\x28\xb5\x2f\xfd"));
  WriteAll(shard, bytes.substr(0, bytes.size() / 2));  // a kill inside the last frame
  const CommandRun plain_resume = Ftalloc(kCampaign + " --output " + shard);  // no --compress
  EXPECT_EQ(plain_resume.exit_code, 2);
  EXPECT_NE(plain_resume.err.find("compressed with zstd: resume it with --compress zstd"), std::string::npos)
      << plain_resume.err;
  const CommandRun resumed = Ftalloc(kCampaign + " --compress zstd --output " + shard);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resuming"), std::string::npos) << resumed.err;
  const std::string merged = TempPath("from_compressed.jsonl");
  ASSERT_EQ(Ftalloc("campaign merge " + merged + " " + shard).exit_code, 0);
  EXPECT_EQ(Read(merged).records, Read(Unsharded()).records);
}

TEST(CliCampaign, ResumesATruncatedFileToTheSameRecords) {
  const std::string full = ReadAll(Unsharded());
  const std::string path = TempPath("resumed.jsonl");
  WriteAll(path, full.substr(0, full.size() / 2 + 7));  // cut in the middle of a line
  const CommandRun run = Ftalloc(kCampaign + " --output " + path);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("resuming"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("truncated last line dropped"), std::string::npos) << run.err;
  EXPECT_EQ(Read(path).records, Read(Unsharded()).records);
  // Once complete, a re-run writes nothing.
  const CommandRun again = Ftalloc(kCampaign + " --output " + path);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find(": 0 record(s) written"), std::string::npos) << again.out;
}

TEST(CliCampaign, AKilledRunResumedLosesNothing) {
  // Long enough to be killed in the middle even on a loaded machine (1000 cases took ~50 ms in
  // Release and a loaded run once finished before the poller saw 20 lines): SIGKILL once 20
  // lines are on disk.
  const std::string arguments = "campaign --vehicle " + Vehicle("paper_auv") +
                                " --cases 3000 --allocators redistributed-pseudo-inverse,active-set-sls";
  const std::string path = TempPath("killed.jsonl"), reference = TempPath("uninterrupted.jsonl");
  std::remove(path.c_str());
  std::remove(reference.c_str());
  const std::string kill_script = "sh -c '" + std::string(FTALLOC_BINARY) + " " + arguments + " --output " + path +
                                  " >/dev/null 2>&1 & pid=$!; "
                                  "while [ \"$(cat " + path + " 2>/dev/null | wc -l)\" -lt 20 ]; do sleep 0.001; done; "
                                  "kill -9 $pid; wait $pid; exit 0'";
  ASSERT_EQ(std::system(kill_script.c_str()), 0);
  const std::size_t killed_records = Read(path).records.size();
  EXPECT_LT(killed_records, 6000u) << "the run finished before it was killed";
  const CommandRun resumed = Ftalloc(arguments + " --output " + path);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resuming"), std::string::npos) << resumed.err;
  ASSERT_EQ(Ftalloc(arguments + " --output " + reference).exit_code, 0);
  const Records once = Read(reference), twice = Read(path);
  EXPECT_EQ(twice.records.size(), 6000u);
  EXPECT_EQ(ByCase(twice), ByCase(once));
}

TEST(CliCampaign, RefusesToResumeAnotherCampaignsFile) {
  const std::string path = TempPath("foreign.jsonl");
  WriteAll(path, ReadAll(Unsharded()));
  const CommandRun run = Ftalloc(Campaign(24, 6) + " --output " + path);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--output"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("different campaign"), std::string::npos) << run.err;
  WriteAll(path, "not json\n");
  const CommandRun garbage = Ftalloc(kCampaign + " --output " + path);
  EXPECT_EQ(garbage.exit_code, 2);
  EXPECT_NE(garbage.err.find("header"), std::string::npos) << garbage.err;
}

TEST(CliCampaign, MergeRefusesShardsOfDifferentCampaignsAndFlagsMissingRecords) {
  const std::string other = TempPath("other.jsonl");
  std::remove(other.c_str());
  ASSERT_EQ(Ftalloc(Campaign(24, 9) + " --shard 0/4 --output " + other).exit_code, 0);
  const CommandRun mixed = Ftalloc("campaign merge " + TempPath("mixed.jsonl") + " " + Unsharded() + " " + other);
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_NE(mixed.err.find("different campaign"), std::string::npos) << mixed.err;
  const CommandRun partial = Ftalloc("campaign merge " + TempPath("partial.jsonl") + " " + other);
  EXPECT_EQ(partial.exit_code, 1);
  EXPECT_NE(partial.err.find("incomplete"), std::string::npos) << partial.err;
  EXPECT_EQ(Ftalloc("campaign merge --allow-incomplete " + TempPath("partial.jsonl") + " " + other).exit_code, 0);
}

// A copy of `path` with `edit` applied to its line `index` (0: the header).
std::string EditedCopy(const std::string& path, const std::string& name, std::size_t index,
                       const std::function<void(nlohmann::json&)>& edit) {
  std::istringstream lines(ReadAll(path));
  std::string line, text;
  for (std::size_t i = 0; std::getline(lines, line); ++i) {
    if (i == index) {
      nlohmann::json value = nlohmann::json::parse(line);
      edit(value);
      line = value.dump();
    }
    text += line + "\n";
  }
  const std::string copy = TempPath(name);
  WriteAll(copy, text);
  return copy;
}

std::string Shard(int index, int count) {
  const std::string path = TempPath("build_shard" + std::to_string(index) + ".jsonl");
  std::remove(path.c_str());
  const CommandRun run = Ftalloc(kCampaign + " --shard " + std::to_string(index) + "/" + std::to_string(count) +
                                 " --output " + path);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return path;
}

TEST(CliCampaign, MergeRefusesShardsOfAnotherBuildUnlessAskedAndThenRecordsEach) {
  const std::string foreign = EditedCopy(Shard(1, 2), "foreign.jsonl", 0, [](nlohmann::json& header) {
    header["provenance"]["git_commit"] = "0123abc";
    header["provenance"]["ftalloc_version"] = "0.0.1";
  });
  const std::string inputs = " " + Shard(0, 2) + " " + foreign;
  const CommandRun refused = Ftalloc("campaign merge " + TempPath("mixed_build.jsonl") + inputs);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("ftalloc 0.0.1, commit 0123abc"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("--allow-mixed-provenance"), std::string::npos) << refused.err;
  EXPECT_FALSE(std::ifstream(TempPath("mixed_build.jsonl")).good());

  const CommandRun allowed =
      Ftalloc("campaign merge --allow-mixed-provenance " + TempPath("mixed_build.jsonl") + inputs);
  ASSERT_EQ(allowed.exit_code, 0) << allowed.err;
  const nlohmann::json header = Read(TempPath("mixed_build.jsonl")).header;
  EXPECT_TRUE(header["mixed_provenance"].get<bool>());
  EXPECT_TRUE(header["complete"].get<bool>());
  ASSERT_EQ(header["shard"]["merged_from"].size(), 2u);
  EXPECT_EQ(header["shard"]["merged_from"][1]["provenance"]["git_commit"], "0123abc");
  EXPECT_EQ(header["shard"]["merged_from"][0]["provenance"]["git_commit"], header["provenance"]["git_commit"]);
}

TEST(CliCampaign, RefusesToResumeAFileWrittenByAnotherBuild) {
  const std::string foreign = EditedCopy(Shard(0, 4), "foreign_resume.jsonl", 0, [](nlohmann::json& header) {
    header["provenance"]["git_commit"] = "0123abc";
  });
  const std::string before = ReadAll(foreign);
  const CommandRun run = Ftalloc(kCampaign + " --shard 0/4 --output " + foreign);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("commit 0123abc"), std::string::npos) << run.err;
  EXPECT_EQ(ReadAll(foreign), before);
}

TEST(CliCampaign, MergeRefusesTwoDifferentRecordsOfOneCaseAndAllocatorNamingThem) {
  const nlohmann::json first = Read(Unsharded()).records.front();
  const std::string changed = EditedCopy(Unsharded(), "conflict.jsonl", 1, [](nlohmann::json& record) {
    record["effort"] = record["effort"].is_number() ? record["effort"].get<double>() * 2 + 1 : 1.0;
  });
  const CommandRun run = Ftalloc("campaign merge " + TempPath("conflict_out.jsonl") + " " + Unsharded() + " " + changed);
  EXPECT_EQ(run.exit_code, 2);
  const std::string named = "case " + std::to_string(first["case"].get<int>()) + ", allocator " +
                            first["allocator"].get<std::string>();
  EXPECT_NE(run.err.find(named), std::string::npos) << run.err;

  const std::string timed_again = EditedCopy(Unsharded(), "latency_only.jsonl", 1, [](nlohmann::json& record) {
    record["latency_us"] = 12345.0;  // measured: a repeat that differs only here is the same record
  });
  const CommandRun same = Ftalloc("campaign merge " + TempPath("same_out.jsonl") + " " + Unsharded() + " " + timed_again);
  EXPECT_EQ(same.exit_code, 0) << same.err;
  EXPECT_NE(same.out.find("72 duplicate(s) dropped"), std::string::npos) << same.out;
}

TEST(CliCampaign, IncompleteMergeSaysSoInItsHeader) {
  const std::string out = TempPath("incomplete.jsonl");
  const CommandRun run = Ftalloc("campaign merge --allow-incomplete " + out + " " + Shard(1, 3));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json header = Read(out).header;
  EXPECT_FALSE(header["complete"].get<bool>());
  EXPECT_EQ(header["missing_records"], 16 * 3);
  EXPECT_EQ(header["first_missing_case"], 0);
  const CommandRun whole = Ftalloc("campaign merge " + TempPath("whole.jsonl") + " " + Unsharded());
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  EXPECT_TRUE(Read(TempPath("whole.jsonl")).header["complete"].get<bool>());
  EXPECT_EQ(Read(TempPath("whole.jsonl")).header["missing_records"], 0);
}

TEST(CliCampaign, BadArgumentsExitTwoNamingTheArgument) {
  for (const char* shard : {"3/3", "x", "1/0", "-1/2"}) {
    const CommandRun run = Ftalloc(kCampaign + " --shard " + shard + " --output " + TempPath("bad.jsonl"));
    EXPECT_EQ(run.exit_code, 2) << shard;
    EXPECT_NE(run.err.find("--shard"), std::string::npos) << shard << ": " << run.err;
  }
  const CommandRun allocator = Ftalloc("campaign --cases 2 --allocators nope --output " + TempPath("bad.jsonl"));
  EXPECT_EQ(allocator.exit_code, 2);
  EXPECT_NE(allocator.err.find("'nope'"), std::string::npos) << allocator.err;
  const CommandRun cases = Ftalloc("campaign --cases 0");
  EXPECT_EQ(cases.exit_code, 2);
  EXPECT_NE(cases.err.find("--cases"), std::string::npos) << cases.err;
  const CommandRun vehicle = Ftalloc("campaign --vehicle /nonexistent.json");
  EXPECT_EQ(vehicle.exit_code, 2);
  EXPECT_NE(vehicle.err.find("--vehicle"), std::string::npos) << vehicle.err;
  const CommandRun merge = Ftalloc("campaign merge " + TempPath("m.jsonl") + " /nonexistent.jsonl");
  EXPECT_EQ(merge.exit_code, 2);
  EXPECT_NE(merge.err.find("nonexistent"), std::string::npos) << merge.err;
  for (const char* option : {"--compress gzip", "--jobs 0", "--jobs x"}) {
    const CommandRun run = Ftalloc(kCampaign + " " + option + " --output " + TempPath("bad.jsonl"));
    EXPECT_EQ(run.exit_code, 2) << option;
    EXPECT_NE(run.err.find(std::string(option).substr(0, std::string(option).find(' '))), std::string::npos)
        << option << ": " << run.err;
  }
  const CommandRun merge_compress = Ftalloc("campaign merge --compress xz " + TempPath("m.jsonl") + " " + Unsharded());
  EXPECT_EQ(merge_compress.exit_code, 2);
  EXPECT_NE(merge_compress.err.find("--compress"), std::string::npos) << merge_compress.err;
}

TEST(CliCampaign, ProgressBarOnRequestAndHelp) {
  const std::string path = TempPath("progress.jsonl");
  std::remove(path.c_str());
  const CommandRun run = Ftalloc(Campaign(3) + " --progress --output " + path);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("3/3 100.0%"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("left"), std::string::npos) << run.err;
  std::remove(TempPath("quiet.jsonl").c_str());
  const CommandRun quiet = Ftalloc(Campaign(3) + " --output " + TempPath("quiet.jsonl"));
  EXPECT_EQ(quiet.err.find("left"), std::string::npos) << quiet.err;  // stderr is a file, not a TTY
  const CommandRun help = Ftalloc("campaign --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--shard"), std::string::npos);
  EXPECT_NE(help.out.find("resume"), std::string::npos);
  EXPECT_EQ(Ftalloc("campaign merge --help").exit_code, 0);
}

}  // namespace
}  // namespace ftalloc::cli_test
