// Prioritized allocation: the demand's axes in priority groups, each met as closely as the box
// allows while the groups above keep what they achieved, then least effort. The stages and why
// each is exact: docs/prioritized.md.
#pragma once

#include <memory>
#include <vector>

#include "ftalloc/active_set.h"
#include "ftalloc/allocator.h"
#include "ftalloc/sls_solver.h"

namespace ftalloc {

struct PrioritizedOptions {
  // m entries, each axis's priority level: lower levels are met first (0 before 1); axes of
  // one level form a group. Empty: one group, the SLS problem.
  std::vector<int> axis_priority;
  // With axis_priority empty and m ≥ 3: the last axis (yaw, N, in ftalloc's X Y Z K M N order)
  // in a group of its own after all the others — "attitude and thrust before yaw".
  bool yaw_last = false;
  SlsOptions sls = SlsOptionsFor<double>();
  // Stages below the first: ε of the penalty ε Σ_j ((u_j − clamp(u_p,j))/range_j)² set beside
  // the group's miss Σ_i (w_v,i (Bu − τ)_i)² / max_i (w_v,i s_i)² (s_i the axis force scale);
  // shifts the group's achieved τ by about ε of its force scale.
  double stage_regularization = 1e-12;
  double demand_tolerance = 1e-9;  // status exact when τ is met to this (every axis)
};

// Stage 1: SLS on the first group's rows. Stage k > 1: MIN-NORM on the rows of groups 1..k with
// a slack per row of group k, so that groups above are held as equalities and group k's miss is
// the slacks' weighted norm. Last: MIN-NORM on every row at the τ* the stages reached, for least
// effort W = W_u²·diag(w). Each stage by SlsSolver (BoxActiveSet). One group: SLS itself.
class PrioritizedAllocator final : public Allocator {
 public:
  explicit PrioritizedAllocator(WarmStart warm_start = WarmStart::kCold, PrioritizedOptions options = {});
  ~PrioritizedAllocator() override;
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
