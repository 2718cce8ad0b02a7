// Steps that may allocate (sizing a problem, a first call's workspace), run so that running out
// of memory becomes a status instead of an exception leaving the per-cycle path. Built without
// exceptions (the embedded presets, -fno-exceptions), a failed allocation ends the program in
// operator new — a run-time error, never a silent fallback — so the step always completes.
#pragma once

#include <Eigen/Core>
#include <new>

#include "cold.h"
#include "ftalloc/status.h"

namespace ftalloc {

enum class StepOutcome { kCompleted, kOutOfMemory, kFailed };

template <typename Step>
StepOutcome RunGuarded(Step&& step) noexcept {
#if defined(__cpp_exceptions)
  try {
    step();
  } catch (const std::bad_alloc&) {
    return StepOutcome::kOutOfMemory;
  } catch (...) {
    return StepOutcome::kFailed;
  }
#else
  step();
#endif
  return StepOutcome::kCompleted;
}

// Sizes a solution's u (n) and τ_achieved (m). A new size starts at 0: an allocator that rejects
// the problem inside DoAllocate (prioritized's axis_priority of the wrong length) writes no u,
// and indeterminate values read back as NaN would turn its invalid-input into a numerical failure.
FTALLOC_COLD void ResizeSolution(Solution* solution, Eigen::Index axes, Eigen::Index actuators);
inline void SizeSolution(Solution* solution, Eigen::Index axes, Eigen::Index actuators) {
  if (solution->u.size() != actuators || solution->tau_achieved.size() != axes) {
    ResizeSolution(solution, axes, actuators);
  }
}

}  // namespace ftalloc
