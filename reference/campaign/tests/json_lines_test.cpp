// JSON Lines files read back line by line, plain or as zstd frames: every line written and
// committed comes back, a file cut anywhere yields only whole lines of whole frames and says
// where it may be cut to, and write errors are never silent.
#include "ftalloc/reference/json_lines.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <vector>

namespace ftalloc::reference {
namespace {

std::string TempPath(const std::string& name) {
  return std::string(::testing::TempDir()) + "/ftalloc_json_lines_" + std::to_string(getpid()) + "_" + name;
}

std::string ReadAll(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

void WriteAll(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

std::string RandomText(std::size_t size, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_int_distribution<int> letter('a', 'z');
  std::string text(size, ' ');
  for (char& c : text) c = static_cast<char>(letter(random));
  return text;
}

// Record-like lines of varied length, some empty.
std::vector<std::string> SampleLines(int count, unsigned seed = 1) {
  std::vector<std::string> lines;
  for (int i = 0; i < count; ++i) {
    if (i % 17 == 5) {
      lines.emplace_back();
      continue;
    }
    lines.push_back(R"({"case":)" + std::to_string(i) + R"(,"note":")" + RandomText(i % 23 * 7, seed + i) + "\"}");
  }
  return lines;
}

std::string Joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  return text;
}

// Writes `lines`, committing after every `commit_every` of them; returns the file size after
// each commit (the frame ends when compressed).
std::vector<std::uint64_t> WriteLines(const std::string& path, Compression compression,
                                      const std::vector<std::string>& lines, int commit_every, bool truncate = true) {
  JsonLinesWriter writer;
  std::string error;
  EXPECT_TRUE(writer.Open(path, compression, truncate, &error)) << error;
  std::vector<std::uint64_t> commits;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_TRUE(writer.Write(lines[i]));
    if ((i + 1) % commit_every == 0 || i + 1 == lines.size()) {
      EXPECT_TRUE(writer.Commit());
      commits.push_back(std::filesystem::file_size(path));
    }
  }
  EXPECT_TRUE(writer.Close(&error)) << error;
  return commits;
}

struct ReadBack {
  std::vector<std::string> lines;
  bool truncated = false;
  std::string error;
  std::uint64_t committed = 0;
  Compression compression = Compression::kNone;
};

ReadBack ReadLines(const std::string& path) {
  JsonLinesReader reader;
  ReadBack back;
  EXPECT_TRUE(reader.Open(path, &back.error)) << back.error;
  std::string line;
  while (reader.Next(&line)) {
    back.lines.push_back(line);
    EXPECT_EQ(reader.line_number(), static_cast<std::int64_t>(back.lines.size()));
  }
  back.truncated = reader.truncated();
  back.error = reader.error();
  back.committed = reader.committed_bytes();
  back.compression = reader.compression();
  return back;
}

class JsonLinesBothCompressions : public ::testing::TestWithParam<Compression> {
 protected:
  void SetUp() override {
    if (GetParam() == Compression::kZstd && !ZstdAvailable()) GTEST_SKIP() << "this build has no libzstd";
  }
};

INSTANTIATE_TEST_SUITE_P(Compressions, JsonLinesBothCompressions,
                         ::testing::Values(Compression::kNone, Compression::kZstd),
                         [](const auto& info) { return std::string(CompressionName(info.param)); });

TEST_P(JsonLinesBothCompressions, RoundTripsManyLinesAndLinesLongerThanTheBuffers) {
  std::vector<std::string> lines = SampleLines(5000);
  lines.insert(lines.begin() + 1234, RandomText(1 << 20, 7));  // 1 MiB, eight buffers long
  lines.push_back(RandomText(300 * 1024, 8));
  const std::string path = TempPath(std::string("round_trip_") + CompressionName(GetParam()));
  WriteLines(path, GetParam(), lines, 1000);
  const ReadBack back = ReadLines(path);
  EXPECT_EQ(back.error, "");
  EXPECT_FALSE(back.truncated);
  EXPECT_EQ(back.compression, GetParam());
  EXPECT_EQ(back.committed, std::filesystem::file_size(path));
  ASSERT_EQ(back.lines.size(), lines.size());
  EXPECT_TRUE(back.lines == lines);
  if (GetParam() == Compression::kNone) {
    EXPECT_EQ(ReadAll(path), Joined(lines));
  }
}

TEST_P(JsonLinesBothCompressions, OpenAppendsAndTruncateEmptiesTheFile) {
  const std::string path = TempPath(std::string("append_") + CompressionName(GetParam()));
  const std::vector<std::string> first = SampleLines(40, 1), second = SampleLines(30, 2);
  WriteLines(path, GetParam(), first, 7);
  WriteLines(path, GetParam(), second, 5, /*truncate=*/false);
  std::vector<std::string> both = first;
  both.insert(both.end(), second.begin(), second.end());
  ReadBack back = ReadLines(path);
  EXPECT_TRUE(back.lines == both);
  EXPECT_FALSE(back.truncated);
  EXPECT_EQ(back.committed, std::filesystem::file_size(path));

  WriteLines(path, GetParam(), second, 5, /*truncate=*/true);
  back = ReadLines(path);
  EXPECT_TRUE(back.lines == second);
}

TEST_P(JsonLinesBothCompressions, WritingToAFullDeviceFailsAndCloseSaysWhy) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  JsonLinesWriter writer;
  std::string error;
  ASSERT_TRUE(writer.Open("/dev/full", GetParam(), false, &error)) << error;
  EXPECT_TRUE(writer.ok());
  const bool wrote = writer.Write(RandomText(400 * 1024, 3));  // more than every buffer
  const bool committed = writer.Commit();
  EXPECT_FALSE(wrote && committed);
  if (GetParam() == Compression::kNone) {
    EXPECT_FALSE(wrote);
  }
  EXPECT_FALSE(writer.ok());
  EXPECT_FALSE(writer.Write("{}"));
  EXPECT_FALSE(writer.Close(&error));
  EXPECT_EQ(error, "writing /dev/full failed: No space left on device");
}

TEST_P(JsonLinesBothCompressions, ACommitOfASmallLineToAFullDeviceFails) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  JsonLinesWriter writer;
  std::string error;
  ASSERT_TRUE(writer.Open("/dev/full", GetParam(), false, &error)) << error;
  EXPECT_TRUE(writer.Write(R"({"case":1})"));  // buffered
  EXPECT_FALSE(writer.Commit());
  EXPECT_FALSE(writer.Close(&error));
  EXPECT_EQ(error, "writing /dev/full failed: No space left on device");
}

TEST(JsonLines, ParseCompressionAndCompressionNameRoundTrip) {
  for (Compression compression : {Compression::kNone, Compression::kZstd}) {
    EXPECT_EQ(ParseCompression(CompressionName(compression)), compression);
  }
  EXPECT_STREQ(CompressionName(Compression::kZstd), "zstd");
  EXPECT_STREQ(CompressionName(Compression::kNone), "none");
  EXPECT_EQ(ParseCompression("gzip"), std::nullopt);
  EXPECT_EQ(ParseCompression("ZSTD"), std::nullopt);
  EXPECT_EQ(ParseCompression(""), std::nullopt);
}

TEST(JsonLines, ZstdWorksExactlyWhenTheBuildHasLibzstdAndSaysSoOtherwise) {
  const std::string written = TempPath("zstd_or_not"), magic = TempPath("zstd_magic");
  WriteAll(magic, std::string("\x28\xB5\x2F\xFD", 4) + "rest of a frame");
  JsonLinesWriter writer;
  JsonLinesReader reader;
  std::string write_error, read_error;
  const bool writes = writer.Open(written, Compression::kZstd, true, &write_error);
  const bool reads = reader.Open(magic, &read_error);
  EXPECT_EQ(writes, ZstdAvailable());
  EXPECT_EQ(reads, ZstdAvailable());
  EXPECT_EQ(reader.compression(), Compression::kZstd);
  if (!ZstdAvailable()) {
    EXPECT_EQ(write_error, "cannot write " + written + ": zstd compression, and this build has no libzstd");
    EXPECT_EQ(read_error, magic + ": compressed with zstd, and this build has no libzstd");
  }
}

TEST(JsonLines, CommittingEveryFewLinesWritesManyFramesAllReadBack) {
  if (!ZstdAvailable()) GTEST_SKIP() << "this build has no libzstd";
  const std::string path = TempPath("many_frames");
  const std::vector<std::string> lines = SampleLines(1000);
  const std::vector<std::uint64_t> commits = WriteLines(path, Compression::kZstd, lines, 3);
  const std::string bytes = ReadAll(path);
  int frames = 0;
  for (std::size_t at = bytes.find("\x28\xB5\x2F\xFD"); at != std::string::npos; at = bytes.find("\x28\xB5\x2F\xFD", at + 1)) {
    ++frames;
  }
  EXPECT_GE(frames, 334);
  EXPECT_EQ(commits.size(), 334u);
  const ReadBack back = ReadLines(path);
  EXPECT_EQ(back.compression, Compression::kZstd);
  EXPECT_TRUE(back.lines == lines);
  EXPECT_FALSE(back.truncated);
  EXPECT_EQ(back.committed, bytes.size());
}

TEST(JsonLines, DetectsCompressionByContentNotByName) {
  if (!ZstdAvailable()) GTEST_SKIP() << "this build has no libzstd";
  const std::vector<std::string> lines = SampleLines(20);
  const std::string compressed = TempPath("looks_plain.jsonl"), plain = TempPath("looks_compressed.jsonl.zst");
  WriteLines(compressed, Compression::kZstd, lines, 4);
  WriteLines(plain, Compression::kNone, lines, 4);
  EXPECT_EQ(ReadLines(compressed).compression, Compression::kZstd);
  EXPECT_TRUE(ReadLines(compressed).lines == lines);
  EXPECT_EQ(ReadLines(plain).compression, Compression::kNone);
  EXPECT_TRUE(ReadLines(plain).lines == lines);
}

// Cut at `cut` bytes, the file must give the lines of the commits that end by then, say whether
// it was cut between commits, and cut again to committed_bytes it must read the same, untruncated.
void ExpectCutFileGivesWholeCommits(const std::string& bytes, const std::vector<std::string>& lines,
                                    const std::vector<std::uint64_t>& commit_ends, int lines_per_commit,
                                    std::size_t cut) {
  SCOPED_TRACE("cut at " + std::to_string(cut) + " of " + std::to_string(bytes.size()));
  const std::string path = TempPath("cut");
  WriteAll(path, bytes.substr(0, cut));
  std::size_t commits = 0;
  std::uint64_t last_commit = 0;
  while (commits < commit_ends.size() && commit_ends[commits] <= cut) last_commit = commit_ends[commits++];
  const std::size_t whole_lines = std::min(lines.size(), commits * lines_per_commit);
  const ReadBack back = ReadLines(path);
  EXPECT_EQ(back.error, "");
  ASSERT_EQ(back.lines.size(), whole_lines);
  EXPECT_TRUE(std::equal(back.lines.begin(), back.lines.end(), lines.begin()));
  EXPECT_EQ(back.truncated, cut != last_commit);
  EXPECT_EQ(back.committed, last_commit);
  ASSERT_LE(back.committed, cut);

  WriteAll(path, bytes.substr(0, back.committed));
  const ReadBack again = ReadLines(path);
  EXPECT_TRUE(again.lines == back.lines);
  EXPECT_FALSE(again.truncated);
  EXPECT_EQ(again.committed, back.committed);
}

TEST(JsonLines, AZstdFileCutAtEveryByteGivesOnlyTheLinesOfWholeFrames) {
  if (!ZstdAvailable()) GTEST_SKIP() << "this build has no libzstd";
  std::vector<std::string> lines = SampleLines(14);
  lines[7] = RandomText(500, 9);  // a frame of several hundred bytes
  const std::string path = TempPath("frames_to_cut");
  const std::vector<std::uint64_t> frame_ends = WriteLines(path, Compression::kZstd, lines, 3);
  ASSERT_EQ(frame_ends.size(), 5u);
  const std::string bytes = ReadAll(path);
  for (std::size_t cut = 0; cut <= bytes.size(); ++cut) {
    ExpectCutFileGivesWholeCommits(bytes, lines, frame_ends, 3, cut);
    if (HasFatalFailure()) return;
  }
}

TEST(JsonLines, APlainFileCutAtEveryByteGivesOnlyWholeLines) {
  const std::vector<std::string> lines = SampleLines(30);
  const std::string path = TempPath("lines_to_cut");
  const std::vector<std::uint64_t> line_ends = WriteLines(path, Compression::kNone, lines, 1);
  const std::string bytes = ReadAll(path);
  ASSERT_EQ(bytes, Joined(lines));
  for (std::size_t cut = 0; cut <= bytes.size(); ++cut) {
    ExpectCutFileGivesWholeCommits(bytes, lines, line_ends, 1, cut);
    if (HasFatalFailure()) return;
  }
}

TEST(JsonLines, AnEmptyFileHasNoLinesAndIsNotTruncated) {
  const std::string path = TempPath("empty");
  WriteAll(path, "");
  const ReadBack back = ReadLines(path);
  EXPECT_TRUE(back.lines.empty());
  EXPECT_FALSE(back.truncated);
  EXPECT_EQ(back.error, "");
  EXPECT_EQ(back.committed, 0u);
}

TEST(JsonLines, ACorruptFrameInTheMiddleIsAnErrorNamingTheFile) {
  if (!ZstdAvailable()) GTEST_SKIP() << "this build has no libzstd";
  const std::vector<std::string> lines = SampleLines(150);
  const std::string path = TempPath("corrupt");
  const std::vector<std::uint64_t> frame_ends = WriteLines(path, Compression::kZstd, lines, 50);
  ASSERT_EQ(frame_ends.size(), 3u);
  const std::string bytes = ReadAll(path);
  const std::vector<std::string> first_frame(lines.begin(), lines.begin() + 50);

  std::string flipped = bytes;
  flipped[(frame_ends[0] + frame_ends[1]) / 2] ^= 0x5A;
  WriteAll(path, flipped);
  ReadBack back = ReadLines(path);
  EXPECT_TRUE(back.lines == first_frame);  // nothing of the damaged frame
  EXPECT_FALSE(back.truncated);
  EXPECT_EQ(back.error.rfind(path + ": zstd: ", 0), 0u) << back.error;
  EXPECT_EQ(back.committed, frame_ends[0]);

  WriteAll(path, bytes.substr(0, frame_ends[0]) + "garbage\n" + bytes.substr(frame_ends[0]));
  back = ReadLines(path);
  EXPECT_TRUE(back.lines == first_frame);
  EXPECT_EQ(back.error.rfind(path + ": zstd: ", 0), 0u) << back.error;
}

TEST(JsonLines, OpeningAMissingFileIsAnErrorNamingIt) {
  const std::string missing = TempPath("no_such_file");
  JsonLinesReader reader;
  std::string error;
  EXPECT_FALSE(reader.Open(missing, &error));
  EXPECT_EQ(error, missing + ": cannot open");
  std::string line;
  EXPECT_FALSE(reader.Next(&line));

  JsonLinesWriter writer;
  const std::string unwritable = TempPath("no_such_dir") + "/out.jsonl";
  EXPECT_FALSE(writer.Open(unwritable, Compression::kNone, false, &error));
  EXPECT_EQ(error, "cannot write " + unwritable + ": No such file or directory");
  EXPECT_FALSE(writer.ok());
  EXPECT_FALSE(writer.Write("{}"));

  EXPECT_FALSE(AppendFileBytes(missing, TempPath("append_target"), &error));
  EXPECT_EQ(error, "cannot read " + missing + ": No such file or directory");
  EXPECT_FALSE(AppendFileBytes(TempPath("append_target"), unwritable, &error));
}

TEST(JsonLines, CommitEndsAFrameOnlyWhenALineWasWritten) {
  if (!ZstdAvailable()) GTEST_SKIP() << "this build has no libzstd";
  const std::string path = TempPath("empty_frames");
  JsonLinesWriter writer;
  std::string error;
  ASSERT_TRUE(writer.Open(path, Compression::kZstd, true, &error)) << error;
  EXPECT_TRUE(writer.Commit());
  EXPECT_EQ(std::filesystem::file_size(path), 0u);
  EXPECT_TRUE(writer.Write(R"({"a":1})"));
  EXPECT_EQ(writer.uncommitted_bytes(), 8u);
  EXPECT_TRUE(writer.Write(""));
  EXPECT_EQ(writer.uncommitted_bytes(), 9u);
  EXPECT_TRUE(writer.Commit());
  EXPECT_EQ(writer.uncommitted_bytes(), 0u);
  const std::uint64_t one_frame = std::filesystem::file_size(path);
  EXPECT_GT(one_frame, 0u);
  EXPECT_TRUE(writer.Commit());
  EXPECT_TRUE(writer.Close(&error)) << error;
  EXPECT_EQ(std::filesystem::file_size(path), one_frame);
  const std::vector<std::string> expected = {R"({"a":1})", ""};
  EXPECT_TRUE(ReadLines(path).lines == expected);
}

TEST(JsonLines, AppendFileBytesKeepsFramesAsFrames) {
  if (!ZstdAvailable()) GTEST_SKIP() << "this build has no libzstd";
  const std::vector<std::string> first = SampleLines(25, 4), second = SampleLines(300, 5);
  const std::string a = TempPath("append_a"), b = TempPath("append_b");
  WriteLines(a, Compression::kZstd, first, 10);
  WriteLines(b, Compression::kZstd, second, 1000);
  const std::string a_bytes = ReadAll(a), b_bytes = ReadAll(b);
  std::string error;
  ASSERT_TRUE(AppendFileBytes(b, a, &error)) << error;
  EXPECT_EQ(ReadAll(a), a_bytes + b_bytes);
  std::vector<std::string> both = first;
  both.insert(both.end(), second.begin(), second.end());
  const ReadBack back = ReadLines(a);
  EXPECT_TRUE(back.lines == both);
  EXPECT_EQ(back.committed, a_bytes.size() + b_bytes.size());
}

bool HaveZstdCli() { return ZstdAvailable() && std::filesystem::exists("/usr/bin/zstd"); }

TEST(JsonLines, TheZstdCommandDecodesAWrittenFileToTheSameText) {
  if (!HaveZstdCli()) GTEST_SKIP() << "no /usr/bin/zstd";
  std::vector<std::string> lines = SampleLines(2000);
  lines.push_back(RandomText(200 * 1024, 6));
  const std::string path = TempPath("for_cli.jsonl.zst"), decoded = TempPath("from_cli.jsonl");
  WriteLines(path, Compression::kZstd, lines, 100);
  ASSERT_EQ(std::system(("/usr/bin/zstd -q -d -c '" + path + "' > '" + decoded + "'").c_str()), 0);
  EXPECT_EQ(ReadAll(decoded), Joined(lines));
}

TEST(JsonLines, AFrameEndingInsideALineCommitsOnceThatLineEnds) {
  if (!HaveZstdCli()) GTEST_SKIP() << "no /usr/bin/zstd";
  const std::string first = TempPath("mid_line_1.zst"), second = TempPath("mid_line_2.zst");
  ASSERT_EQ(std::system(("printf 'x\\nab' | /usr/bin/zstd -q -c > '" + first + "'").c_str()), 0);
  ASSERT_EQ(std::system(("printf 'c\\ny\\n' | /usr/bin/zstd -q -c > '" + second + "'").c_str()), 0);
  ReadBack back = ReadLines(first);
  EXPECT_TRUE(back.lines == std::vector<std::string>{"x"});
  EXPECT_TRUE(back.truncated);
  EXPECT_EQ(back.committed, 0u);  // the frame's end is inside "ab…"

  std::string error;
  ASSERT_TRUE(AppendFileBytes(second, first, &error)) << error;
  back = ReadLines(first);
  EXPECT_TRUE(back.lines == (std::vector<std::string>{"x", "abc", "y"}));
  EXPECT_FALSE(back.truncated);
  EXPECT_EQ(back.committed, std::filesystem::file_size(first));
}

TEST(JsonLines, AFrameLargerThanTheHoldLimitReleasesItsLinesWhenCut) {
  if (!ZstdAvailable()) GTEST_SKIP() << "this build has no libzstd";
  // One 10 MB frame (more than the reader holds back) cut near its end: whole lines, never a partial one.
  std::vector<std::string> lines;
  for (int i = 0; i < 100000; ++i) lines.push_back(R"({"case":)" + std::to_string(i) + R"(,"pad":")" + std::string(80, 'p') + "\"}");
  const std::string path = TempPath("huge_frame");
  WriteLines(path, Compression::kZstd, lines, 1 << 30);
  const std::string bytes = ReadAll(path);
  WriteAll(path, bytes.substr(0, bytes.size() / 20 * 19));
  const ReadBack back = ReadLines(path);
  EXPECT_TRUE(back.truncated);
  EXPECT_EQ(back.error, "");
  EXPECT_EQ(back.committed, 0u);
  ASSERT_GT(back.lines.size(), 0u);
  ASSERT_LT(back.lines.size(), lines.size());
  EXPECT_TRUE(std::equal(back.lines.begin(), back.lines.end(), lines.begin()));
}

}  // namespace
}  // namespace ftalloc::reference
