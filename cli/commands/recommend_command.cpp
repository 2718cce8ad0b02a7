#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.h"
#include "fault_arguments.h"
#include "option_checks.h"
#include "output_option.h"
#include "priority_option.h"
#include "ftalloc/reference/recommendation.h"
#include "ftalloc/reference/vehicle_json.h"
#include "ftalloc/reference/build_info.h"

namespace ftalloc::cli {
namespace {

struct RecommendArguments {
  std::string vehicle_file = reference::DataDirectory() + "/vehicles/paper_auv.json";
  std::string json_file;
  std::string priorities;
  std::string fault_model = "effectiveness-aware";
  int max_fault_cases = kDefaultMaxFaultCases;
  reference::RecommendOptions recommend;
};

// --faults all-single / all-pairs (given alone): the generated cases replace the file's, and all
// of them (with healthy) are assessed.
int GenerateRequestedFaults(RecommendArguments* arguments, reference::Vehicle* vehicle) {
  std::vector<std::string>& names = arguments->recommend.fault_cases;
  reference::GeneratedFaults kind;
  const bool generated = std::any_of(names.begin(), names.end(), [&](const std::string& name) {
    return reference::ParseGeneratedFaults(name, &kind);
  });
  if (!generated) return kExitOk;
  if (names.size() != 1) {
    std::cerr << "ftalloc recommend: --faults: all-single and all-pairs are given alone\n";
    return kExitInvalidInput;
  }
  std::vector<reference::Vehicle> vehicles = {std::move(*vehicle)};
  const int code = ApplyGeneratedFaults("recommend", names[0], arguments->max_fault_cases, &vehicles);
  *vehicle = std::move(vehicles[0]);
  names.clear();
  return code;
}

int RunRecommend(RecommendArguments& arguments) {
  reference::Vehicle vehicle;
  std::string error;
  std::vector<std::string> warnings;
  const bool loaded = reference::LoadVehicle(arguments.vehicle_file, &vehicle, &error, &warnings);
  for (const std::string& warning : warnings) std::cerr << "ftalloc recommend: warning: " << warning << '\n';
  if (!loaded) {
    std::cerr << "ftalloc recommend: --vehicle: " << error << '\n';
    return kExitInvalidInput;
  }
  if (int code = GenerateRequestedFaults(&arguments, &vehicle); code != kExitOk) return code;
  if (int code = ApplyPriorityOption("recommend", arguments.priorities, &vehicle); code != kExitOk) return code;
  if (int code = ParseFaultModelOption("recommend", arguments.fault_model, &arguments.recommend.fault_model);
      code != kExitOk) {
    return code;
  }
  const auto start = std::chrono::steady_clock::now();
  arguments.recommend.on_fault_case = [start](int done, int total, const std::string& fault_case) {
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "ftalloc recommend: fault case %d/%d done: %s (%.1f s)\n", done, total, fault_case.c_str(),
                 seconds);
  };
  reference::Recommendation recommendation;
  if (!reference::Recommend(vehicle, arguments.recommend, Registry::Global(), &recommendation, &error)) {
    std::cerr << "ftalloc recommend: " << error << '\n';
    return kExitInvalidInput;
  }
  std::cout << reference::RecommendationTable(recommendation, arguments.recommend);
  return WriteRequestedFile("recommend", "--json", arguments.json_file, [&](std::ostream& out) {
    out << reference::RecommendationToJson(recommendation, arguments.recommend).dump(2) << '\n';
  });
}

}  // namespace

void AddRecommendCommand(CLI::App& app, int* exit_code) {
  auto arguments = std::make_shared<RecommendArguments>();
  CLI::App* recommend = app.add_subcommand(
      "recommend",
      "Rank the allocators for one vehicle: by exactness (miss beyond the least attainable, healthy), fault\n"
      "robustness (the same under the fault cases), both in tiers of the excess over the least attainable miss\n"
      "(an independent long-double solve), then latency (each allocate() timed on a pinned thread over\n"
      "--latency-repeats passes of the demand sets; p99 = median of the passes' p99). Allocators whose p99\n"
      "exceeds --latency-budget-us, or that leave their bounds, are listed as excluded with the reason; a\n"
      "non-finite excess, one above 1 or one below the reference is listed as a defect. A line on standard\n"
      "error per fault case assessed.\n"
      "Exit 2 on a bad vehicle, fault case or allocator.");
  recommend->add_option("--vehicle", arguments->vehicle_file, "Vehicle file")->capture_default_str();
  AddPriorityOption(recommend, &arguments->priorities);
  recommend->add_option("--latency-budget-us", arguments->recommend.latency_budget_us,
                        "Largest p99 latency of one allocate() allowed, µs")
      ->capture_default_str()
      ->check(kPositiveFinite);
  recommend->add_option("--faults", arguments->recommend.fault_cases,
                        "A fault case to assess, by its name in the vehicle file or 'healthy'; repeat the flag for\n"
                        "more (one name each, taken whole: names may contain commas; default: healthy and all); or alone\n"
                        "all-single (every single actuator failure, 'm3-failed') or all-pairs (those and every double\n"
                        "failure, 'm1-and-m4-failed'), which replace the file's cases")
      ->allow_extra_args(false);
  AddMaxFaultCasesOption(recommend, &arguments->max_fault_cases);
  recommend->add_option("--allocators", arguments->recommend.allocators, "Allocators to rank (default: all)")
      ->delimiter(',');
  recommend->add_option("--demands", arguments->recommend.demands_per_set, "Demands per fault case and kind")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  recommend->add_option("--latency-repeats", arguments->recommend.latency_repeats,
                        "Timed passes over every demand set per allocator; the p99 that ranks and excludes is the\n"
                        "median of the passes' p99")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  recommend->add_option("--seed", arguments->recommend.seed, "Seed of the demand sets")->capture_default_str()
      ->check(kSeed);
  AddFaultModelOption(recommend, &arguments->fault_model);
  recommend->add_option("--json", arguments->json_file, "Write the ranking, with provenance, to this JSON file");
  recommend->callback([arguments, exit_code] { *exit_code = RunRecommend(*arguments); });
}

}  // namespace ftalloc::cli
