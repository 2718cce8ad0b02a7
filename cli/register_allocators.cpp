#include "commands.h"
#include "ftalloc/reference/all_allocators.h"

namespace ftalloc::cli {

void RegisterAllAllocators() {
  // ftalloc::algorithms registers its own on first use of Registry::Global(); the Ceres-based
  // allocator comes from its own target.
  reference::AllAllocators();
}

}  // namespace ftalloc::cli
