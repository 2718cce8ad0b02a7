#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "ftalloc/registry.h"

namespace ftalloc::cli {

void AddListCommand(CLI::App& app, int* exit_code) {
  CLI::App* list = app.add_subcommand("list", "List the registered allocators and what each solves");
  auto as_json = std::make_shared<bool>(false);
  list->add_flag("--json", *as_json,
                 "Print [{\"name\", \"solves\": min-norm|wls|sls|heuristic, \"warm_start\", "
                 "\"allocation_free\", \"axis_priorities\", \"summary\"}]; axis_priorities: the allocator takes the\n"
                 "vehicle's \"priorities\" or --priorities");
  list->callback([as_json, exit_code] {
    const auto& entries = Registry::Global().entries();
    if (*as_json) {
      nlohmann::json out = nlohmann::json::array();
      for (const RegisteredAllocator& e : entries) {
        out.push_back({{"name", e.name}, {"solves", std::string(ToString(e.traits.solves))},
                       {"warm_start", e.traits.warm_start}, {"allocation_free", e.traits.allocation_free},
                       {"axis_priorities", e.takes_axis_priority()}, {"summary", e.summary}});
      }
      std::cout << out.dump(2) << '\n';
    } else {
      std::printf("%-30s %-10s %-5s %-10s %-10s %s\n", "name", "solves", "warm", "alloc-free", "priorities",
                  "summary");
      for (const RegisteredAllocator& e : entries) {
        std::printf("%-30s %-10s %-5s %-10s %-10s %s\n", e.name.c_str(), ToString(e.traits.solves).data(),
                    e.traits.warm_start ? "yes" : "no", e.traits.allocation_free ? "yes" : "no",
                    e.takes_axis_priority() ? "yes" : "no", e.summary.c_str());
      }
    }
    *exit_code = kExitOk;
  });
}

}  // namespace ftalloc::cli
