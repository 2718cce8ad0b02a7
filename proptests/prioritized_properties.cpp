// The prioritized allocator against an oracle that solves the lexicographic problem stage by
// stage in long double (each stage by enumerating working sets, as oracle.h does), and PX4's
// sequential desaturation on a quadrotor X.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "counterexample.h"
#include "ftalloc/reference/all_allocators.h"
#include "generators.h"
#include "oracle.h"
#include "prioritized_allocator.h"
#include "px4_sequential_desaturation.h"
#include "small_problems.h"

namespace ftalloc::proptest {
namespace {

using oracle::LongMatrix;
using oracle::LongVector;

// x = M⁺ r by a Jacobi SVD in long double, singular values below 1e-12 of the largest dropped;
// `null_space` (if given) receives the right singular vectors of the dropped directions.
LongVector PseudoSolve(const LongMatrix& M, const LongVector& r, LongMatrix* null_space = nullptr) {
  const Eigen::JacobiSVD<LongMatrix> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const LongVector& sigma = svd.singularValues();
  LongVector x = LongVector::Zero(M.cols());
  Eigen::Index rank = 0;
  for (; rank < sigma.size(); ++rank) {
    if (!(sigma[rank] > 1e-12L * sigma[0])) break;
    x += svd.matrixV().col(rank) * (svd.matrixU().col(rank).dot(r) / sigma[rank]);
  }
  if (null_space != nullptr) *null_space = svd.matrixV().rightCols(M.cols() - rank);
  return x;
}

// min ‖A u − b‖² s.t. E u = e and the box: on each working set, the equality's least-norm point
// plus the least-squares step in its null space; the feasible candidate of least objective.
// The optimum lies on a face where that candidate is unique, so it is among those enumerated.
std::optional<LongVector> ConstrainedLeastSquares(const oracle::OracleProblem& p, const LongMatrix& E,
                                                  const LongVector& e, const LongMatrix& A, const LongVector& b) {
  const int n = static_cast<int>(p.B.cols());
  long double best_objective = std::numeric_limits<long double>::infinity();
  std::optional<LongVector> best;
  oracle::ForEachWorkingSet(n, [&](const std::vector<int>& state) {
    LongVector u(n);
    std::vector<int> free;
    oracle::HoldAtBounds(p, state, u, free);
    const int k = static_cast<int>(free.size());
    LongMatrix E_free(E.rows(), k), A_free(A.rows(), k);
    for (int a = 0; a < k; ++a) {
      E_free.col(a) = E.col(free[a]);
      A_free.col(a) = A.col(free[a]);
    }
    const LongVector e_rest = e - E * u, b_rest = b - A * u;
    LongVector x = LongVector::Zero(k);
    LongMatrix null_space = LongMatrix::Identity(k, k);
    if (E.rows() > 0 && k > 0) x = PseudoSolve(E_free, e_rest, &null_space);
    const long double size = e_rest.norm() + (E_free.cwiseAbs() * x.cwiseAbs()).norm() + 1e-30L;
    if (!((E_free * x - e_rest).norm() <= 1e-14L * size)) return;  // the equality is inconsistent here
    if (null_space.cols() > 0 && k > 0) {
      x += null_space * PseudoSolve(A_free * null_space, b_rest - A_free * x);
    }
    for (int a = 0; a < k; ++a) {
      const int j = free[a];
      const long double slack = 1e-12L * (1.0L + std::abs(static_cast<long double>(p.upper[j] - p.lower[j])));
      if (x[a] < p.lower[j] - slack || x[a] > p.upper[j] + slack) return;
      u[j] = std::min<long double>(std::max<long double>(x[a], p.lower[j]), p.upper[j]);
    }
    const long double objective = (A * u - b).squaredNorm();
    if (objective < best_objective) {
      best_objective = objective;
      best = u;
    }
  });
  return best;
}

// The lexicographic answer: group by group min ‖W_v,g(B_g u − τ_g)‖ with the groups above held
// at what they achieved, then min (u − u_p)ᵀW(u − u_p) with every row held.
std::optional<LongVector> LexicographicOracle(const oracle::OracleProblem& p, const std::vector<std::vector<int>>& groups) {
  const int n = static_cast<int>(p.B.cols());
  const LongMatrix B = p.B.cast<long double>();
  LongMatrix E(0, n);
  LongVector e(0), u;
  for (const std::vector<int>& group : groups) {
    LongMatrix A(group.size(), n);
    LongVector b(group.size());
    for (std::size_t r = 0; r < group.size(); ++r) {
      A.row(r) = B.row(group[r]) * static_cast<long double>(p.demand_weight[group[r]]);
      b[r] = static_cast<long double>(p.tau[group[r]]) * static_cast<long double>(p.demand_weight[group[r]]);
    }
    const std::optional<LongVector> stage = ConstrainedLeastSquares(p, E, e, A, b);
    if (!stage) return std::nullopt;
    u = *stage;
    LongMatrix held(E.rows() + A.rows(), n);
    held << E, B(group, Eigen::all);
    E = held;
    e = E * u;
  }
  const LongVector root_weight = oracle::EffortWeight(p).cwiseSqrt();
  return ConstrainedLeastSquares(p, E, e, LongMatrix(root_weight.asDiagonal()),
                                 root_weight.cwiseProduct(p.preferred.cast<long double>()));
}

// A small problem (m ≤ 4, n ≤ 5: 3⁵ working sets per stage, cond(B) ≤ 1e3) with weights, a
// preferred command and weight-only faults, as GenerateSmallProblem makes them.
oracle::OracleProblem SmallPrioritizedProblem() {
  oracle::OracleProblem p = GenerateSmallProblem(false);
  const int m = std::min<int>(static_cast<int>(p.B.rows()), 4), n = std::min<int>(static_cast<int>(p.B.cols()), 5);
  p.B = p.B.topLeftCorner(m, n).eval();
  p.lower = p.lower.head(n).eval();
  p.upper = p.upper.head(n).eval();
  p.preferred = p.preferred.head(n).eval();
  p.actuator_weight = p.actuator_weight.head(n).eval();
  p.demand_weight = p.demand_weight.head(m).eval();
  if (p.effectiveness.size() != 0) p.effectiveness = p.effectiveness.head(n).eval();
  if (m == 1) {  // at least two axes, so that there are two groups
    p.B.conservativeResize(2, n);
    p.B.row(1) = internal::DenseMatrix(1, n);
    p.demand_weight = Eigen::VectorXd::Ones(2);
  }
  SetDemand(p, Pick(0, 3) == 0);
  // Compared where the answer is well determined: the allocators meet τ to 1e-9 of the force
  // scale, which moves u (and the effort) by that times cond(B).
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(p.B).singularValues();
  RC_PRE(sigma[sigma.size() - 1] > 1e-3 * sigma[0]);
  return p;
}

std::vector<std::vector<int>> GroupsOf(const std::vector<int>& levels) {
  std::vector<std::vector<int>> groups;
  for (int level = 0; level <= *std::max_element(levels.begin(), levels.end()); ++level) {
    std::vector<int> group;
    for (int i = 0; i < static_cast<int>(levels.size()); ++i) {
      if (levels[i] == level) group.push_back(i);
    }
    if (!group.empty()) groups.push_back(group);
  }
  return groups;
}

// Each group's achieved τ equals the oracle's to 1e-7 of the force scale, and the effort is not
// larger than the oracle's beyond 1e-7 of the effort of the largest command plus what the τ
// difference can buy.
void CheckAgainstOracle(const oracle::OracleProblem& p, const std::vector<std::vector<int>>& groups,
                        const Solution& s) {
  const std::optional<LongVector> expected = LexicographicOracle(p, groups);
  RC_ASSERT(expected.has_value());
  const Eigen::VectorXd u = expected->cast<double>();
  const Eigen::VectorXd reach = p.lower.cwiseAbs().cwiseMax(p.upper.cwiseAbs());
  const double force_scale = p.tau.lpNorm<Eigen::Infinity>() + (p.B.cwiseAbs() * reach).maxCoeff();
  const Eigen::VectorXd oracle_tau = p.B * u, allocator_tau = p.B * s.u;
  for (const std::vector<int>& group : groups) {
    for (const int i : group) RC_ASSERT(std::abs(allocator_tau[i] - oracle_tau[i]) <= 1e-7 * force_scale);
  }
  const Eigen::VectorXd w = EffortWeightInDouble(p);
  const double effort = w.cwiseProduct((s.u - p.preferred).cwiseAbs2()).sum();
  const double oracle_effort = w.cwiseProduct((u - p.preferred).cwiseAbs2()).sum();
  const double effort_scale = w.cwiseProduct((reach + p.preferred.cwiseAbs()).cwiseAbs2()).sum();
  // The effort the τ difference alone can buy, to first order: 2‖W(u − u_p)‖·‖B⁺‖·‖Δτ‖.
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(p.B).singularValues();
  const double bought = 2.0 * w.cwiseProduct(u - p.preferred).norm() * (allocator_tau - oracle_tau).norm() /
                        sigma[sigma.size() - 1];
  RC_LOG() << "tau apart " << (allocator_tau - oracle_tau).lpNorm<Eigen::Infinity>() / force_scale << " of the force scale; "
           << "effort " << effort << ", oracle's " << oracle_effort << " (" << effort - oracle_effort << ")" << ", scale " << effort_scale << "; "
           << ToString(s.status) << " (" << s.message() << ")\n";
  RC_ASSERT(effort <= oracle_effort + 1e-7 * effort_scale + bought);
  RC_CLASSIFY(s.status == Status::kBestEffort, "unattainable");
  RC_CLASSIFY(groups.size() > 1, "several groups");
}

FTALLOC_PROPERTY(PrioritizedAllocation, MeetsEachGroupAsTheLexicographicOracle) {
  const oracle::OracleProblem p = SmallPrioritizedProblem();
  const Problem problem = ToProblem(p);
  Keep(problem);
  std::vector<int> levels(static_cast<std::size_t>(p.B.rows()));
  for (int& level : levels) level = Pick(0, 3);
  PrioritizedOptions options;
  options.axis_priority = levels;
  PrioritizedAllocator allocator(WarmStart::kCold, options);
  Solution s;
  RC_ASSERT(allocator.allocate(problem, &s) != Status::kInvalidInput);
  RC_ASSERT(s.IsUsable());
  for (int j = 0; j < s.u.size(); ++j) RC_ASSERT(s.u[j] >= p.lower[j] && s.u[j] <= p.upper[j]);
  CheckAgainstOracle(p, GroupsOf(levels), s);
}

FTALLOC_PROPERTY(PrioritizedAllocation, WarmStartMeetsTheOracleOnTheNextDemand) {
  oracle::OracleProblem p = SmallPrioritizedProblem();
  std::vector<int> levels(static_cast<std::size_t>(p.B.rows()));
  for (int& level : levels) level = Pick(0, 3);
  PrioritizedOptions options;
  options.axis_priority = levels;
  PrioritizedAllocator allocator(WarmStart::kWarm, options);
  Solution s;
  Keep(ToProblem(p));
  allocator.allocate(ToProblem(p), &s);
  SetDemand(p, Pick(0, 3) == 0);  // the next cycle's demand, from the previous answer
  Keep(ToProblem(p));
  RC_ASSERT(allocator.allocate(ToProblem(p), &s) != Status::kInvalidInput);
  CheckAgainstOracle(p, GroupsOf(levels), s);
}

FTALLOC_PROPERTY(PrioritizedAllocation, YawLastMeetsTheOracleWithTheLastAxisLast) {
  const oracle::OracleProblem p = SmallPrioritizedProblem();
  const Problem problem = ToProblem(p);
  Keep(problem);
  std::vector<int> levels(static_cast<std::size_t>(p.B.rows()), 0);
  if (levels.size() >= 3) levels.back() = 1;
  auto allocator = reference::AllAllocators().Create("prioritized-yaw-last");
  Solution s;
  allocator->allocate(problem, &s);
  RC_ASSERT(s.IsUsable());
  CheckAgainstOracle(p, GroupsOf(levels), s);
}

FTALLOC_PROPERTY(PrioritizedAllocation, OneGroupIsTheSlsAnswerBitForBit) {
  const oracle::OracleProblem p = GenerateSmallProblem(true);
  oracle::OracleProblem q = p;
  SetDemand(q, Pick(0, 2) == 1);
  Keep(ToProblem(q));
  Solution expected, actual;
  reference::AllAllocators().Create("active-set-sls")->allocate(ToProblem(q), &expected);
  reference::AllAllocators().Create("prioritized-allocation")->allocate(ToProblem(q), &actual);
  RC_ASSERT(actual.status == expected.status);
  RC_ASSERT(actual.u == expected.u);
}

TEST(PrioritizedAllocation, RejectsPrioritiesOfTheWrongLength) {
  PrioritizedOptions options;
  options.axis_priority = {0, 1};
  PrioritizedAllocator allocator(WarmStart::kCold, options);
  Problem problem;
  problem.B = Eigen::MatrixXd::Identity(3, 3);
  problem.tau = Eigen::VectorXd::Ones(3);
  problem.lower = -Eigen::VectorXd::Ones(3);
  problem.upper = Eigen::VectorXd::Ones(3);
  Solution s;
  EXPECT_EQ(allocator.allocate(problem, &s), Status::kInvalidInput);
}

// Quadrotor X, axes Z K M N (Z down: a rotor's thrust is −Z), rotors 0…1 of full thrust; yaw by
// reaction torque, ±0.05 per rotor.
Problem QuadrotorX(const Eigen::Vector4d& tau) {
  Problem problem;
  problem.B.resize(4, 4);
  problem.B << -1, -1, -1, -1,        // Z
               -0.7, 0.7, 0.7, -0.7,  // K
               0.7, -0.7, 0.7, -0.7,  // M
               0.05, 0.05, -0.05, -0.05;  // N
  problem.tau = tau;
  problem.lower = Eigen::VectorXd::Zero(4);
  problem.upper = Eigen::VectorXd::Ones(4);
  return problem;
}

TEST(Px4SequentialDesaturation, IsThePseudoInverseWhenNothingSaturates) {
  Px4SequentialDesaturationAllocator allocator;
  Solution s;
  EXPECT_EQ(allocator.allocate(QuadrotorX({-2.0, 0.1, -0.1, 0.01}), &s), Status::kExact);
  EXPECT_EQ(s.diagnostics.clipped, 0);
}

TEST(Px4SequentialDesaturation, GivesUpThrustToKeepRollAtFullThrust) {
  Px4SequentialDesaturationAllocator allocator;
  Solution s;
  const Eigen::Vector4d tau(-3.9, 0.5, 0.0, 0.0);
  EXPECT_EQ(allocator.allocate(QuadrotorX(tau), &s), Status::kBestEffort);
  EXPECT_NEAR(s.tau_achieved[1], 0.5, 1e-12);       // roll kept
  EXPECT_NEAR(s.tau_achieved[2], 0.0, 1e-12);       // pitch kept
  EXPECT_GT(s.tau_achieved[0], -3.9);               // thrust reduced
  EXPECT_LT(s.tau_achieved[0], -3.0);
}

TEST(Px4SequentialDesaturation, GivesUpYawBeforeRollAndPitch) {
  Px4SequentialDesaturationAllocator allocator;
  Solution s;
  const Eigen::Vector4d tau(-2.0, 0.6, 0.6, 0.2);
  allocator.allocate(QuadrotorX(tau), &s);
  EXPECT_NEAR(s.tau_achieved[1], 0.6, 1e-9);
  EXPECT_NEAR(s.tau_achieved[2], 0.6, 1e-9);
  EXPECT_LT(std::abs(s.tau_achieved[3]), 0.2);
}

}  // namespace
}  // namespace ftalloc::proptest
