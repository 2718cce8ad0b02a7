#include "ftalloc/demand_met.h"

#include <algorithm>
#include <cmath>

#include "product_kernels.h"

namespace ftalloc {

bool DemandMet(const EffectiveProblem& problem, const Eigen::VectorXd& u, double tolerance) {
  // Raw loops (m ≤ 6): the same sums as B.row(i).dot(u) (internal::RowDots: columns outer,
  // all rows at once) without Eigen's strided-row reduction, which cost ~80 instructions a row.
  const Eigen::Index m = problem.B.rows();
  const double* demand_weight = problem.demand_weight.data();
  double largest_weight = demand_weight[0];  // maxCoeff(): weights are validated finite
  for (Eigen::Index i = 1; i < m; ++i) largest_weight = std::max(largest_weight, demand_weight[i]);
  double achieved[kMaxAxes];  // B u, row by row as B.row(i).dot(u)
  if (m <= kMaxAxes) {
    internal::RowDots(problem.B, u.data(), achieved);
  }
  double worst = 0.0;
  for (Eigen::Index i = 0; i < m; ++i) {
    const double miss = (m <= kMaxAxes ? achieved[i] : internal::RowDot(problem.B, i, u.data())) - problem.tau[i];
    worst = std::max(worst, demand_weight[i] * std::abs(miss));
  }
  return worst <= tolerance * problem.force_scale * largest_weight;
}

}  // namespace ftalloc
