#include "commands.h"
#include "ftalloc/registry.h"

namespace ftalloc::cli {

void RegisterAllAllocators() {
  // ftalloc::algorithms registers its own on first use of Registry::Global(); targets with
  // other dependencies (the Ceres-based allocator) add theirs here.
  Registry::Global();
}

}  // namespace ftalloc::cli
