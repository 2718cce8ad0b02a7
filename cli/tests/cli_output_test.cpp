// Every output is complete or absent: a failed write, to a file or to standard output, is exit 1
// with a message naming the destination, and never leaves a truncated file under its final name.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_runner.h"

namespace ftalloc::cli_test {
namespace {

namespace fs = std::filesystem;

// The shell ignores SIGXFSZ so that a write beyond `ulimit -f` (512-byte blocks in sh) fails
// with EFBIG, as on a full disk, instead of killing the process.
const std::string kFileSizeLimit = "trap '' XFSZ; ulimit -f 2;";

std::string ProblemFile() {
  const std::string path = TempPath("problem.json");
  WriteAll(path, R"({"B": [[1, 0], [0, 1]], "tau": [0.5, 0.5], "lower": [-1, -1], "upper": [1, 1]})");
  return path;
}

// Leftovers of the temporary files beside `directory`'s outputs.
int PartialFiles(const std::string& directory) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(directory)) count += entry.path().extension() == ".partial";
  return count;
}

TEST(CliOutput, FullStandardOutputExitsOneNamingIt) {
  for (const std::string& arguments :
       {std::string("list"), "solve -a active-set-wls " + ProblemFile(),
        "margins --demands 2 --vehicle " + Vehicle("paper_auv")}) {
    const CommandRun run = FtallocWithStdout(arguments, ">/dev/full");
    EXPECT_EQ(run.exit_code, 1) << arguments << ": " << run.err;
    EXPECT_NE(run.err.find("standard output"), std::string::npos) << arguments << ": " << run.err;
  }
}

TEST(CliOutput, ClosedStandardOutputExitsOneNamingIt) {
  for (const std::string& arguments : {std::string("list"), "solve -a active-set-wls " + ProblemFile()}) {
    const CommandRun run = FtallocWithStdout(arguments, ">&-");
    EXPECT_EQ(run.exit_code, 1) << arguments << ": " << run.err;
    EXPECT_NE(run.err.find("standard output"), std::string::npos) << arguments << ": " << run.err;
  }
}

TEST(CliOutput, FailedJsonWriteLeavesTheOldFileWholeAndNamesIt) {
  const std::string directory = TempPath("compare_out");
  fs::create_directories(directory);
  const std::string json = directory + "/compare.json";
  WriteAll(json, "old");
  const CommandRun run =
      FtallocWithStdout("compare --demands 2 --allocators active-set-wls --vehicle " + Vehicle("paper_auv") +
                            " --json " + json,
                        ">/dev/null", kFileSizeLimit);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("--json: cannot write " + json), std::string::npos) << run.err;
  EXPECT_EQ(ReadAll(json), "old");
  EXPECT_EQ(PartialFiles(directory), 0);
  fs::remove_all(directory);
}

TEST(CliOutput, FailedSimulationWriteLeavesNoFileUnderItsName) {
  const std::string directory = TempPath("simulate_out");
  fs::remove_all(directory);
  const std::string scenario = std::string(FTALLOC_SOURCE_DIR) + "/cli/tests/data/report_thruster_abrupt.json";
  const CommandRun run = FtallocWithStdout("simulate --quiet --out " + directory + " " + scenario, ">/dev/null",
                                           kFileSizeLimit);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("cannot write " + directory), std::string::npos) << run.err;
  int csv_files = 0;
  for (const auto& entry : fs::directory_iterator(directory)) csv_files += entry.path().extension() == ".csv";
  EXPECT_EQ(csv_files, 0);
  EXPECT_EQ(PartialFiles(directory), 0);
  fs::remove_all(directory);
}

TEST(CliOutput, DirectoryAsOutputFileIsNamed) {
  const std::string directory = TempPath("a_directory");
  fs::create_directories(directory);
  const CommandRun run =
      Ftalloc("margins --demands 2 --vehicle " + Vehicle("paper_auv") + " --json " + directory);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find(directory + ": is a directory"), std::string::npos) << run.err;
  fs::remove_all(directory);
}

}  // namespace
}  // namespace ftalloc::cli_test
