// A shard run writes the same records whatever its workers, its interruptions and its shards:
// resumed, sharded and merged files equal the uninterrupted single-threaded run record for record.
#include "ftalloc/reference/campaign_shard_run.h"

#include <gtest/gtest.h>

#include "campaign_test_files.h"
#include "ftalloc/reference/campaign_merge.h"

namespace ftalloc::reference {
namespace {

std::vector<Compression> Compressions() {
  std::vector<Compression> all = {Compression::kNone};
  if (ZstdAvailable()) all.push_back(Compression::kZstd);
  return all;
}

TEST(CampaignShardRun, TheWorkersDoNotChangeTheRecordsOrTheirOrder) {
  const CampaignRunner runner = SmallCampaign(24);
  const std::string one = TempPath("jobs1.jsonl");
  std::filesystem::remove(one);
  const ShardRunResult single = WriteShard(runner, one, 0, 1, 1, Compression::kNone);
  EXPECT_EQ(single.written, 48);
  EXPECT_EQ(single.summary.records(), 48);
  const std::vector<std::string> expected = RecordLinesWithoutLatency(one);
  ASSERT_EQ(expected.size(), 48u);
  for (int jobs : {2, 3, 8}) {
    for (Compression compression : Compressions()) {
      const std::string path = TempPath("jobs" + std::to_string(jobs) + CompressionName(compression) + ".jsonl");
      std::filesystem::remove(path);
      const ShardRunResult run = WriteShard(runner, path, 0, 1, jobs, compression);
      EXPECT_EQ(run.summary.Table().substr(0, 200), single.summary.Table().substr(0, 200));
      EXPECT_EQ(RecordLinesWithoutLatency(path), expected) << jobs << " jobs, " << CompressionName(compression);
    }
  }
}

// Cut anywhere (a kill mid-write), the file resumes to exactly the uninterrupted records.
TEST(CampaignShardRun, AFileCutAnywhereResumesToTheSameRecords) {
  const CampaignRunner runner = SmallCampaign(6);
  for (Compression compression : Compressions()) {
    const std::string whole = TempPath(std::string("whole_") + CompressionName(compression));
    std::filesystem::remove(whole);
    WriteShard(runner, whole, 0, 1, 1, compression);
    const std::vector<std::string> expected = RecordLinesWithoutLatency(whole);
    const std::string bytes = ReadAll(whole);
    for (std::size_t cut = 1; cut < bytes.size(); cut += 1 + bytes.size() / 23) {
      const std::string path = TempFile("cut.jsonl", bytes.substr(0, cut));
      const nlohmann::json identity = CampaignIdentity(runner.vehicles(), runner.options());
      const CampaignResume resume = ResumeCampaignFile(path, identity, 0, 1, compression);
      if (resume.verdict == CampaignResume::Verdict::kUnreadable) {  // the header itself was cut
        EXPECT_NE(resume.detail.find("header"), std::string::npos) << resume.detail;
        continue;
      }
      WriteShard(runner, path, 0, 1, 2, compression);
      EXPECT_EQ(RecordLinesWithoutLatency(path), expected) << "cut at " << cut << " of " << bytes.size();
    }
  }
}

TEST(CampaignShardRun, ShardsMergedEqualTheUnshardedRunRecordForRecord) {
  const CampaignRunner runner = SmallCampaign(10);
  const std::string whole = TempPath("unsharded.jsonl");
  std::filesystem::remove(whole);
  WriteShard(runner, whole, 0, 1, 1, Compression::kNone);
  std::vector<std::string> shards;
  for (int i = 0; i < 3; ++i) {
    const Compression compression = Compressions()[static_cast<std::size_t>(i) % Compressions().size()];
    shards.push_back(TempPath("shard" + std::to_string(i) + ".jsonl"));
    std::filesystem::remove(shards.back());
    WriteShard(runner, shards.back(), i, 3, 2, compression);
  }
  shards.push_back(shards[1]);  // a shard given twice: its records are identical repeats
  for (Compression compression : Compressions()) {
    const std::string merged_path = TempPath("merged.jsonl");
    MergedCampaign merged;
    std::string error;
    CampaignMergeOptions options;
    options.compression = compression;
    ASSERT_TRUE(MergeCampaignFiles(shards, merged_path, options, &merged, &error)) << error;
    EXPECT_TRUE(merged.complete());
    EXPECT_EQ(merged.records, 20);
    EXPECT_EQ(merged.duplicates, 6);  // shard 1/3: cases 1, 4 and 7, two allocators each
    EXPECT_EQ(merged.header["complete"], true);
    EXPECT_EQ(merged.header["shard"]["merged_from"].size(), 4u);
    EXPECT_EQ(RecordLinesWithoutLatency(merged_path), RecordLinesWithoutLatency(whole));
    CampaignFileReader reader;
    ASSERT_TRUE(reader.Open(merged_path, &error)) << error;
    EXPECT_EQ(reader.header(), merged.header);
    EXPECT_EQ(reader.compression(), compression);
  }
}

TEST(CampaignShardRun, AMergeWithRecordsMissingSaysWhichCaseComesFirst) {
  const CampaignRunner runner = SmallCampaign(10);
  const std::string shard = TempPath("shard_1_of_3.jsonl");
  std::filesystem::remove(shard);
  WriteShard(runner, shard, 1, 3, 1, Compression::kNone);
  MergedCampaign merged;
  std::string error;
  ASSERT_TRUE(MergeCampaignFiles({shard}, TempPath("incomplete.jsonl"), {}, &merged, &error)) << error;
  EXPECT_FALSE(merged.complete());
  EXPECT_EQ(merged.header["complete"], false);
  EXPECT_EQ(merged.header["missing_records"], 20 - 6);
  EXPECT_EQ(merged.header["first_missing_case"], 0);
}

TEST(CampaignShardRun, AMergeRefusesAConflictAnotherCampaignAndLeavesItsOutputAlone) {
  const CampaignRunner runner = SmallCampaign(3);
  const std::string shard = TempPath("conflict_a.jsonl");
  std::filesystem::remove(shard);
  WriteShard(runner, shard, 0, 1, 1, Compression::kNone);
  std::string text = ReadAll(shard);
  const std::size_t status = text.find("\"status\":\"", text.find('\n'));
  ASSERT_NE(status, std::string::npos);
  std::string changed = text;
  changed.replace(status, 10, "\"status\":\"x");
  const std::string other = TempFile("conflict_b.jsonl", changed);
  const std::string output = TempFile("keep.jsonl", "earlier content\n");
  MergedCampaign merged;
  std::string error;
  EXPECT_FALSE(MergeCampaignFiles({shard, other}, output, {}, &merged, &error));
  EXPECT_NE(error.find("its record differs from the one in " + shard), std::string::npos) << error;
  EXPECT_EQ(ReadAll(output), "earlier content\n");
  const CampaignRunner another = SmallCampaign(4);
  const std::string foreign = TempPath("foreign_campaign.jsonl");
  std::filesystem::remove(foreign);
  WriteShard(another, foreign, 0, 1, 1, Compression::kNone);
  EXPECT_FALSE(MergeCampaignFiles({shard, foreign}, output, {}, &merged, &error));
  EXPECT_NE(error.find("belongs to a different campaign"), std::string::npos) << error;
  EXPECT_EQ(ReadAll(output), "earlier content\n");
  EXPECT_EQ(std::filesystem::exists(output + "." + std::to_string(getpid()) + ".partial"), false);
}

}  // namespace
}  // namespace ftalloc::reference
