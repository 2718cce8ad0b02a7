// The registry with every allocator this build has: ftalloc::algorithms' and ftalloc::ceres'.
#pragma once

#include "ftalloc/registry.h"

namespace ftalloc::reference {

// Registry::Global() after adding the allocators of the optional targets (once).
Registry& AllAllocators();

}  // namespace ftalloc::reference
