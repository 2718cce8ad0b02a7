// The WLS allocators' note of a kept effort polish (BoxActiveSetOptions::polish_effort).
// Internal to ftalloc::algorithms.
#pragma once

#include "ftalloc/status.h"

namespace ftalloc::internal {

// "effort finished along B's null space by MIN-NORM (k working-set changes)" when the last
// Solve() of `solver` (a BasicBoxActiveSet) kept its polish; printf-free, allocation-free.
template <typename Solver>
void NoteEffortPolish(const Solver& solver, Solution* solution) {
  if (solver.polish_changes() < 0) return;
  solution->diagnostics.effort_polish_changes = solver.polish_changes();
  solution->AppendText("effort finished along B's null space by MIN-NORM (");
  solution->AppendInteger(solver.polish_changes());
  solution->AppendText(" working-set changes)");
}

}  // namespace ftalloc::internal
