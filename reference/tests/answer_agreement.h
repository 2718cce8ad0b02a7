// Whether two answers to one problem agree as the allocators' declared tolerances say they
// must: a warm allocator and a fresh cold instance of it, or a float allocator and its double
// twin. Each exact problem class (WLS, MIN-NORM, SLS) has one optimum; an answer within its
// allocator's tolerances of it makes two answers agree to the sum of the two:
//  - status: the same, unless both demand misses lie within 1024 ε of the exactness threshold;
//  - τ achieved: ‖W_v B(u_a − u_b)‖∞ ≤ (tol_a + tol_b)·force_scale·max w_v;
//  - commands, actuator by actuator: |u_a,j − u_b,j| ≤ Σ_i |P_ji| Δτ_i + (r_a + r_b)(ū_j − u̲_j),
//    P = D_F^½(B_F D_F^½)⁺ over the actuators F inside their box in an answer (the larger of the
//    two answers' rows), Δτ the τ_achieved tolerance above plus each solve's rounding, 1024 ε of
//    the force scale: how far two answers that each meet their tolerances can sit apart
//    (MIN-NORM's sensitivity to τ; WLS's tends to it as γ grows), and r = 4ε plus WLS's effort
//    resolution.
// max-iterations, invalid-input or numerical-failure on one side only is a disagreement.
#pragma once

#include <Eigen/Core>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "ftalloc/allocator.h"
#include "box_active_set.h"
#include "ftalloc/effective_problem_builder.h"
#include "float_tolerance.h"
#include "random_problems.h"

namespace ftalloc::reference {

struct NamedAnswer {
  const char* who;  // for the log: "warm", "cold", "double twin"
  const AllocatorTraits& traits;
  const Solution& solution;
};

// ‖W_v(B_model u − τ)‖∞ / (force_scale·max w_v): the miss on the scale of DemandMet().
inline double RelativeMiss(const Problem& p, const EffectiveProblem& e, const Eigen::VectorXd& u) {
  const Eigen::VectorXd weight = p.demand_weight.size() == 0 ? Eigen::VectorXd::Ones(p.axes()) : p.demand_weight;
  return weight.cwiseProduct(test::ModelB(p) * u - p.tau).lpNorm<Eigen::Infinity>() /
         (e.force_scale * weight.maxCoeff());
}

// WLS's effort resolution, relative to the range (BoxActiveSetOptions::effort_resolution):
// below it λ's rounding may leave the split along B's null space, which the effort polish
// does not refine further. 0 for the other classes.
inline double WlsEffortResolution(ProblemClass solves, const AllocatorTraits& traits) {
  if (solves != ProblemClass::kWls) return 0.0;
  return traits.epsilon > 1e-10 ? BoxActiveSetOptionsFor<float>().effort_resolution
                                : BoxActiveSetOptionsFor<double>().effort_resolution;
}

inline bool Usable(Status status) { return status == Status::kExact || status == Status::kBestEffort; }

// The actuators strictly inside their box at `u` (F), P = D_F^½(B_F D_F^½)⁺ (row k for F[k],
// σ below 1e-10 σ_max dropped: an axis F does not reach) and the κ of B_F D_F^½.
struct FreeSensitivity {
  std::vector<int> free;
  Eigen::MatrixXd pseudo_inverse;
  double condition = 1.0;
};

inline FreeSensitivity SensitivityOfFreeCommands(const EffectiveProblem& e, const Eigen::VectorXd& u) {
  FreeSensitivity s;
  for (int j = 0; j < e.actuators(); ++j) {
    if (e.free[j] && e.inverse_weight[j] > 0.0 && u[j] > e.lower[j] && u[j] < e.upper[j]) s.free.push_back(j);
  }
  if (s.free.empty()) return s;
  const Eigen::Index count = static_cast<Eigen::Index>(s.free.size());
  Eigen::MatrixXd A(e.axes(), count);
  Eigen::VectorXd root(count);
  for (Eigen::Index k = 0; k < count; ++k) {
    root[k] = std::sqrt(e.inverse_weight[s.free[k]]);
    A.col(k) = e.B.col(s.free[k]) * root[k];
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd sigma = svd.singularValues();
  Eigen::VectorXd inverse = Eigen::VectorXd::Zero(sigma.size());
  for (Eigen::Index i = 0; i < sigma.size(); ++i) {
    if (!(sigma[i] > 1e-10 * sigma[0])) continue;
    inverse[i] = 1.0 / sigma[i];
    s.condition = sigma[0] / sigma[i];
  }
  s.pseudo_inverse = root.asDiagonal() * svd.matrixV() * inverse.asDiagonal() * svd.matrixU().transpose();
  return s;
}

// Whether `a` and `b` answer `p` alike (see above; `solves` is their problem class): "" when
// they do, else what differs. `log` gets the numbers compared.
inline std::string Disagreement(const Problem& p, ProblemClass solves, const NamedAnswer& a, const NamedAnswer& b,
                                std::ostream& log) {
  EffectiveProblemBuilder builder;
  builder.Build(p);
  const EffectiveProblem& e = builder.effective();
  const Status status_a = a.solution.status, status_b = b.solution.status;
  log << "  " << a.who << ": " << ToString(status_a) << ", " << a.solution.iterations << " it, " << a.solution.message()
           << "\n  " << b.who << ": " << ToString(status_b) << ", " << b.solution.iterations << " it, "
           << b.solution.message() << "\n";
  if (!Usable(status_a) || !Usable(status_b)) {
    return status_a == status_b ? "" : "status " + std::string(ToString(status_a)) + " / " + std::string(ToString(status_b));
  }
  const double miss_a = RelativeMiss(p, e, a.solution.u), miss_b = RelativeMiss(p, e, b.solution.u);
  log << "  misses " << miss_a << " / " << miss_b << " of the force scale " << e.force_scale << "\n";
  const double threshold_a = a.traits.demand_tolerance, threshold_b = b.traits.demand_tolerance;
  const double gap = 1024.0 * std::max(a.traits.epsilon, b.traits.epsilon);
  const bool near_threshold = std::abs(miss_a - threshold_a) <= gap && std::abs(miss_b - threshold_b) <= gap;
  if (!near_threshold && status_a != status_b) {
    return "status " + std::string(ToString(status_a)) + " / " + std::string(ToString(status_b));
  }
  if (solves == ProblemClass::kHeuristic) return "";
  const double demand_tolerance = threshold_a + threshold_b;
  const Eigen::VectorXd weight = p.demand_weight.size() == 0 ? Eigen::VectorXd::Ones(p.axes()) : p.demand_weight;
  const double apart = weight.cwiseProduct(test::ModelB(p) * (a.solution.u - b.solution.u)).lpNorm<Eigen::Infinity>();
  log << "  τ achieved apart by " << apart / (e.force_scale * weight.maxCoeff()) << " of the force scale\n";
  if (!(apart <= demand_tolerance * e.force_scale * weight.maxCoeff())) return "τ achieved apart";
  // Commands: the two τ_achieved may differ by Δτ (above), which moves an answer's free
  // actuators F (strictly inside their box) by up to |P| Δτ, P = D_F^½(B_F D_F^½)⁺; each answer
  // rounds at the κ of its own B_F D_F^½. The larger of the two answers' bounds counts.
  Eigen::MatrixXd spread = Eigen::MatrixXd::Zero(p.actuators(), p.axes());  // |P| W_v⁻¹
  double condition = 1.0;  // for the log
  for (const Solution* answer : {&a.solution, &b.solution}) {
    const FreeSensitivity s = SensitivityOfFreeCommands(e, answer->u);
    condition = std::max(condition, s.condition);
    for (std::size_t k = 0; k < s.free.size(); ++k) {
      const Eigen::RowVectorXd row = s.pseudo_inverse.row(static_cast<Eigen::Index>(k)).cwiseAbs().cwiseQuotient(weight.transpose());
      spread.row(s.free[k]) = spread.row(s.free[k]).cwiseMax(row);
    }
  }
  // Each solve's own rounding reaches u_F the same way, from a residual error of about
  // 1024 ε of the force scale (backward stability of the subproblem's factorization).
  // A command itself rounds at a few ε of its range (the float boundary's conversions).
  const double rounding = WlsEffortResolution(solves, a.traits) + WlsEffortResolution(solves, b.traits) +
                          4.0 * (a.traits.epsilon + b.traits.epsilon);
  const double demand_apart =
      (demand_tolerance + 1024.0 * (a.traits.epsilon + b.traits.epsilon)) * e.force_scale * weight.maxCoeff();
  for (int j = 0; j < p.actuators(); ++j) {
    const double range = e.upper[j] - e.lower[j];
    if (!e.free[j] || !(range > 0.0)) continue;
    const double allowed = rounding * range + spread.row(j).sum() * demand_apart;
    const double difference = std::abs(a.solution.u[j] - b.solution.u[j]);
    if (!(difference <= allowed)) {
      std::ostringstream why;
      why << "u[" << j << "]: " << a.solution.u[j] << " / " << b.solution.u[j] << ", range " << range << ", κ_F "
          << condition << ", allowed " << allowed;
      return why.str();
    }
  }
  return "";
}

}  // namespace ftalloc::reference
