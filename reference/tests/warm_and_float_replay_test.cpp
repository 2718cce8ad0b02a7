// Replays every kept counterexample in data/regressions/ as a control-loop sequence through
// every warm allocator, each answer against a fresh instance of the same allocator, and
// through every exact float32 allocator against its double twin (on the cases float
// resolves): the agreement of answer_agreement.h, the one the WarmStart and FloatTwins
// properties ask on generated trajectories. Allocators a file names in open_defect (not even
// usable there) are reported, not compared; open_exactness_defect (usable, not yet exact) does
// not excuse a warm answer from agreeing with a cold one.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <sstream>
#include <string_view>

#include "answer_agreement.h"
#include "ftalloc/reference/all_allocators.h"
#include "kept_cases.h"

namespace ftalloc::reference {
namespace {

std::vector<std::string> OpenAllocatorsOf(const nlohmann::json& value) {
  std::vector<std::string> open;
  for (const nlohmann::json& kept : value.is_array() ? value : nlohmann::json::array({value})) {
    if (!kept.contains("open_defect")) continue;
    for (const auto& name : kept["open_defect"].value("allocators", nlohmann::json::array())) open.push_back(name);
  }
  return open;
}

// The registered "<name>" of a "<name>-f32" allocator, or nullptr.
const RegisteredAllocator* DoubleTwinOf(std::string_view name) {
  constexpr std::string_view kSuffix = "-f32";
  if (name.size() <= kSuffix.size() || name.substr(name.size() - kSuffix.size()) != kSuffix) return nullptr;
  return AllAllocators().Find(std::string(name.substr(0, name.size() - kSuffix.size())));
}

// `allocator` through the file's problems in order, each answer against a fresh instance of
// `reference`; float answers only where float resolves the problem.
void ExpectSequenceAgrees(const std::string& file, const std::vector<Problem>& problems, const RegisteredAllocator& entry,
                          const RegisteredAllocator& reference, bool float_against_double) {
  auto allocator = entry.create();
  for (std::size_t k = 0; k < problems.size(); ++k) {
    Solution a, b;
    allocator->allocate(problems[k], &a);
    reference.create()->allocate(problems[k], &b);
    if (float_against_double) {
      EffectiveProblemBuilder builder;
      builder.Build(problems[k]);
      if (!FloatResolvable(builder.effective())) continue;
    }
    std::ostringstream log;
    const std::string disagreement = Disagreement(problems[k], entry.traits.solves, {entry.name.c_str(), entry.traits, a},
                                                  {reference.name.c_str(), reference.traits, b}, log);
    EXPECT_EQ(disagreement, "") << file << " #" << k << ": " << entry.name << " against " << reference.name << "\n"
                                << log.str();
  }
}

TEST(WarmAndFloatReplay, EveryWarmAllocatorAnswersEveryKeptSequenceAsAFreshInstance) {
  ForEachKeptFile([](const std::string& file, const nlohmann::json& value, const std::vector<Problem>& problems) {
    const std::vector<std::string> open = OpenAllocatorsOf(value);
    for (const RegisteredAllocator& entry : AllAllocators().entries()) {
      if (!entry.traits.warm_start) continue;
      if (std::find(open.begin(), open.end(), entry.name) != open.end()) {
        std::cout << "open defect, not compared: " << file << " / " << entry.name << "\n";
        continue;
      }
      ExpectSequenceAgrees(file, problems, entry, entry, false);
    }
  });
}

TEST(WarmAndFloatReplay, EveryExactFloatAllocatorAnswersEveryKeptCaseAsItsDoubleTwin) {
  ForEachKeptFile([](const std::string& file, const nlohmann::json& value, const std::vector<Problem>& problems) {
    const std::vector<std::string> open = OpenAllocatorsOf(value);
    for (const RegisteredAllocator& entry : AllAllocators().entries()) {
      const RegisteredAllocator* twin = DoubleTwinOf(entry.name);
      if (twin == nullptr || entry.traits.solves == ProblemClass::kHeuristic) continue;
      const bool open_either = std::find(open.begin(), open.end(), entry.name) != open.end() ||
                               std::find(open.begin(), open.end(), twin->name) != open.end();
      if (open_either) {
        std::cout << "open defect, not compared: " << file << " / " << entry.name << "\n";
        continue;
      }
      ExpectSequenceAgrees(file, problems, entry, *twin, true);
    }
  });
}

}  // namespace
}  // namespace ftalloc::reference
