// Replays every kept counterexample in data/regressions/ against every registered allocator.
#include <gtest/gtest.h>

#include <filesystem>

#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/all_allocators.h"
#include "ftalloc/reference/json_reader.h"
#include "ftalloc/reference/problem_json.h"

namespace ftalloc::reference {
namespace {

std::vector<std::string> RegressionFiles() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(FTALLOC_DATA_DIR) + "/regressions")) {
    if (entry.path().extension() == ".json") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(RegressionReplay, EveryKeptCaseIsUsableFiniteAndWithinBoundsForEveryAllocator) {
  const std::vector<std::string> files = RegressionFiles();
  ASSERT_FALSE(files.empty());
  for (const std::string& file : files) {
    nlohmann::json value;
    std::vector<Problem> problems;
    bool was_array = false;
    std::string error;
    ASSERT_TRUE(LoadJsonFile(file, &value, &error) && ParseProblems(value, &problems, &was_array, &error))
        << error;
    for (const RegisteredAllocator& entry : AllAllocators().entries()) {
      auto allocator = entry.create();
      for (const Problem& p : problems) {
        EffectiveProblemBuilder faulted;
        faulted.Build(p);
        Solution s;
        allocator->allocate(p, &s);
        const std::string what = file + " / " + entry.name + ": " + std::string(s.message());
        ASSERT_TRUE(s.IsUsable()) << what;
        ASSERT_TRUE(s.u.allFinite()) << what;
        for (int j = 0; j < p.actuators(); ++j) {
          if (!faulted.effective().free[j]) continue;
          EXPECT_GE(s.u[j], faulted.effective().lower[j]) << what;
          EXPECT_LE(s.u[j], faulted.effective().upper[j]) << what;
        }
      }
    }
  }
}

}  // namespace
}  // namespace ftalloc::reference
