// Every hostile input, to every command that reads files: an answer or an error, never a crash.
// The inputs are cli/tests/data/hostile (kept copies) and, when it is there, ../shared/repro.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "cli_runner.h"

namespace ftalloc::cli_test {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> HostileFiles() {
  std::vector<std::string> files;
  for (const fs::path& directory : {fs::path(FTALLOC_SOURCE_DIR) / "cli/tests/data/hostile",
                                    fs::path(FTALLOC_SOURCE_DIR) / "../shared/repro"}) {
    std::error_code absent;
    for (const auto& entry : fs::directory_iterator(directory, absent)) {
      if (entry.path().extension() == ".json") files.push_back(entry.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// One of each allocator family, float and warm ones included.
const char* const kAllocators[] = {"pseudo-inverse", "weighted-pseudo-inverse", "redistributed-pseudo-inverse",
                                   "pseudo-inverse-qp", "active-set-wls", "active-set-wls-f32",
                                   "warm-active-set-wls-f32", "warm-active-set-min-norm-f32", "active-set-sls",
                                   "ceres-wls"};

std::vector<std::string> CommandsFor(const std::string& file, const std::string& out) {
  std::vector<std::string> commands;
  for (const char* allocator : kAllocators) commands.push_back(std::string("solve -a ") + allocator + " " + file);
  commands.push_back("simulate --quiet --out " + out + " " + file);
  commands.push_back("margins --demands 2 --vehicle " + file);
  commands.push_back("recommend --demands 2 --latency-budget-us 1e9 --vehicle " + file);
  commands.push_back("compare --demands 2 --allocators active-set-wls --vehicle " + file);
  commands.push_back("campaign merge " + out + ".jsonl " + file);
  return commands;
}

class CliHostileInput : public ::testing::TestWithParam<std::string> {};

TEST_P(CliHostileInput, EveryCommandAnswersOrRefusesWithAMessageNeverASignal) {
  const std::string out = TempPath("hostile_out");
  for (const std::string& command : CommandsFor(GetParam(), out)) {
    const CommandRun run = Ftalloc(command, "timeout 120");
    EXPECT_TRUE(run.exit_code == 0 || run.exit_code == 1 || run.exit_code == 2)
        << command << ": exit " << run.exit_code << "\n" << run.err;
    EXPECT_FALSE((run.exit_code == 0 ? run.out : run.err).empty()) << command << ": no message";
  }
  fs::remove_all(out);
}

// One test per file, so ctest runs them in parallel and names the file that fails.
INSTANTIATE_TEST_SUITE_P(Files, CliHostileInput, ::testing::ValuesIn(HostileFiles()), [](const auto& info) {
  std::string name = fs::path(info.param).parent_path().filename().string() + "_" + fs::path(info.param).stem().string();
  for (char& c : name) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name;
});

TEST(CliHostileInputs, AreAllThere) { EXPECT_GE(HostileFiles().size(), 27u); }

TEST(CliHostileInputs, ADirectoryGivenAsAFileSaysItIsADirectory) {
  const std::string directory = std::string(FTALLOC_SOURCE_DIR) + "/cli/tests/data/hostile";
  const CommandRun run = Ftalloc("solve -a active-set-wls " + directory);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(directory + ": is a directory"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace ftalloc::cli_test
