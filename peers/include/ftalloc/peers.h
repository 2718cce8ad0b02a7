// The peer QP solvers — DAQP, qpmad, qpOASES, OSQP — as WLS allocators (peers/README.md), built
// only with -DFTALLOC_PEERS=ON, which also defines FTALLOC_HAVE_PEERS for the code linking them.
#pragma once

#include <string_view>

#include "ftalloc/allocator.h"
#include "ftalloc/registry.h"

namespace ftalloc {

// Adds daqp-wls, warm-daqp-wls, qpmad-wls, qpoases-wls, warm-qpoases-wls, osqp-wls and
// warm-osqp-wls to `registry`.
void RegisterPeerAllocators(Registry& registry);

// True for the names RegisterPeerAllocators adds: the answer digest and the regression gate
// cover ftalloc's own allocators only.
bool IsPeerAllocator(std::string_view name) noexcept;

// A peer's own solver call timed apart from the rest of its allocate() (ftalloc's validation,
// forming the peer's QP from B and τ, the output): the benchmark's "solve alone". Off by
// default, so that a peer's allocate() carries no clock reads.
class PeerSolveTimer {
 public:
  virtual void TimeSolves(bool on) noexcept = 0;
  // ns of the solver call in the last allocate() (the peer's update of its data and its solve);
  // 0 when not timing or when no call was made (nothing movable, or the QP not finite).
  virtual double last_solve_ns() const noexcept = 0;

 protected:
  ~PeerSolveTimer() = default;
};

// The solve timer of a peer allocator (RegisterPeerAllocators'); nullptr for any other.
PeerSolveTimer* SolveTimerOf(Allocator& allocator) noexcept;

}  // namespace ftalloc
