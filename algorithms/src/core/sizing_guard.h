// Steps that may allocate (sizing a problem, a first call's workspace), run so that running out
// of memory becomes a status instead of an exception leaving the per-cycle path. Built without
// exceptions (the embedded presets, -fno-exceptions), a failed allocation ends the program in
// operator new — a run-time error, never a silent fallback — so the step always completes.
#pragma once

#include <new>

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

}  // namespace ftalloc
