// Runs a new allocator through every kind of call a cycle can make, at its sizes, so that its
// workspace is sized before ftalloc_create returns (the C interface promises no heap after it).
#pragma once

#include "ftalloc/allocator.h"

namespace ftalloc::c_abi {

// Solves probe problems of m axes and n actuators (attainable, unattainable, a failed and a
// stuck actuator, rate limits) through allocate(Problem) and the per-cycle calls, then reset()
// forgets the warm-start state. The allocator still holds the last probe as its vehicle: the
// caller must not solve before it sets its own.
void SizeForCycles(Allocator& allocator, int axes, int actuators, Solution* solution);

}  // namespace ftalloc::c_abi
