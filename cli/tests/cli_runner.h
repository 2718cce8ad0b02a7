// Runs the ftalloc binary as a user does, for the command tests.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ftalloc::cli_test {

struct CommandRun {
  int exit_code = -1;
  std::string out, err;
};

// Per process: ctest runs each test in its own process, in parallel.
inline std::string TempPath(const std::string& name) {
  return std::string(::testing::TempDir()) + "/ftalloc_cli_" + std::to_string(getpid()) + "_" + name;
}

inline std::string ReadAll(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

inline void WriteAll(const std::string& path, const std::string& content) {
  std::ofstream(path, std::ios::binary) << content;
}

// `ftalloc <arguments> <input` through the shell, capturing standard output and error.
inline CommandRun RunFtalloc(const std::string& prefix, const std::string& arguments, const std::string& input) {
  const std::string out = TempPath("stdout"), err = TempPath("stderr");
  const std::string command =
      prefix + " " + std::string(FTALLOC_BINARY) + " " + arguments + " <" + input + " >" + out + " 2>" + err;
  const int status = std::system(command.c_str());
  CommandRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = ReadAll(out);
  run.err = ReadAll(err);
  return run;
}

// `ftalloc <arguments>` with no input; `prefix` goes before the binary (e.g. "timeout ...").
inline CommandRun Ftalloc(const std::string& arguments, const std::string& prefix = "") {
  return RunFtalloc(prefix, arguments, "/dev/null");
}

// `ftalloc <arguments>` with `standard_input` on its standard input.
inline CommandRun FtallocWithInput(const std::string& arguments, const std::string& standard_input) {
  const std::string in = TempPath("stdin");
  std::ofstream(in, std::ios::binary) << standard_input;
  return RunFtalloc("", arguments, in);
}

// `ftalloc <arguments>` with its standard output redirected by the shell (">/dev/full", ">&-");
// standard error is captured. `prefix` runs first in the same shell (e.g. "ulimit -f 64;").
inline CommandRun FtallocWithStdout(const std::string& arguments, const std::string& redirection,
                                    const std::string& prefix = "") {
  const std::string err = TempPath("stderr");
  const std::string command = prefix + " " + std::string(FTALLOC_BINARY) + " " + arguments + " </dev/null " +
                              redirection + " 2>" + err;
  const int status = std::system(command.c_str());
  CommandRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.err = ReadAll(err);
  return run;
}

inline std::string Vehicle(const std::string& name) {
  return std::string(FTALLOC_DATA_DIR) + "/vehicles/" + name + ".json";
}

}  // namespace ftalloc::cli_test
