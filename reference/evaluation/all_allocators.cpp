#include "ftalloc/reference/all_allocators.h"

#include "ftalloc/ceres_wls.h"

namespace ftalloc::reference {

Registry& AllAllocators() {
  static Registry& registry = [] () -> Registry& {
    Registry& global = Registry::Global();
    RegisterCeresAllocators(global);
    return global;
  }();
  return registry;
}

}  // namespace ftalloc::reference
