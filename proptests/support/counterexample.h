// Kept counterexamples: a property declared with FTALLOC_PROPERTY registers the problems of the
// running case with Keep(); when the case fails, they are written as a regression file
//   $FTALLOC_REGRESSION_DIR/<Suite>.<Property>.json   (default: <build>/proptests/counterexamples)
// in the problem format of reference/problem_json.h, with the seed, the rapidcheck parameters
// and the failure in `notes`. rapidcheck accepts every failing shrink it tries, so the last
// failing run — the file left behind — is the shrunk counterexample it reports.
// scripts/keep-counterexample.sh moves one into data/regressions/, where
// reference/tests/regression_replay_test replays it against every allocator.
#pragma once

#include <rapidcheck.h>
#include <rapidcheck/detail/Configuration.h>
#include <rapidcheck/detail/Results.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "ftalloc/problem.h"
#include "ftalloc/reference/problem_json.h"

namespace ftalloc::proptest {

namespace internal {
inline std::vector<Problem>& KeptProblems() {
  static thread_local std::vector<Problem> problems;
  return problems;
}
}  // namespace internal

// The problem(s) the running case is about; a sequence keeps every step.
inline void Keep(const Problem& problem) { internal::KeptProblems().push_back(problem); }

inline std::string CounterexampleDirectory() {
  const char* directory = std::getenv("FTALLOC_REGRESSION_DIR");
  return directory != nullptr && *directory != '\0' ? directory : FTALLOC_COUNTEREXAMPLE_DIR;
}

// Writes the kept problems; returns the file name ("" when nothing was kept or writing failed).
inline std::string WriteCounterexample(const std::string& property, const std::string& failure) {
  const std::vector<Problem>& problems = internal::KeptProblems();
  if (problems.empty()) return "";
  const auto& config = rc::detail::configuration();
  const std::string seed = std::to_string(config.testParams.seed);
  const char* rc_params = std::getenv("RC_PARAMS");
  nlohmann::json cases = nlohmann::json::array();
  for (std::size_t k = 0; k < problems.size(); ++k) {
    nlohmann::json j = reference::ProblemToJson(problems[k]);
    j["name"] = property + (problems.size() > 1 ? " step " + std::to_string(k) : "");
    j["seed"] = seed;
    j["source"] = "proptests " + property + ", RC_PARAMS=\"" + std::string(rc_params ? rc_params : "") +
                  "\" (seed " + seed + "), shrunk";
    j["notes"] = "fails: " + failure;
    cases.push_back(std::move(j));
  }
  std::error_code ignored;
  const std::filesystem::path directory = CounterexampleDirectory();
  std::filesystem::create_directories(directory, ignored);
  const std::filesystem::path file = directory / (property + ".json");
  std::ofstream out(file);
  out << (cases.size() == 1 ? cases[0] : cases).dump(1) << "\n";
  return out ? file.string() : "";
}

// Runs one case of `body`, keeping its problems if it fails (not if it is discarded by RC_PRE).
template <typename Body>
void RunKeepingCounterexample(const std::string& property, Body body) {
  internal::KeptProblems().clear();
  std::string file;
  try {
    body();
  } catch (const rc::detail::CaseResult& result) {
    if (result.type == rc::detail::CaseResult::Type::Failure) file = WriteCounterexample(property, result.description);
    if (!file.empty()) RC_LOG() << "counterexample written to " << file << "\n";
    throw;
  } catch (const std::exception& e) {
    file = WriteCounterexample(property, std::string("exception: ") + e.what());
    if (!file.empty()) RC_LOG() << "counterexample written to " << file << "\n";
    throw;
  }
  internal::KeptProblems().clear();
}

}  // namespace ftalloc::proptest

// RC_GTEST_PROP(Suite, Name, ()) whose failing cases are kept (see above). The body follows
// the macro in braces, as for RC_GTEST_PROP.
#define FTALLOC_PROPERTY(Suite, Name)                                                       \
  static void Suite##_##Name##_Body();                                                      \
  RC_GTEST_PROP(Suite, Name, ()) {                                                          \
    ::ftalloc::proptest::RunKeepingCounterexample(#Suite "." #Name, &Suite##_##Name##_Body); \
  }                                                                                         \
  static void Suite##_##Name##_Body()
