#include "ftalloc/demand_met.h"

#include <algorithm>
#include <cmath>

namespace ftalloc {

bool DemandMet(const EffectiveProblem& problem, const Eigen::VectorXd& u, double tolerance) {
  const double largest_weight = problem.demand_weight.maxCoeff();
  double worst = 0.0;
  for (Eigen::Index i = 0; i < problem.B.rows(); ++i) {
    const double miss = problem.B.row(i).dot(u) - problem.tau[i];
    worst = std::max(worst, problem.demand_weight[i] * std::abs(miss));
  }
  return worst <= tolerance * problem.force_scale * largest_weight;
}

}  // namespace ftalloc
