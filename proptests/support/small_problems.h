// Small problems for the long-double oracle (oracle.h, n ≤ 7): dimensions first, B dense or,
// with `families`, rank-deficient (rank m − 1) or ill-conditioned (cond up to 1e8); non-unit
// actuator and demand weights, a preferred command and weight-only faults (eq. 32's priority
// in the effort weight, B unchanged) in some of the cases.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "ftalloc/problem.h"
#include "generators.h"
#include "oracle.h"
#include "random_problems.h"

namespace ftalloc::proptest {

inline oracle::OracleProblem GenerateSmallProblem(bool families) {
  oracle::OracleProblem p;
  const int m = *rc::gen::inRange(1, 5);  // dimensions: size-scaled
  const int n = *rc::gen::inRange(m, 8);
  switch (families ? Pick(0, 4) : 3) {
    case 0:
      p.B = internal::RankDeficientMatrix(m, n, m - 1);
      break;
    case 1: {
      const int decades = Pick(0, 9);
      Eigen::VectorXd sigma(m);
      for (int i = 0; i < m; ++i) sigma[i] = std::pow(10.0, -decades * (m == 1 ? 0.0 : double(i) / (m - 1)));
      p.B = internal::Orthonormal(m, m) * sigma.asDiagonal() * internal::Orthonormal(n, m).transpose();
      break;
    }
    default: p.B = internal::DenseMatrix(m, n); break;
  }
  p.lower.resize(n);
  p.upper.resize(n);
  p.preferred = Eigen::VectorXd::Zero(n);
  p.actuator_weight = Eigen::VectorXd::Ones(n);
  p.demand_weight = Eigen::VectorXd::Ones(m);
  for (int j = 0; j < n; ++j) {
    p.lower[j] = -Number(0.0, 1.0);
    p.upper[j] = Number(0.1, 1.5);
    if (Pick(0, 4) == 0) p.lower[j] = Number(0.0, 0.5) * p.upper[j];  // push only
  }
  if (Pick(0, 2) == 1) {
    for (int j = 0; j < n; ++j) p.actuator_weight[j] = Number(0.2, 5.0);
    for (int i = 0; i < m; ++i) p.demand_weight[i] = Number(0.5, 2.0);
  }
  if (Pick(0, 2) == 1) {
    for (int j = 0; j < n; ++j) p.preferred[j] = Number(-0.5, 0.5);
  }
  p.gamma = *rc::gen::element(1e2, 1e4, 1e6);
  if (Pick(0, 2) == 1) {  // weight-only faults: priorities up to exp(4) = 55
    p.effectiveness.resize(n);
    for (int j = 0; j < n; ++j) p.effectiveness[j] = *rc::gen::element(1.0, 0.8, 0.5, 0.3, 0.2);
  }
  return p;
}

inline void SetDemand(oracle::OracleProblem& p, bool attainable) {
  Eigen::VectorXd u(p.B.cols());
  for (int j = 0; j < u.size(); ++j) u[j] = Number(p.lower[j], p.upper[j]);
  p.tau = p.B * u;
  if (!attainable) {
    for (int i = 0; i < p.tau.size(); ++i) p.tau[i] = Number(-6.0, 6.0);
  }
}

inline Problem ToProblem(const oracle::OracleProblem& p) {
  Problem q;
  if (p.effectiveness.size() != 0) {
    q.fault_model = FaultModel::kWeightOnly;
    for (Eigen::Index j = 0; j < p.effectiveness.size(); ++j) q.health.push_back({.effectiveness = p.effectiveness[j]});
  }
  q.B = p.B;
  q.tau = p.tau;
  q.lower = p.lower;
  q.upper = p.upper;
  q.preferred = p.preferred;
  q.actuator_weight = p.actuator_weight;
  q.demand_weight = p.demand_weight;
  q.gamma = p.gamma;
  return q;
}

// W of every problem class (oracle.h): w_u² exp(1/f − 1).
inline Eigen::VectorXd EffortWeightInDouble(const oracle::OracleProblem& p) { return oracle::EffortWeight(p).cast<double>(); }

// WLS's objective at u, (u − u_p)ᵀW(u − u_p) + γ‖W_v(Bu − τ)‖².
inline double WlsObjective(const oracle::OracleProblem& p, const Eigen::VectorXd& u) {
  return EffortWeightInDouble(p).cwiseProduct((u - p.preferred).cwiseAbs2()).sum() +
         p.gamma * p.demand_weight.cwiseProduct(p.B * u - p.tau).squaredNorm();
}

// The magnitude the objectives are compared against: the cost of the largest command plus
// the cost of ignoring the demand.
inline double WlsScale(const oracle::OracleProblem& p) {
  const Eigen::VectorXd reach = p.lower.cwiseAbs().cwiseMax(p.upper.cwiseAbs()) + p.preferred.cwiseAbs();
  return EffortWeightInDouble(p).cwiseProduct(reach.cwiseAbs2()).sum() +
         p.gamma * p.demand_weight.cwiseProduct(p.tau).squaredNorm() + 1e-300;
}

}  // namespace ftalloc::proptest
