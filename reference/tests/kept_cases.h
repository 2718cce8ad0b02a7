// The kept counterexamples of data/regressions/ (data/README.md), for the replay tests.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "ftalloc/reference/json_reader.h"
#include "ftalloc/reference/problem_json.h"

namespace ftalloc::reference {

inline std::vector<std::string> RegressionFiles() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(FTALLOC_DATA_DIR) + "/regressions")) {
    if (entry.path().extension() == ".json") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// A kept file's JSON and its problems.
inline ::testing::AssertionResult LoadKept(const std::string& file, nlohmann::json* value,
                                           std::vector<Problem>* problems) {
  bool was_array = false;
  std::string error;
  if (LoadJsonFile(file, value, &error) && ParseProblems(*value, problems, &was_array, &error)) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << file << ": " << error;
}

// Calls visit(file, value, problems) for every kept file, in name order.
template <typename Visit>
void ForEachKeptFile(Visit visit) {
  for (const std::string& file : RegressionFiles()) {
    nlohmann::json value;
    std::vector<Problem> problems;
    ASSERT_TRUE(LoadKept(file, &value, &problems));
    visit(file, value, problems);
  }
}

}  // namespace ftalloc::reference
