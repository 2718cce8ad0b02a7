#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "ftalloc/reference/axis_priorities.h"
#include "ftalloc/reference/json_reader.h"
#include "ftalloc/reference/problem_json.h"
#include "ftalloc/registry.h"

namespace ftalloc::cli {
namespace {

struct SolveOptions {
  std::string allocator;
  std::string file;
  std::string priorities;  // --priorities, replacing each problem's "priorities"
  bool compact = false;
};

// --priorities, read against each problem's rows, replaces the problems' "priorities".
bool ApplyPriorityOption(const SolveOptions& options, const std::vector<Problem>& problems,
                         std::vector<std::vector<int>>* axis_priorities, std::string* error) {
  if (options.priorities.empty()) return true;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const auto rows = reference::ProblemPriorityRows(static_cast<int>(problems[i].B.rows()));
    if (!reference::ParseAxisPriorityText(options.priorities, "--priorities", rows, &(*axis_priorities)[i], error)) {
      if (problems.size() > 1) *error = "problems[" + std::to_string(i) + "]: " + *error;
      return false;
    }
  }
  return true;
}

int RunSolve(const SolveOptions& options) {
  const RegisteredAllocator* entry = Registry::Global().Find(options.allocator);
  if (entry == nullptr) {
    std::cerr << "ftalloc solve: --allocator: unknown allocator '" << options.allocator
              << "'; `ftalloc list` shows the registered ones\n";
    return kExitInvalidInput;
  }
  nlohmann::json input;
  std::string error;
  std::vector<Problem> problems;
  std::vector<std::vector<int>> axis_priorities;
  bool was_array = false;
  if (!reference::LoadJsonFile(options.file, &input, &error) ||
      !reference::ParseProblems(input, &problems, &was_array, &error, &axis_priorities) ||
      !ApplyPriorityOption(options, problems, &axis_priorities, &error)) {
    std::cerr << "ftalloc solve: " << error << '\n';
    return kExitInvalidInput;
  }
  int exit_code = kExitOk;
  nlohmann::json results = nlohmann::json::array();
  Solution solution;  // reused: a warm-starting allocator keeps its state across the array
  std::unique_ptr<Allocator> allocator;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    // A new allocator (warm start lost) only where the priorities change along the array.
    if (allocator == nullptr || axis_priorities[i] != axis_priorities[i - 1]) {
      allocator = entry->Create({axis_priorities[i]});
    }
    const Status status = allocator->allocate(problems[i], &solution);
    results.push_back(reference::SolutionToJson(allocator->name(), solution));
    const std::string where = was_array ? "problems[" + std::to_string(i) + "]" : "problem";
    if (status == Status::kInvalidInput) {
      std::cerr << "ftalloc solve: " << where << ": invalid input: " << solution.message() << '\n';
      if (exit_code == kExitOk) exit_code = kExitInvalidInput;
    } else if (status == Status::kNumericalFailure) {
      std::cerr << "ftalloc solve: " << where << ": numerical failure: " << solution.message() << '\n';
      exit_code = kExitInternalFailure;
    }
  }
  const nlohmann::json& out = was_array ? results : results[0];
  std::cout << (options.compact ? out.dump() : out.dump(2)) << '\n';
  return exit_code;
}

}  // namespace

void AddSolveCommand(CLI::App& app, int* exit_code) {
  auto options = std::make_shared<SolveOptions>();
  CLI::App* solve = app.add_subcommand(
      "solve",
      "Allocate one problem or an array of problems from a JSON file.\n"
      "Input fields: B (array of m rows of n numbers), tau (m), lower (n), upper (n); optional\n"
      "preferred (n, default 0), actuator_weights (n, default 1), demand_weights (m, default 1),\n"
      "gamma (WLS priority, default 1e6), health (n objects {\"effectiveness\": f in [0,1],\n"
      "\"range\": usable fraction in (0,1], \"stuck\": value}), fault_model (\"effectiveness-aware\",\n"
      "default, or \"weight-only\"); rate limits: rate_limit (n, command units per second, null or\n"
      "\"inf\" = unlimited) with previous_command (n) and cycle_time (s > 0), all three or none: the\n"
      "bounds become [lower, upper] intersected with previous_command +- rate_limit*cycle_time (the\n"
      "position box wins, at its bound nearest previous_command, when the two do not meet).\n"
      "Weights: actuator_weights is W_u in ||W_u(u - u_p)||^2 for every allocator; a fault's\n"
      "priority w = exp(1/f - 1) (eq. 32) multiplies it: effort weight W = W_u^2 diag(w).\n"
      "Output per problem: {\"allocator\", \"status\": exact|best-effort|max-iterations|invalid-input|\n"
      "numerical-failure, \"u\", \"tau_achieved\", \"iterations\", \"message\", \"rank\",\n"
      "\"unreachable_axes\"}, an array when the input is an array. A warm-starting allocator keeps\n"
      "its state across the problems of one array, in order (anew where \"priorities\" change).\n"
      "priorities (prioritized-allocation, warm-prioritized-allocation; others ignore it): groups of\n"
      "rows, highest priority first, each row by index or, with 6 rows, by X Y Z K M N:\n"
      "[[\"Z\",\"K\",\"M\"],[\"N\"]], or a level per row {\"Z\": 0, \"N\": 1}; rows named nowhere come last.\n"
      "Exit status: 0 when every problem was processed (best-effort counts as processed), 2 on\n"
      "invalid input (reason on standard error), 1 on an internal numerical failure.");
  solve->add_option("--allocator,-a", options->allocator, "Allocator name (see `ftalloc list`)")->required();
  solve->add_option("file", options->file, "Problem file (JSON); - reads standard input")->required();
  solve->add_option("--priorities", options->priorities,
                    "Row groups for the prioritized allocators, highest first: ';' between groups, ',' between\n"
                    "rows (indices, or X..N with 6 rows), e.g. \"Z,K,M;N\"; replaces the problems' \"priorities\"");
  solve->add_flag("--compact", options->compact, "Print the result on one line");
  solve->callback([options, exit_code] { *exit_code = RunSolve(*options); });
}

}  // namespace ftalloc::cli
