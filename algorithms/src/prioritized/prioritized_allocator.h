// Prioritized allocation: the demand's axes in priority groups, each met as closely as the box
// allows while the groups above keep what they achieved, then least effort. The stages and why
// each is exact: docs/prioritized.md.
#pragma once

#include <memory>
#include <vector>

#include "active_set.h"
#include "cold.h"
#include "ftalloc/allocator.h"
#include "ftalloc/allocators.h"
#include "sls_solver.h"

namespace ftalloc {


// Stage 1: SLS on the first group's rows. Stage k > 1: MIN-NORM on the rows of groups 1..k with
// a slack per row of group k, so that groups above are held as equalities and group k's miss is
// the slacks' weighted norm. Last: MIN-NORM on every row at the τ* the stages reached, for least
// effort W = W_u²·diag(w). Each stage by SlsSolver (BoxActiveSet). One group: SLS itself.
class PrioritizedAllocator final : public Allocator {
 public:
  FTALLOC_COLD explicit PrioritizedAllocator(WarmStart warm_start = WarmStart::kCold, PrioritizedOptions options = {});
  FTALLOC_COLD ~PrioritizedAllocator() override;
  std::string_view name() const noexcept override;  // "prioritized-yaw-last" with yaw_last
  std::string_view summary() const noexcept override;
  // One group: ProblemClass::kSls. More: kHeuristic for the shared suites (no class names the
  // lexicographic problem); proptests/prioritized_properties.cpp checks it against its oracle.
  AllocatorTraits traits() const noexcept override;
  void reset() noexcept override;

 protected:
  Status DoAllocate(const EffectiveProblem& problem, Solution* solution) override;

 private:
  struct Stage;
  // Each axis's level for m axes (axis_priority, or yaw_last's two levels, or one level).
  std::vector<int> LevelsFor(int axes) const;
  // Groups and stage storage for m axes and n actuators (the first call of those sizes).
  bool BuildStages(int axes, int actuators);
  int GroupCount() const;
  // Stage k > 1's problem: rows of the groups above at their achieved B·u, then group k's rows
  // with their slacks. `u` is the previous stage's answer (n).
  void SetUpSlackStage(const EffectiveProblem& problem, Stage& stage, const Eigen::VectorXd& u) const;
  // usable_inverse_weight_: W⁻¹, 0 for an actuator whose effort weight exceeds kUnusableWeight⁻¹
  // times the least one (a fault priority beyond 1e100): held at u_p in every stage, as the
  // least-effort stage would hold it; else the groups above could lean on it and leave that
  // stage an equality its D cannot keep.
  void SetUpUsableInverseWeights(const EffectiveProblem& problem);
  // Runs one stage's SlsSolver from its start (cold) or its last answer (warm).
  Status SolveStage(Stage& stage, double force_scale, int* iterations);

  WarmStart warm_start_;
  PrioritizedOptions options_;
  std::vector<std::vector<int>> groups_;        // axis indices per group, highest first
  std::vector<std::unique_ptr<Stage>> stages_;  // one per group, then the least-effort stage
  int built_axes_ = -1, built_actuators_ = -1;
  bool has_start_ = false;
  Eigen::VectorXd usable_inverse_weight_;       // n, see SetUpUsableInverseWeights
  static constexpr double kUnusableWeight = 1e-100;
};

}  // namespace ftalloc
