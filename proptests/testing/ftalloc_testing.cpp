// ftalloc_testing_main (ftalloc/testing.h): the property suites of libftalloc_testing, run on
// the allocators the test program registers.
#include "ftalloc/testing.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "ftalloc/reference/all_allocators.h"
#include "plugin_host.h"
#include "replay.h"
#include "suite_runner.h"
#include "under_test.h"

namespace {

// Sets `variable` to `value` unless the caller's environment already has one.
void DefaultEnvironment(const char* variable, const std::string& value) {
  const char* given = std::getenv(variable);
  if (given == nullptr || *given == '\0') setenv(variable, value.c_str(), 1);
}

// <prefix>/share/ftalloc/data for a program installed under <prefix> (property_suites is in
// <prefix>/libexec/ftalloc): the vehicles the generators draw from. Empty when none is found.
std::string InstalledDataDirectory() {
  std::error_code ignored;
  std::filesystem::path directory = std::filesystem::read_symlink("/proc/self/exe", ignored).parent_path();
  for (int level = 0; level < 3 && !directory.empty(); ++level, directory = directory.parent_path()) {
    const std::filesystem::path data = directory / "share" / "ftalloc" / "data";
    if (std::filesystem::is_directory(data / "vehicles", ignored)) return data.string();
  }
  return {};
}

// The kit's suites by name (FTALLOC_TEST_SUITES), as GoogleTest filters of their properties.
constexpr std::pair<const char*, const char*> kSuites[] = {
    {"conformance", "Conformance.*"}, {"metamorphic", "Metamorphic.*"}, {"warm_start", "WarmStart.*:FloatTwins.*"},
    {"weight", "Weights.*"},          {"exact", "ExactAllocators.*"},
};

// "--gtest_filter=…" for FTALLOC_TEST_SUITES (comma-separated); empty when it is unset, false
// naming an unknown suite.
bool SuiteFilter(std::string* filter, std::string* error) {
  const char* names = std::getenv("FTALLOC_TEST_SUITES");
  if (names == nullptr || *names == '\0') return true;
  std::string patterns;
  std::istringstream in(names);
  for (std::string name; std::getline(in, name, ',');) {
    const auto* suite = std::find_if(std::begin(kSuites), std::end(kSuites), [&](const auto& s) { return name == s.first; });
    if (suite == std::end(kSuites)) {
      *error = "FTALLOC_TEST_SUITES: unknown suite '" + name + "' (conformance, metamorphic, warm_start, weight, exact)";
      return false;
    }
    patterns += (patterns.empty() ? "" : ":") + std::string(suite->second);
  }
  *filter = "--gtest_filter=" + patterns;
  return true;
}

}  // namespace

extern "C" int ftalloc_testing_main(int argc, char** argv, ftalloc_plugin_register_fn register_allocators) {
  ftalloc::Registry& registry = ftalloc::reference::AllAllocators();
  std::vector<std::string> registered;
  if (register_allocators != nullptr) {
    const std::size_t before = registry.entries().size();
    std::string error;
    if (!ftalloc::plugins::RegisterPluginAllocators("the test program", register_allocators, registry, &error)) {
      std::cerr << "ftalloc_testing_main: " << error << "\n";
      return 2;
    }
    for (std::size_t k = before; k < registry.entries().size(); ++k) registered.push_back(registry.entries()[k].name);
  }
  DefaultEnvironment("FTALLOC_REGRESSION_DIR", "ftalloc_counterexamples");
  DefaultEnvironment("RC_PARAMS", "max_success=100");
  const std::string data = InstalledDataDirectory();
  if (!data.empty()) DefaultEnvironment("FTALLOC_DATA_DIR", data);
  if (argc == 3 && std::string(argv[1]) == "--replay") {
    std::string error;
    if (!ftalloc::proptest::PrepareAllocatorsUnderTest(registered, &error)) {
      std::cerr << error << "\n";
      return 2;
    }
    std::vector<std::string> names;
    for (const ftalloc::RegisteredAllocator& entry : ftalloc::proptest::AllocatorsUnderTest()) names.push_back(entry.name);
    return ftalloc::proptest::ReplayCounterexample(argv[2], names);
  }
  std::string filter, error;
  if (!SuiteFilter(&filter, &error)) {
    std::cerr << error << "\n";
    return 2;
  }
  std::vector<char*> arguments(argv, argv + argc);
  if (!filter.empty()) arguments.insert(arguments.begin() + (argc > 0 ? 1 : 0), filter.data());  // argv's own flags win
  arguments.push_back(nullptr);
  return ftalloc::proptest::RunPropertySuites(static_cast<int>(arguments.size()) - 1, arguments.data(), registered);
}
