// The peer QP solvers — DAQP, qpmad, qpOASES, OSQP — as WLS allocators (peers/README.md), built
// only with -DFTALLOC_PEERS=ON, which also defines FTALLOC_HAVE_PEERS for the code linking them.
#pragma once

#include <string_view>

#include "ftalloc/registry.h"

namespace ftalloc {

// Adds daqp-wls, warm-daqp-wls, qpmad-wls, qpoases-wls, warm-qpoases-wls, osqp-wls and
// warm-osqp-wls to `registry`.
void RegisterPeerAllocators(Registry& registry);

// True for the names RegisterPeerAllocators adds: the answer digest and the regression gate
// cover ftalloc's own allocators only.
bool IsPeerAllocator(std::string_view name) noexcept;

}  // namespace ftalloc
