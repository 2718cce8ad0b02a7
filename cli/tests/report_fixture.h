// What the report tests share: the report_small fixture's output (cli/tests/CMakeLists.txt), a
// copy of it to doctor, and the page generator run on a directory.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

#include "cli_runner.h"

namespace ftalloc::cli_test {

inline const std::string kReport = FTALLOC_REPORT_SMALL_DIR;  // written by the report_small_run fixture

// A copy of the fixture's output to doctor.
inline std::string CopyOfReport(const std::string& name) {
  const std::string copy = TempPath(name);
  std::filesystem::remove_all(copy);
  std::filesystem::copy(kReport, copy, std::filesystem::copy_options::recursive);
  return copy;
}

inline CommandRun Generator(const std::string& directory) {
  const std::string out = TempPath("gen_stdout"), err = TempPath("gen_stderr");
  const std::string command = "/usr/bin/python3 " + std::string(FTALLOC_SOURCE_DIR) +
                              "/scripts/report/make_report.py " + directory + " >" + out + " 2>" + err;
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadAll(out), ReadAll(err)};
}

}  // namespace ftalloc::cli_test
