#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "ftalloc/reference/allocator_footprint.h"
#include "ftalloc/registry.h"

namespace ftalloc::cli {
namespace {

nlohmann::json FootprintJson(const RegisteredAllocator& allocator) {
  const auto footprint = reference::MeasureFootprint(allocator, reference::kFootprintAxes,
                                                     reference::kFootprintActuators);
  if (!footprint) return nullptr;
  return {{"axes", footprint->axes}, {"actuators", footprint->actuators},
          {"created_bytes", footprint->created_bytes}, {"sized_bytes", footprint->sized_bytes}};
}

}  // namespace

void AddListCommand(CLI::App& app, int* exit_code) {
  CLI::App* list = app.add_subcommand("list", "List the registered allocators and what each solves");
  auto as_json = std::make_shared<bool>(false);
  list->add_flag("--json", *as_json,
                 "Print [{\"name\", \"solves\": min-norm|wls|sls|heuristic, \"warm_start\", "
                 "\"allocation_free\", \"axis_priorities\", \"footprint\", \"summary\"}]; axis_priorities: the allocator takes\n"
                 "the vehicle's \"priorities\" or --priorities; footprint: {\"axes\", \"actuators\", \"created_bytes\",\n"
                 "\"sized_bytes\"}, the heap one allocator object holds after creation and after solving problems\n"
                 "of that size (null where the heap cannot be read)");
  list->callback([as_json, exit_code] {
    const auto& entries = Registry::Global().entries();
    if (*as_json) {
      nlohmann::json out = nlohmann::json::array();
      for (const RegisteredAllocator& e : entries) {
        out.push_back({{"name", e.name}, {"solves", std::string(ToString(e.traits.solves))},
                       {"warm_start", e.traits.warm_start}, {"allocation_free", e.traits.allocation_free},
                       {"axis_priorities", e.takes_axis_priority()}, {"footprint", FootprintJson(e)},
                       {"summary", e.summary}});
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
