// Campaign files read back tolerate an interrupted write; a shard file is resumed only by the
// same campaign, shard and build, and a resumed run appends just the missing records.
#include "ftalloc/reference/campaign_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "ftalloc/reference/all_allocators.h"
#include "ftalloc/reference/campaign_merge.h"
#include "shipped_vehicles.h"

namespace ftalloc::reference {
namespace {

using Verdict = CampaignResume::Verdict;

std::string TempPath(const std::string& name) {
  return std::string(::testing::TempDir()) + "/ftalloc_campaign_" + std::to_string(getpid()) + "_" + name;
}

std::string TempFile(const std::string& name, const std::string& content) {
  const std::string path = TempPath(name);
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

std::string ReadAll(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

TEST(CampaignFile, DropsATruncatedLastLineAndSaysWhereTheFileIsComplete) {
  const std::string header = R"({"type":"header","campaign":{"seed":1}})";
  const std::string record = R"({"type":"case","case":0,"allocator":"x","status":"exact"})";
  const std::string complete = header + "\n" + record + "\n";
  const std::string path = TempFile("truncated.jsonl", complete + R"({"type":"case","case":1,"allo)");
  CampaignFile file;
  std::string error;
  ASSERT_TRUE(ReadCampaignFile(path, &file, &error)) << error;
  EXPECT_TRUE(file.truncated_last_line);
  EXPECT_EQ(file.complete_bytes, complete.size());
  EXPECT_EQ(file.records.size(), 1u);
  EXPECT_EQ(file.header["campaign"]["seed"], 1);
}

TEST(CampaignFile, RejectsACorruptMiddleLineAndAMissingHeader) {
  const std::string header = R"({"type":"header","campaign":{"seed":1}})";
  CampaignFile file;
  std::string error;
  EXPECT_FALSE(ReadCampaignFile(TempFile("corrupt.jsonl", header + "\n{oops\n{}\n"), &file, &error));
  EXPECT_NE(error.find(":2: not a JSON record"), std::string::npos) << error;
  EXPECT_FALSE(ReadCampaignFile(TempFile("noheader.jsonl", "{\"type\":\"case\"}\n"), &file, &error));
  EXPECT_NE(error.find("header"), std::string::npos) << error;
}

// A repeat that differs only in the measured latency is the same record; any other difference
// is a conflict, named by line, case and allocator.
TEST(CampaignFile, DropsIdenticalRepeatsAndRefusesADifferentOne) {
  const std::string header = R"({"type":"header","campaign":{"seed":1}})";
  const std::string record = R"({"type":"case","case":3,"allocator":"x","status":"exact","latency_us":1.0})";
  const std::string timed_again = R"({"type":"case","case":3,"allocator":"x","status":"exact","latency_us":7.0})";
  const std::string differs = R"({"type":"case","case":3,"allocator":"x","status":"best-effort","latency_us":1.0})";
  CampaignFile file;
  std::string error;
  ASSERT_TRUE(ReadCampaignFile(TempFile("repeat.jsonl", header + "\n" + record + "\n" + timed_again + "\n"), &file,
                               &error))
      << error;
  EXPECT_EQ(file.records.size(), 1u);
  EXPECT_EQ(file.duplicates, 1);
  EXPECT_FALSE(ReadCampaignFile(TempFile("conflict.jsonl", header + "\n" + record + "\n" + differs + "\n"), &file,
                                &error));
  EXPECT_NE(error.find(":3: case 3, allocator x: a second record that differs"), std::string::npos) << error;
}

// Four cases of two allocators on the shipped vehicles.
CampaignRunner SmallCampaign() {
  CampaignOptions options;
  options.cases = 4;
  options.allocators = {"active-set-sls", "redistributed-pseudo-inverse"};
  CampaignRunner runner;
  std::string error;
  EXPECT_TRUE(runner.Init({LoadShippedVehicle("bluerov2_heavy"), LoadShippedVehicle("paper_auv")}, options,
                          AllAllocators(), &error))
      << error;
  return runner;
}

// Writes cases [0, count) of shard 0/1 to a new file at `path`.
void WriteCases(CampaignRunner& runner, const std::string& path, std::int64_t count) {
  std::filesystem::remove(path);
  const nlohmann::json identity = CampaignIdentity(runner.vehicles(), runner.options());
  CampaignResume resume = ResumeCampaignFile(path, identity, 0, 1);
  ASSERT_EQ(resume.verdict, Verdict::kNew);
  CampaignShardWriter writer;
  std::string error;
  ASSERT_TRUE(writer.Open(path, std::move(resume), identity, 0, 1, &error)) << error;
  for (std::int64_t k = 0; k < count; ++k) ASSERT_TRUE(writer.RunCase(runner, k, &error)) << error;
  std::vector<nlohmann::json> records;
  int violations = -1;
  ASSERT_TRUE(writer.Finish(&records, &violations, &error)) << error;
  EXPECT_EQ(records.size(), static_cast<std::size_t>(2 * count));
  EXPECT_EQ(violations, 0);
}

TEST(CampaignShardFile, ResumingCutsATruncatedLineAndAppendsOnlyTheMissingRecords) {
  CampaignRunner runner = SmallCampaign();
  const std::string path = TempPath("resume.jsonl");
  WriteCases(runner, path, 2);
  const std::string written = ReadAll(path);
  std::filesystem::resize_file(path, written.size() - 5);  // the last record (case 1) cut
  const nlohmann::json identity = CampaignIdentity(runner.vehicles(), runner.options());
  CampaignResume resume = ResumeCampaignFile(path, identity, 0, 1);
  ASSERT_EQ(resume.verdict, Verdict::kResume) << resume.detail;
  EXPECT_TRUE(resume.existing.truncated_last_line);
  EXPECT_EQ(resume.existing.records.size(), 3u);
  EXPECT_EQ(std::filesystem::file_size(path), resume.existing.complete_bytes);
  CampaignShardWriter writer;
  std::string error;
  ASSERT_TRUE(writer.Open(path, std::move(resume), identity, 0, 1, &error)) << error;
  EXPECT_EQ(writer.CasesToDo(runner), (std::vector<std::int64_t>{1, 2, 3}));
  ASSERT_TRUE(writer.RunCase(runner, 1, &error)) << error;
  EXPECT_EQ(writer.written(), 1);  // only the allocator whose record was cut
  std::vector<nlohmann::json> records;
  int violations = -1;
  ASSERT_TRUE(writer.Finish(&records, &violations, &error)) << error;
  ASSERT_EQ(records.size(), 4u);
  EXPECT_EQ(ReadAll(path).find("\"type\":\"header\""), ReadAll(path).rfind("\"type\":\"header\""));  // one header
}

TEST(CampaignShardFile, RefusesADirectoryAForeignFileAnotherShardAndAnotherBuild) {
  CampaignRunner runner = SmallCampaign();
  const nlohmann::json identity = CampaignIdentity(runner.vehicles(), runner.options());
  EXPECT_EQ(ResumeCampaignFile(::testing::TempDir(), identity, 0, 1).verdict, Verdict::kIsDirectory);
  const CampaignResume foreign = ResumeCampaignFile(TempFile("foreign.jsonl", "hello\nworld\n"), identity, 0, 1);
  EXPECT_EQ(foreign.verdict, Verdict::kUnreadable);
  EXPECT_NE(foreign.detail.find("not a JSON record"), std::string::npos) << foreign.detail;
  const std::string path = TempPath("shard.jsonl");
  WriteCases(runner, path, 1);
  EXPECT_EQ(ResumeCampaignFile(path, identity, 1, 2).verdict, Verdict::kOtherCampaignOrShard);
  std::string text = ReadAll(path);
  nlohmann::json header = nlohmann::json::parse(text.substr(0, text.find('\n')));
  header["provenance"]["git_commit"] = "0123abc";
  const std::string other = TempFile("other_build.jsonl", header.dump() + text.substr(text.find('\n')));
  const CampaignResume build = ResumeCampaignFile(other, identity, 0, 1);
  EXPECT_EQ(build.verdict, Verdict::kOtherBuild);
  EXPECT_NE(build.detail.find("commit 0123abc"), std::string::npos) << build.detail;
  EXPECT_NE(build.this_build, build.detail);
}

TEST(CampaignShardFile, AMergedFileHoldsItsHeaderThenTheRecords) {
  CampaignRunner runner = SmallCampaign();
  const std::string shard = TempPath("to_merge.jsonl"), merged_path = TempPath("merged.jsonl");
  WriteCases(runner, shard, 4);
  MergedCampaign merged;
  std::string error;
  ASSERT_TRUE(MergeCampaignFiles({shard}, {}, &merged, &error)) << error;
  ASSERT_TRUE(WriteMergedCampaign(merged_path, merged, &error)) << error;
  CampaignFile file;
  ASSERT_TRUE(ReadCampaignFile(merged_path, &file, &error)) << error;
  EXPECT_EQ(file.header, merged.header);
  EXPECT_EQ(file.records.size(), 8u);
  EXPECT_FALSE(file.truncated_last_line);
}

}  // namespace
}  // namespace ftalloc::reference
