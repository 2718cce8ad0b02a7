#include "ftalloc/ceres_wls.h"
#include "ceres_bridge.h"
#include "demand_met.h"

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <new>
#include <vector>

namespace ftalloc {
namespace {

// The polish: Ceres' projected trust region stalls when many bounds are active (see
// docs/ceres-wls.md), so a primal active set in plain Eigen starts from the bounds its answer lies
// on. Per working set, min ‖J_F u_F − (b − J_A u_A)‖, J = [√γ W_v B; W_u,eff], b = [√γ W_v τ;
// W_u,eff u_p], by column-pivoted QR of J_F (κ(J_F) ≈ √γ‖B‖/w, not its square). It ends when each
// held bound has the KKT sign of g = 2Jᵀ(Ju − b), g_j ≥ 0 at u̲_j, ≤ 0 at ū_j, to sign_tolerance·
// H_jj(ū_j − u̲_j), H_jj = 2(w_j² + γΣ_i w_v,i² b_ij²); max_changes caps it (returns false).
class Polish {
 public:
  Polish(const EffectiveProblem& problem, const Eigen::VectorXd& actuator_weight, const std::vector<int>& held)
      : problem_(problem), m_(problem.axes()), n_(problem.actuators()) {
    const double root_gamma = std::sqrt(problem.gamma);
    J_.setZero(m_ + n_, n_);
    J_.topRows(m_) = root_gamma * problem.demand_weight.asDiagonal() * problem.B;
    J_.bottomRows(n_).diagonal() = actuator_weight;
    b_.resize(m_ + n_);
    b_.head(m_) = root_gamma * problem.demand_weight.cwiseProduct(problem.tau);
    b_.tail(n_) = actuator_weight.cwiseProduct(problem.preferred);
    movable_.assign(static_cast<std::size_t>(n_), true);
    for (int j : held) movable_[static_cast<std::size_t>(j)] = false;
    curvature_ = 2.0 * J_.colwise().squaredNorm().transpose();
  }

  // From the feasible `u` (Ceres' answer), to the WLS optimum; false if `max_changes` working-set
  // changes did not reach it (u is then the last feasible iterate, no worse than Ceres').
  bool Run(Eigen::VectorXd& u, double snap_tolerance, double sign_tolerance, int max_changes, int* changes) {
    // -1 at u̲, +1 at ū, 0 free; held actuators are not in the problem.
    std::vector<int> side(static_cast<std::size_t>(n_), 0);
    for (int j = 0; j < n_; ++j) {
      if (!movable_[static_cast<std::size_t>(j)]) continue;
      const double range = problem_.upper[j] - problem_.lower[j];
      if (u[j] - problem_.lower[j] <= snap_tolerance * range) {
        side[static_cast<std::size_t>(j)] = -1;
        u[j] = problem_.lower[j];
      } else if (problem_.upper[j] - u[j] <= snap_tolerance * range) {
        side[static_cast<std::size_t>(j)] = 1;
        u[j] = problem_.upper[j];
      }
    }
    *changes = 0;
    std::vector<int> free;
    Eigen::VectorXd target;
    for (;;) {
      free.clear();
      for (int j = 0; j < n_; ++j) {
        if (movable_[static_cast<std::size_t>(j)] && side[static_cast<std::size_t>(j)] == 0) free.push_back(j);
      }
      bool at_subproblem_optimum = true;
      if (!free.empty()) {
        // The subproblem optimum u_F* with the rest fixed where they are.
        const int k = static_cast<int>(free.size());
        Eigen::MatrixXd JF(m_ + n_, k);
        Eigen::VectorXd rhs = b_ - J_ * u;
        for (int c = 0; c < k; ++c) {
          JF.col(c) = J_.col(free[static_cast<std::size_t>(c)]);
          rhs += JF.col(c) * u[free[static_cast<std::size_t>(c)]];
        }
        target = Eigen::ColPivHouseholderQR<Eigen::MatrixXd>(JF).solve(rhs);
        if (!target.allFinite()) return false;
        // Ratio test: the largest step toward u_F* that stays in the box.
        double alpha = 1.0;
        int blocking = -1, blocking_side = 0;
        for (int c = 0; c < k; ++c) {
          const int j = free[static_cast<std::size_t>(c)];
          const double step = target[c] - u[j];
          if (step < 0.0 && u[j] + step < problem_.lower[j]) {
            const double a = (problem_.lower[j] - u[j]) / step;
            if (a < alpha) alpha = a, blocking = j, blocking_side = -1;
          } else if (step > 0.0 && u[j] + step > problem_.upper[j]) {
            const double a = (problem_.upper[j] - u[j]) / step;
            if (a < alpha) alpha = a, blocking = j, blocking_side = 1;
          }
        }
        for (int c = 0; c < k; ++c) {
          const int j = free[static_cast<std::size_t>(c)];
          u[j] = std::clamp(u[j] + alpha * (target[c] - u[j]), problem_.lower[j], problem_.upper[j]);
        }
        if (blocking >= 0) {
          side[static_cast<std::size_t>(blocking)] = blocking_side;
          u[blocking] = blocking_side < 0 ? problem_.lower[blocking] : problem_.upper[blocking];
          at_subproblem_optimum = false;
        }
      }
      if (at_subproblem_optimum) {
        // KKT signs of the bounds held: release the worst, or stop.
        const Eigen::VectorXd g = 2.0 * J_.transpose() * (J_ * u - b_);
        int worst = -1;
        double worst_violation = 0.0;
        for (int j = 0; j < n_; ++j) {
          const int s = side[static_cast<std::size_t>(j)];
          if (s == 0 || !movable_[static_cast<std::size_t>(j)]) continue;
          // s·g_j > 0 means moving u_j into the box lowers the objective.
          const double violation = s * g[j] / (curvature_[j] * (problem_.upper[j] - problem_.lower[j]));
          if (violation > sign_tolerance && violation > worst_violation) worst = j, worst_violation = violation;
        }
        if (worst < 0) return true;
        side[static_cast<std::size_t>(worst)] = 0;
      }
      if (++*changes > max_changes) return false;
    }
  }

 private:
  const EffectiveProblem& problem_;
  const int m_, n_;
  Eigen::MatrixXd J_;
  Eigen::VectorXd b_, curvature_;
  std::vector<bool> movable_;
};

}  // namespace

std::string_view CeresWlsAllocator::summary() const noexcept {
  return "WLS as bounded least squares in Ceres, then an active-set polish in Eigen from Ceres' bounds (reference; allocates)";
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
      actuator_weight[j] = immobile ? 1.0 : 1.0 / std::sqrt(problem.inverse_weight[j]);  // W^½
      if (immobile || problem.lower[j] == problem.upper[j]) held.push_back(j);
    }
    ceres_bridge::LeastSquares least_squares;
    least_squares.axes = problem.axes();
    least_squares.actuators = n;
    least_squares.B = problem.B.data();
    least_squares.tau = problem.tau.data();
    least_squares.demand_weight = problem.demand_weight.data();
    least_squares.gamma = problem.gamma;
    least_squares.preferred = problem.preferred.data();
    least_squares.root_weight = actuator_weight.data();
    least_squares.lower = problem.lower.data();
    least_squares.upper = problem.upper.data();
    least_squares.held = held.data();
    least_squares.held_count = static_cast<int>(held.size());
    least_squares.function_tolerance = options_.function_tolerance;
    least_squares.gradient_tolerance = options_.gradient_tolerance;
    least_squares.parameter_tolerance = options_.parameter_tolerance;
    least_squares.max_iterations = options_.max_iterations;
    const ceres_bridge::Outcome outcome = ceres_bridge::SolveBoundedLeastSquares(least_squares, u.data());
    if (!outcome.solved) {
      solution->SetMessage("ceres: %s", outcome.message);
      solution->u = Eigen::Map<const Eigen::VectorXd>(u.data(), n);
      return Status::kNumericalFailure;
    }
    solution->iterations = outcome.iterations;
    solution->u = Eigen::Map<const Eigen::VectorXd>(u.data(), n);
    if (!solution->u.allFinite()) {
      solution->SetMessage("ceres: %s", outcome.message);
      return Status::kNumericalFailure;
    }
    for (int j = 0; j < n; ++j) {
      solution->u[j] = std::clamp(solution->u[j], problem.lower[j], problem.upper[j]);
    }
    const char* termination = outcome.termination;
    if (!options_.polish) {
      solution->SetMessage("ceres: %s", termination);
      // A stalled or capped run still leaves its last accepted, feasible iterate.
      if (!outcome.converged) return Status::kMaxIterations;
      return DemandMet(problem, solution->u, options_.demand_tolerance) ? Status::kExact : Status::kBestEffort;
    }
    // Ceres' CONVERGENCE is not trusted on its own here: with the tolerances at 0 it still
    // reports it when the projected step is exactly zero at a wrong vertex (parameter tolerance)
    // or the candidate's cost is bit-identical (function tolerance); on the agreement set that
    // was 1058 of the 1068 wrong answers under LM. The polish checks the KKT conditions itself.
    int changes = 0;
    const bool optimal = Polish(problem, actuator_weight, held)
                             .Run(solution->u, options_.snap_tolerance, options_.sign_tolerance,
                                  options_.max_polish_changes >= 0 ? options_.max_polish_changes : 3 * n + 10, &changes);
    solution->SetMessage("ceres: %s, then %d active-set changes in the Eigen polish%s", termination, changes,
                         optimal ? "" : " (KKT not reached)");
    if (!optimal) return Status::kMaxIterations;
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
