// What the files of recommend share: a demand set with its least attainable misses, a
// trajectory through a fault, one allocator's running totals, and the judging of one answer.
#pragma once

#include <string>
#include <vector>

#include "ftalloc/reference/demand_sets.h"
#include "ftalloc/reference/least_miss.h"
#include "ftalloc/reference/recommendation.h"

namespace ftalloc::reference::detail {

struct DemandSet {
  bool healthy;
  std::string fault_case;
  const std::vector<int>* axis_priority;  // the vehicle's (AllocatorConfig)
  Problem problem;
  std::vector<Eigen::VectorXd> demands;
  std::vector<double> least_error;  // LeastMissSolver's miss per demand, units of τ
  DemandKind kind;
};

// A smooth demand trajectory through one fault case: healthy until switch_step, then faulted.
struct Trajectory {
  std::string fault_case;
  const std::vector<int>* axis_priority;
  Problem healthy, faulted;
  int switch_step = 0;
  std::vector<Eigen::VectorXd> demands;
  std::vector<double> least_error;
};

// Excess and latency totals over one kind of demand (independent sets or trajectories).
struct Totals {
  std::vector<std::vector<double>> latency_us;  // [pass][sample]
  double sum = 0.0, max = 0.0;
  int count = 0;
};

// One allocator's running totals over the demand sets assessed so far.
struct Tally {
  AllocatorAssessment assessment;
  std::vector<std::vector<double>> latency_us;  // [pass][sample]
  double healthy_sum = 0.0, fault_sum = 0.0;
  int healthy_count = 0, fault_count = 0;
  Totals trajectory;
};

void AddDefect(ExcessDefect defect, Recommendation* out);
// The least attainable miss of problem.tau by LeastMissSolver; when its KKT check fails, the
// least of its miss and active-set-sls' (both feasible), listed as a "reference-kkt" defect.
double LeastError(const Problem& problem, const EffectiveProblem& faulted, const ExcessDefect& where,
                  LeastMissSolver& solver, const RegisteredAllocator& sls, Recommendation* out);
// The excess of one usable answer against `least`, listing what it shows as a defect at `where`
// (non-finite, counted as 1; above 1; below the reference by more than kTieExcess).
double JudgedExcess(const Problem& problem, const EffectiveProblem& faulted, const Solution& solution,
                    double least, ExcessDefect where, Tally* tally, Recommendation* out);

// Trajectories: one per assessed case, 2 × demands_per_set steps through waypoints of each kind
// (cosine-blended, 10 steps per segment), the fault switched on at the middle step.
Trajectory MakeTrajectory(const Vehicle& vehicle, const FaultCase* fault, const std::string& fault_name,
                          const RecommendOptions& options, const RegisteredAllocator& sls, Recommendation* out);
// Runs a fresh allocator along the trajectory without reset (latency_repeats passes, judged on
// the first) into tally->trajectory.
void AssessOnTrajectory(const Registry& registry, const RecommendOptions& options, Trajectory& trajectory,
                        Tally* tally, Recommendation* out);

// Means, latency summary, tiers, the exclusion and the reasons, from the totals.
AllocatorAssessment Conclude(Tally& tally, const RecommendOptions& options);
// Excluded last; then the healthy tier, the fault tier, then the faster ranking p99, the name.
void Rank(std::vector<AllocatorAssessment>* ranking);

}  // namespace ftalloc::reference::detail
