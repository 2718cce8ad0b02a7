#include "replay.h"

#include <cstdio>
#include <fstream>
#include <iostream>

#include "ftalloc/reference/all_allocators.h"
#include "ftalloc/reference/problem_json.h"
#include "plugin_defects.h"

namespace ftalloc::proptest {

namespace {

bool ReadProblems(const std::string& file, std::vector<Problem>* problems, std::string* error) {
  std::ifstream in(file);
  const nlohmann::json value = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!in.is_open() || value.is_discarded()) {
    *error = "not readable as JSON";
    return false;
  }
  bool was_array = false;
  return reference::ParseProblems(value, problems, &was_array, error);
}

}  // namespace

int ReplayCounterexample(const std::string& file, const std::vector<std::string>& allocators) {
  std::vector<Problem> problems;
  std::string error;
  if (!ReadProblems(file, &problems, &error)) {
    std::cerr << "--replay " << file << ": " << error << "\n";
    return 2;
  }
  for (const std::string& name : allocators) {
    auto allocator = reference::AllAllocators().Create(name);
    if (allocator == nullptr) {
      std::cerr << "--replay: unknown allocator '" << name << "'\n";
      return 2;
    }
    for (const Problem& problem : problems) {
      Solution solution;
      allocator->allocate(problem, &solution);
      std::cout << reference::SolutionToJson(name, solution).dump() << "\n";
    }
  }
  std::fflush(stdout);
  if (plugins::PluginDefectCount() == 0) return 0;
  plugins::PrintPluginDefects(stderr);
  return 3;
}

}  // namespace ftalloc::proptest
