// An independent oracle for the exact allocators, written for the tests and sharing no code
// with them: enumerate every working set (each actuator free, at its lower or at its upper
// bound), solve that subproblem in long double, keep the feasible candidate of least objective.
// The optimum's own working set is among those enumerated, and every feasible candidate's
// objective is ≥ the optimum's, so the least one is the optimum. 3ⁿ subproblems: n ≤ 7.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <optional>

namespace ftalloc::oracle {

using LongMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using LongVector = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

struct OracleProblem {
  Eigen::MatrixXd B;
  Eigen::VectorXd tau, lower, upper, preferred, actuator_weight, demand_weight;
  // n, each f ∈ (0, 1] of a weight-only fault (B unchanged, eq. 32's priority only); empty: healthy.
  Eigen::VectorXd effectiveness;
  double gamma = 1e6;
};

// The effort weight of every problem class, from the formula: W_j = w_u,j² · exp(1/f_j − 1)
// (eq. 32's fault priority multiplying the quadratic weight; 1 when healthy).
inline LongVector EffortWeight(const OracleProblem& p) {
  LongVector w = p.actuator_weight.cast<long double>().cwiseAbs2();
  for (Eigen::Index j = 0; j < p.effectiveness.size(); ++j) {
    w[j] *= std::exp(1.0L / static_cast<long double>(p.effectiveness[j]) - 1.0L);
  }
  return w;
}

struct OracleAnswer {
  Eigen::VectorXd u;
  long double objective = std::numeric_limits<long double>::infinity();
};

// x = K⁻¹ rhs by full-pivoting LU in long double, then iterative refinement (residuals in long
// double): on the near-singular subproblems of the ill-conditioned families (cond(K) up to
// cond(B)² ≈ 1e14) one solve is accurate to only ~1e-5; refinement converges while
// cond(K)·ε_long < 1 (ε_long ≈ 1e-19).
inline LongVector RefinedSolve(const LongMatrix& K, const LongVector& rhs) {
  const Eigen::FullPivLU<LongMatrix> lu(K);
  LongVector x = lu.solve(rhs);
  for (int step = 0; step < 4; ++step) {
    const LongVector correction = lu.solve(LongVector(rhs - K * x));
    if (!correction.allFinite()) break;
    x += correction;
  }
  return x;
}

// Calls visit(state) for every state ∈ {0 free, 1 lower, 2 upper}ⁿ.
template <typename Visit>
void ForEachWorkingSet(int n, Visit visit) {
  std::vector<int> state(static_cast<std::size_t>(n), 0);
  while (true) {
    visit(state);
    int j = 0;
    while (j < n && state[j] == 2) state[j++] = 0;
    if (j == n) return;
    ++state[j];
  }
}

// u at the bounds the working set holds (0 where free, for now); free = the free actuators.
inline void HoldAtBounds(const OracleProblem& p, const std::vector<int>& state, LongVector& u, std::vector<int>& free) {
  for (int j = 0; j < static_cast<int>(state.size()); ++j) {
    if (state[j] == 0) free.push_back(j);
    u[j] = state[j] == 1 ? p.lower[j] : state[j] == 2 ? p.upper[j] : 0.0L;
  }
}

// WLS: min (u − u_p)ᵀW(u − u_p) + γ‖W_v(Bu − τ)‖² over the box, W = EffortWeight(p).
inline OracleAnswer SolveWls(const OracleProblem& p) {
  const int m = static_cast<int>(p.B.rows()), n = static_cast<int>(p.B.cols());
  const LongMatrix B = p.B.cast<long double>();
  const LongVector tau = p.tau.cast<long double>(), up = p.preferred.cast<long double>();
  const LongVector w = EffortWeight(p);
  const LongVector gv2 = (static_cast<long double>(p.gamma) * p.demand_weight.cast<long double>().cwiseAbs2());
  OracleAnswer best;
  ForEachWorkingSet(n, [&](const std::vector<int>& state) {
    LongVector u(n);
    std::vector<int> free;
    HoldAtBounds(p, state, u, free);
    const int k = static_cast<int>(free.size());
    if (k > 0) {
      // (W_F + B_Fᵀ Γ B_F) u_F = W_F u_p,F + B_Fᵀ Γ (τ − B_X u_X)
      LongVector rest = tau - B * u;
      LongMatrix H(k, k);
      LongVector rhs(k);
      for (int a = 0; a < k; ++a) {
        for (int b = 0; b < k; ++b) H(a, b) = (B.col(free[a]).array() * gv2.array() * B.col(free[b]).array()).sum();
        H(a, a) += w[free[a]];
        rhs[a] = w[free[a]] * up[free[a]] + (B.col(free[a]).array() * gv2.array() * rest.array()).sum();
      }
      const LongVector x = RefinedSolve(H, rhs);
      for (int a = 0; a < k; ++a) {
        const int j = free[a];
        const long double slack = 1e-12L * (1.0L + std::abs(static_cast<long double>(p.upper[j] - p.lower[j])));
        if (x[a] < p.lower[j] - slack || x[a] > p.upper[j] + slack) return;  // infeasible
        u[j] = std::min<long double>(std::max<long double>(x[a], p.lower[j]), p.upper[j]);
      }
    }
    const long double objective = (w.array() * (u - up).array().square()).sum() +
                                  (gv2.array() * (B * u - tau).array().square()).sum();
    if (objective < best.objective) {
      best.objective = objective;
      best.u = u.cast<double>();
    }
    (void)m;
  });
  return best;
}

// MIN-NORM: min ½(u − u_p)ᵀW(u − u_p) s.t. Bu = τ and the box, W = EffortWeight(p); nullopt when no working set
// gives a feasible point (τ unattainable).
inline std::optional<OracleAnswer> SolveMinNorm(const OracleProblem& p) {
  const int m = static_cast<int>(p.B.rows()), n = static_cast<int>(p.B.cols());
  const LongMatrix B = p.B.cast<long double>();
  const LongVector tau = p.tau.cast<long double>(), up = p.preferred.cast<long double>();
  const LongVector w = EffortWeight(p);
  const long double scale = p.tau.lpNorm<Eigen::Infinity>() + p.B.cwiseAbs().maxCoeff() *
                            std::max(p.lower.cwiseAbs().maxCoeff(), p.upper.cwiseAbs().maxCoeff()) * n;
  OracleAnswer best;
  ForEachWorkingSet(n, [&](const std::vector<int>& state) {
    LongVector u(n);
    std::vector<int> free;
    HoldAtBounds(p, state, u, free);
    const int k = static_cast<int>(free.size());
    const LongVector rest = tau - B * u;
    if (k > 0) {
      // The equality-constrained subproblem min ½‖z‖² s.t. A z = r with z = W_F^½(u_F − u_p,F),
      // A = B_F W_F^-½ and r = τ − B_X u_X − B_F u_p,F: z = A⁺r, by a two-sided Jacobi SVD in
      // long double (singular values below 1e-12 of the largest are dropped: the exactly
      // rank-deficient family's rounding). Its condition is cond(A) ≤ 1e8 on the families, so z
      // is accurate to ε_long·cond(A) ≈ 1e-11 relative, the rounding of r in long double (a
      // refinement with that r gains nothing); the properties ask 1e-8. The KKT matrix
      // [W_F B_Fᵀ; B_F 0] this oracle factored before squares that condition: at
      // cond(B_F) = 1e8 its refined LU left a residual 1e-11 of the optimum's working set and
      // rejected it (seed 7 × 20 000: the oracle answered 0.0115 where the optimum is 0.00239).
      LongMatrix A(m, k);
      LongVector r = rest;
      for (int a = 0; a < k; ++a) {
        const int j = free[a];
        A.col(a) = B.col(j) / std::sqrt(w[j]);
        r -= B.col(j) * up[j];
      }
      const Eigen::JacobiSVD<LongMatrix> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
      const LongVector& sigma = svd.singularValues();
      LongVector z = LongVector::Zero(k);
      for (Eigen::Index i = 0; i < sigma.size(); ++i) {
        if (!(sigma[i] > 1e-12L * sigma[0])) break;
        z += svd.matrixV().col(i) * (svd.matrixU().col(i).dot(r) / sigma[i]);
      }
      LongVector x(k);
      for (int a = 0; a < k; ++a) x[a] = up[free[a]] + z[a] / std::sqrt(w[free[a]]);
      // The equality B_F u_F = τ − B_X u_X must hold to long-double rounding (ε ≈ 1e-19), on
      // its own scale: a looser test admits points off the feasible set by residual/σ_min —
      // 1e-3 of the range at cond 1e8.
      LongVector equality = -rest;
      long double size = rest.norm();
      for (int a = 0; a < k; ++a) {
        equality += B.col(free[a]) * x[a];
        size += B.col(free[a]).norm() * std::abs(x[a]);
      }
      if (!(equality.norm() <= 1e-15L * size)) return;  // inconsistent
      for (int a = 0; a < k; ++a) {
        const int j = free[a];
        const long double slack = 1e-12L * (1.0L + std::abs(static_cast<long double>(p.upper[j] - p.lower[j])));
        if (x[a] < p.lower[j] - slack || x[a] > p.upper[j] + slack) return;
        u[j] = std::min<long double>(std::max<long double>(x[a], p.lower[j]), p.upper[j]);
      }
    }
    if ((B * u - tau).lpNorm<Eigen::Infinity>() > 1e-10L * scale) return;  // misses τ
    const long double objective = 0.5L * (w.array() * (u - up).array().square()).sum();
    if (objective < best.objective) {
      best.objective = objective;
      best.u = u.cast<double>();
    }
  });
  if (!std::isfinite(static_cast<double>(best.objective))) return std::nullopt;
  return best;
}

}  // namespace ftalloc::oracle
