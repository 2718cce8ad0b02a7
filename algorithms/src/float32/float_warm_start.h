// Where a float active set starts: a warm start resumes only the same problem again
// (docs/float32.md, 'Warm starts in float resume only a repeated problem').
// Internal to ftalloc::algorithms.
#pragma once

#include <Eigen/Core>

#include "box_active_set.h"
#include "ftalloc/problem.h"
#include "repeated_problem.h"

namespace ftalloc::internal {

// True (u, state kept) when `may_resume` (warm, with a kept start), u has the problem's n
// actuators and `problem` is the last one `repeated` saw; else u = u_p, every actuator free.
// Always tells `repeated` this problem.
inline bool ResumeOnlyTheSameProblem(RepeatedProblem& repeated, const EffectiveProblem& problem, bool may_resume,
                                     Eigen::VectorXd& u, Eigen::Matrix<BoundState, Eigen::Dynamic, 1>& state) {
  const bool same_problem = repeated.SameAsLast(problem);
  const bool resume = may_resume && u.size() == problem.actuators() && same_problem;
  if (!resume) {
    u = problem.preferred;
    state.setConstant(problem.actuators(), BoundState::kFree);
  }
  return resume;
}

}  // namespace ftalloc::internal
