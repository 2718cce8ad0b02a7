#include "ceres_bridge.h"

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <exception>
#include <new>
#include <vector>

namespace ftalloc::ceres_bridge {
namespace {

// r = [√γ W_v (B u − τ); W^½ (u − u_p)], J = [√γ W_v B; W^½] (constant: the problem is linear).
class WlsResiduals final : public ceres::CostFunction {
 public:
  explicit WlsResiduals(const LeastSquares& p) : p_(p) {
    set_num_residuals(p.axes + p.actuators);
    mutable_parameter_block_sizes()->push_back(p.actuators);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int m = p_.axes, n = p_.actuators;
    const Eigen::Map<const Eigen::MatrixXd> B(p_.B, m, n);
    const Eigen::Map<const Eigen::VectorXd> tau(p_.tau, m), demand_weight(p_.demand_weight, m);
    const Eigen::Map<const Eigen::VectorXd> preferred(p_.preferred, n), root_weight(p_.root_weight, n);
    const Eigen::Map<const Eigen::VectorXd> u(parameters[0], n);
    const double root_gamma = std::sqrt(p_.gamma);
    Eigen::Map<Eigen::VectorXd> r(residuals, m + n);
    r.head(m) = root_gamma * demand_weight.cwiseProduct(B * u - tau);
    r.tail(n) = root_weight.cwiseProduct(u - preferred);
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jacobians[0], m + n, n);
      J.topRows(m) = root_gamma * demand_weight.asDiagonal() * B;
      J.bottomRows(n) = root_weight.asDiagonal();
    }
    return true;
  }

 private:
  const LeastSquares& p_;
};

void Copy(char* to, std::size_t size, const char* text) { std::snprintf(to, size, "%s", text); }

}  // namespace

Outcome SolveBoundedLeastSquares(const LeastSquares& p, double* u) noexcept {
  Outcome outcome;
  try {
    const int n = p.actuators;
    ceres::Problem problem;
    problem.AddResidualBlock(new WlsResiduals(p), nullptr, u);
    if (p.held_count == n) {
      problem.SetParameterBlockConstant(u);
    } else {
      std::vector<int> held(p.held, p.held + p.held_count);
      if (!held.empty()) problem.SetManifold(u, new ceres::SubsetManifold(n, held));
      int next_held = 0;
      for (int j = 0; j < n; ++j) {
        if (next_held < p.held_count && p.held[next_held] == j) {  // held by the manifold
          ++next_held;
          continue;
        }
        problem.SetParameterLowerBound(u, j, p.lower[j]);
        problem.SetParameterUpperBound(u, j, p.upper[j]);
      }
    }
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_QR;
    // Levenberg-Marquardt rather than subspace dogleg: on the agreement set
    // (reference/tests/ceres_agreement_test.cpp) dogleg ended 205 of 1606 runs at the iteration
    // cap and one in FAILURE, LM 10 and none, in half the time. Jacobi scaling (the default)
    // takes out the column scale of J = [√γ W_v B; W_u]; neither removes the stall at bounds.
    options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    options.min_trust_region_radius = 1e-300;
    options.max_num_consecutive_invalid_steps = 20;
    options.function_tolerance = p.function_tolerance;
    options.gradient_tolerance = p.gradient_tolerance;
    options.parameter_tolerance = p.parameter_tolerance;
    options.max_num_iterations = p.max_iterations;
    options.logging_type = ceres::SILENT;
    options.num_threads = 1;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    outcome.solved = true;
    outcome.converged = summary.termination_type == ceres::CONVERGENCE;
    outcome.iterations = static_cast<int>(summary.iterations.size());
    Copy(outcome.termination, sizeof outcome.termination, ceres::TerminationTypeToString(summary.termination_type));
    Copy(outcome.message, sizeof outcome.message, summary.message.c_str());
  } catch (const std::bad_alloc&) {
    Copy(outcome.message, sizeof outcome.message, "out of memory");
  } catch (const std::exception& error) {
    Copy(outcome.message, sizeof outcome.message, error.what());
  } catch (...) {
    Copy(outcome.message, sizeof outcome.message, "an exception");
  }
  return outcome;
}

}  // namespace ftalloc::ceres_bridge
