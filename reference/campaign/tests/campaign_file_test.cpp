// Campaign files read back record by record tolerate an interrupted write and refuse what ftalloc
// never writes; a shard file is resumed only by the same campaign, shard, build and compression.
#include "ftalloc/reference/campaign_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "campaign_test_files.h"

namespace ftalloc::reference {
namespace {

using Verdict = CampaignResume::Verdict;

const std::string kHeader = R"({"type":"header","campaign":{"seed":1,"cases":10,"allocators":["x","y"]}})";

std::string Record(int k, const char* allocator, const char* status = "exact", double latency = 1.0) {
  return R"({"type":"case","case":)" + std::to_string(k) + R"(,"allocator":")" + allocator + R"(","status":")" +
         status + R"(","latency_us":)" + std::to_string(latency) + "}";
}

// Reads every record of `path`; false with *error as the reader says.
bool ReadAllRecords(const std::string& path, std::vector<CampaignRecord>* records, CampaignFileReader* reader,
                    std::string* error) {
  if (!reader->Open(path, error)) return false;
  CampaignRecord record;
  while (reader->Next(&record, error)) records->push_back(record);
  return error->empty();
}

TEST(CampaignFile, DropsATruncatedLastLineAndSaysWhereTheFileIsComplete) {
  const std::string complete = kHeader + "\n" + Record(0, "x") + "\n";
  const std::string path = TempFile("truncated.jsonl", complete + R"({"type":"case","case":1,"allo)");
  CampaignFileReader reader;
  std::vector<CampaignRecord> records;
  std::string error;
  ASSERT_TRUE(ReadAllRecords(path, &records, &reader, &error)) << error;
  EXPECT_TRUE(reader.truncated_last_line());
  EXPECT_EQ(reader.committed_bytes(), complete.size());
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].line, Record(0, "x"));
  EXPECT_EQ(reader.header()["campaign"]["seed"], 1);
}

TEST(CampaignFile, RejectsACorruptMiddleLineAndAMissingHeader) {
  CampaignFileReader reader;
  std::vector<CampaignRecord> records;
  std::string error;
  EXPECT_FALSE(ReadAllRecords(TempFile("corrupt.jsonl", kHeader + "\n{oops\n{}\n"), &records, &reader, &error));
  EXPECT_NE(error.find(":2: not a JSON record"), std::string::npos) << error;
  CampaignFileReader no_header;
  EXPECT_FALSE(ReadAllRecords(TempFile("noheader.jsonl", Record(0, "x") + "\n"), &records, &no_header, &error));
  EXPECT_NE(error.find("header"), std::string::npos) << error;
}

// A repeat that differs only in the measured latency is the same record; any other difference
// is a conflict, named by line, case and allocator.
TEST(CampaignFile, DropsIdenticalRepeatsAndRefusesADifferentOne) {
  CampaignFileReader reader;
  std::vector<CampaignRecord> records;
  std::string error;
  const std::string repeat = kHeader + "\n" + Record(3, "x") + "\n" + Record(3, "x", "exact", 7.0) + "\n";
  ASSERT_TRUE(ReadAllRecords(TempFile("repeat.jsonl", repeat), &records, &reader, &error)) << error;
  EXPECT_EQ(records.size(), 1u);
  EXPECT_EQ(reader.duplicates(), 1);
  CampaignFileReader conflict;
  const std::string differs = kHeader + "\n" + Record(3, "x") + "\n" + Record(3, "x", "best-effort") + "\n";
  EXPECT_FALSE(ReadAllRecords(TempFile("conflict.jsonl", differs), &records, &conflict, &error));
  EXPECT_NE(error.find(":3: case 3, allocator x: a second record that differs"), std::string::npos) << error;
}

// Merge relies on the order ftalloc writes in; anything else is named, not silently reordered.
TEST(CampaignFile, RefusesRecordsOutOfOrderOrOutsideTheCampaign) {
  const std::pair<std::string, std::string> cases[] = {
      {Record(2, "x") + "\n" + Record(1, "y"), ":3: case 1, allocator y after case 2, allocator x: records out of"},
      {Record(1, "y") + "\n" + Record(1, "x"), ":3: case 1, allocator x after case 1, allocator y"},
      {Record(10, "x"), ":2: case 10, allocator x: not a record of the campaign"},
      {Record(0, "z"), ":2: case 0, allocator z: not a record of the campaign"},
  };
  for (const auto& [records_text, message] : cases) {
    CampaignFileReader reader;
    std::vector<CampaignRecord> records;
    std::string error;
    EXPECT_FALSE(ReadAllRecords(TempFile("order.jsonl", kHeader + "\n" + records_text + "\n"), &records, &reader,
                                &error));
    EXPECT_NE(error.find(message), std::string::npos) << error;
  }
}

TEST(CampaignShardFile, RefusesADirectoryAForeignFileAnotherShardBuildOrCompression) {
  const CampaignRunner runner = SmallCampaign(4);
  const nlohmann::json identity = CampaignIdentity(runner.vehicles(), runner.options());
  EXPECT_EQ(ResumeCampaignFile(::testing::TempDir(), identity, 0, 1, Compression::kNone).verdict,
            Verdict::kIsDirectory);
  const CampaignResume foreign =
      ResumeCampaignFile(TempFile("foreign.jsonl", "hello\nworld\n"), identity, 0, 1, Compression::kNone);
  EXPECT_EQ(foreign.verdict, Verdict::kUnreadable);
  EXPECT_NE(foreign.detail.find("not an ftalloc campaign header"), std::string::npos) << foreign.detail;
  const std::string path = TempPath("shard.jsonl");
  WriteShard(runner, path, 0, 1, 1, Compression::kNone);
  EXPECT_EQ(ResumeCampaignFile(path, identity, 1, 2, Compression::kNone).verdict, Verdict::kOtherCampaignOrShard);
  const CampaignResume compressed = ResumeCampaignFile(path, identity, 0, 1, Compression::kZstd);
  EXPECT_EQ(compressed.verdict, Verdict::kOtherCompression);
  EXPECT_EQ(compressed.detail, "none");
  std::string text = ReadAll(path);
  nlohmann::json header = nlohmann::json::parse(text.substr(0, text.find('\n')));
  header["provenance"]["git_commit"] = "0123abc";
  const std::string other = TempFile("other_build.jsonl", header.dump() + text.substr(text.find('\n')));
  const CampaignResume build = ResumeCampaignFile(other, identity, 0, 1, Compression::kNone);
  EXPECT_EQ(build.verdict, Verdict::kOtherBuild);
  EXPECT_NE(build.detail.find("commit 0123abc"), std::string::npos) << build.detail;
  EXPECT_NE(build.this_build, build.detail);
}

}  // namespace
}  // namespace ftalloc::reference
