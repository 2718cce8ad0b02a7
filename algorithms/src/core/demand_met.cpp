#include "demand_met.h"

#include <algorithm>
#include <cmath>

#include "product_kernels.h"

namespace ftalloc {

namespace {

// w_v,i·|miss_i| ≤ tolerance · axis_force_scale_i · max_k w_v,k on every axis i: each axis
// against its own reach, so that one large row cannot excuse a miss on a small one.
template <typename Miss>
bool WeightedMissWithin(const EffectiveProblem& problem, Miss miss, double tolerance) {
  const double* demand_weight = problem.demand_weight.data();
  const double* axis_scale = problem.axis_force_scale.data();
  const Eigen::Index m = problem.B.rows();
  double largest_weight = demand_weight[0];  // maxCoeff(): weights are validated finite
  for (Eigen::Index i = 1; i < m; ++i) largest_weight = std::max(largest_weight, demand_weight[i]);
  const double allowed = tolerance * largest_weight;
  bool met = true;  // non-short-circuit (&): one compare per axis, no branch
  for (Eigen::Index i = 0; i < m; ++i) met &= demand_weight[i] * std::abs(miss(i)) <= allowed * axis_scale[i];
  return met;
}

}  // namespace

bool DemandMissMet(const EffectiveProblem& problem, const double* miss, double tolerance) {
  return WeightedMissWithin(problem, [miss](Eigen::Index i) { return miss[i]; }, tolerance);
}

bool DemandMet(const EffectiveProblem& problem, const Eigen::VectorXd& u, double tolerance) {
  // Raw loops (m ≤ 6): the same sums as B.row(i).dot(u) (internal::RowDots: columns outer,
  // all rows at once) without Eigen's strided-row reduction, which cost ~80 instructions a row.
  const Eigen::Index m = problem.B.rows();
  double achieved[kMaxAxes];  // B u, row by row as B.row(i).dot(u)
  if (m <= kMaxAxes) internal::RowDots(problem.B, u.data(), achieved);
  return WeightedMissWithin(
      problem,
      [&](Eigen::Index i) {
        return (m <= kMaxAxes ? achieved[i] : internal::RowDot(problem.B, i, u.data())) - problem.tau[i];
      },
      tolerance);
}

}  // namespace ftalloc
