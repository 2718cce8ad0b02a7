// Registers every allocator of builtin_allocators.h, in its order.
#include "builtin_allocators.h"

#include <utility>

namespace ftalloc {
namespace {

template <int k>
void AddBuiltin(Registry& registry) {
  if constexpr (builtin::kTakesAxisPriority<k>) {
    registry.Add([] { return builtin::MakeBuiltin<k>(); },
                 [](const AllocatorConfig& config) { return builtin::MakeBuiltin<k>(config); });
  } else {
    registry.Add([] { return builtin::MakeBuiltin<k>(); });
  }
}

template <int... k>
void AddBuiltins(Registry& registry, std::integer_sequence<int, k...>) {
  (AddBuiltin<k>(registry), ...);
}

}  // namespace

void RegisterBuiltinAllocators(Registry& registry) {
  AddBuiltins(registry, std::make_integer_sequence<int, builtin::kCount>{});
}

}  // namespace ftalloc
