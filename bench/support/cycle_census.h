// The deterministic counters of an allocator on a problem set: one pass over the set's demands
// in order, from a reset allocator whose workspace was sized by one earlier call. Nothing here
// is timed, so these numbers are identical from run to run and machine to machine (same build):
// they are what the regression gate holds to 2 %.
#pragma once

#include "bench_allocator.h"
#include "problem_families.h"

namespace ftalloc::bench {

struct CycleCensus {
  int solves = 0;
  double iterations_median = 0, iterations_max = 0, iterations_mean = 0;
  // Heap allocations inside allocate(), counted by the process-wide counting malloc
  // (algorithms/tests/support/allocation_counter.h) — not the allocator's claim.
  double allocations_per_solve = 0;  // mean
  double allocations_max = 0;        // the worst single solve
  // Share of solves with a free actuator at its fault-adjusted bound (|u_j − bound_j| ≤ 1e-9
  // relative), and by status.
  double saturated_share = 0, exact_share = 0, best_effort_share = 0;
  double unusable_share = 0;  // invalid-input or numerical-failure: must be 0
};

// Leaves the allocator reset; `set.problem.tau` ends as the last demand.
CycleCensus TakeCensus(BenchAllocator& allocator, ProblemSet& set);

}  // namespace ftalloc::bench
