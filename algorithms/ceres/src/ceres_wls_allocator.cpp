#include "ftalloc/ceres_wls.h"
#include "ftalloc/demand_met.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <new>
#include <vector>

namespace ftalloc {
namespace {

// r = [√γ W_v (B u − τ); W (u − u_p)], J = [√γ W_v B; W] (constant: the problem is linear).
class WlsResiduals final : public ceres::CostFunction {
 public:
  WlsResiduals(const EffectiveProblem& problem, const Eigen::VectorXd& actuator_weight)
      : problem_(problem), actuator_weight_(actuator_weight) {
    set_num_residuals(problem.axes() + problem.actuators());
    mutable_parameter_block_sizes()->push_back(problem.actuators());
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int m = problem_.axes(), n = problem_.actuators();
    Eigen::Map<const Eigen::VectorXd> u(parameters[0], n);
    const double root_gamma = std::sqrt(problem_.gamma);
    Eigen::Map<Eigen::VectorXd> r(residuals, m + n);
    r.head(m) = root_gamma * problem_.demand_weight.cwiseProduct(problem_.B * u - problem_.tau);
    r.tail(n) = actuator_weight_.cwiseProduct(u - problem_.preferred);
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jacobians[0], m + n, n);
      J.topRows(m) = root_gamma * problem_.demand_weight.asDiagonal() * problem_.B;
      J.bottomRows(n) = actuator_weight_.asDiagonal();
    }
    return true;
  }

 private:
  const EffectiveProblem& problem_;
  const Eigen::VectorXd& actuator_weight_;
};

}  // namespace

std::string_view CeresWlsAllocator::summary() const noexcept {
  return "WLS as bounded least squares in Ceres (reference; allocates)";
}

AllocatorTraits CeresWlsAllocator::traits() const noexcept {
  return {ProblemClass::kWls, /*warm_start=*/false, /*allocation_free=*/false, options_.demand_tolerance};
}

Status CeresWlsAllocator::DoAllocate(const EffectiveProblem& problem, Solution* solution) {
  try {
    const int n = problem.actuators();
    Eigen::VectorXd actuator_weight(n);
    std::vector<double> u(static_cast<std::size_t>(n));
    std::vector<int> held;
    for (int j = 0; j < n; ++j) {
      u[j] = std::clamp(problem.preferred[j], problem.lower[j], problem.upper[j]);
      const bool immobile = problem.inverse_weight[j] < options_.smallest_inverse_weight;
      actuator_weight[j] = immobile ? 1.0 : 1.0 / problem.inverse_weight[j];
      if (immobile || problem.lower[j] == problem.upper[j]) held.push_back(j);
    }
    ceres::Problem ceres_problem;
    ceres_problem.AddResidualBlock(new WlsResiduals(problem, actuator_weight), nullptr, u.data());
    if (static_cast<int>(held.size()) == n) {
      ceres_problem.SetParameterBlockConstant(u.data());
    } else {
      if (!held.empty()) ceres_problem.SetManifold(u.data(), new ceres::SubsetManifold(n, held));
      for (int j = 0; j < n; ++j) {
        if (std::find(held.begin(), held.end(), j) != held.end()) continue;  // held by the manifold
        ceres_problem.SetParameterLowerBound(u.data(), j, problem.lower[j]);
        ceres_problem.SetParameterUpperBound(u.data(), j, problem.upper[j]);
      }
    }
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_QR;
    options.trust_region_strategy_type = ceres::DOGLEG;
    options.dogleg_type = ceres::SUBSPACE_DOGLEG;
    options.min_trust_region_radius = 1e-300;
    options.max_num_consecutive_invalid_steps = 20;
    options.function_tolerance = options_.function_tolerance;
    options.gradient_tolerance = options_.gradient_tolerance;
    options.parameter_tolerance = options_.parameter_tolerance;
    options.max_num_iterations = options_.max_iterations;
    options.logging_type = ceres::SILENT;
    options.num_threads = 1;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &ceres_problem, &summary);
    solution->iterations = static_cast<int>(summary.iterations.size());
    solution->u = Eigen::Map<const Eigen::VectorXd>(u.data(), n);
    if (!solution->u.allFinite()) {
      solution->SetMessage("ceres: %s", summary.message.c_str());
      return Status::kNumericalFailure;
    }
    for (int j = 0; j < n; ++j) {
      solution->u[j] = std::clamp(solution->u[j], problem.lower[j], problem.upper[j]);
    }
    solution->SetMessage("ceres: %s", ceres::TerminationTypeToString(summary.termination_type));
    // A stalled or capped run still leaves its last accepted, feasible iterate.
    if (summary.termination_type != ceres::CONVERGENCE) return Status::kMaxIterations;
    return DemandMet(problem, solution->u, options_.demand_tolerance) ? Status::kExact : Status::kBestEffort;
  } catch (const std::bad_alloc&) {
    solution->SetMessage("ceres: out of memory");
    return Status::kNumericalFailure;
  }
}

void RegisterCeresAllocators(Registry& registry) {
  registry.Add([] { return std::make_unique<CeresWlsAllocator>(); });
}

}  // namespace ftalloc
