// The WLS active set's cold start (BoxActiveSetOptions::hold_violators_at_start): the actuators
// the unconstrained optimum puts beyond their bounds are held at once. It must reach the answer
// the one-bound-at-a-time method reaches, and save the subproblems between.
#include <gtest/gtest.h>

#include "box_active_set.h"
#include "random_problems.h"

namespace ftalloc {
namespace {

using States = Eigen::Matrix<BoundState, Eigen::Dynamic, 1>;

BoxActiveSetOptions ColdStart(bool hold_violators) {
  BoxActiveSetOptions options;
  options.hold_violators_at_start = hold_violators;
  options.factor_cache_entries = 0;  // factorizations() then counts the subproblems
  return options;
}

struct ColdAnswer {
  Status status;
  Eigen::VectorXd u;
  States state;
  int iterations = 0;
  long subproblems = 0;
};

ColdAnswer SolveCold(bool hold_violators, const Eigen::MatrixXd& B, const Eigen::VectorXd& tau,
                     const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, const Eigen::VectorXd& preferred,
                     const Eigen::VectorXd& d, const Eigen::VectorXd& c) {
  BoxActiveSet solver(ColdStart(hold_violators));
  solver.Resize(static_cast<int>(B.rows()), static_cast<int>(B.cols()));
  ColdAnswer answer;
  answer.u = preferred;
  answer.state = States::Constant(B.cols(), BoundState::kFree);
  answer.status = solver.Solve(B, tau, lower, upper, preferred, d, c, answer.u, answer.state, &answer.iterations);
  answer.subproblems = solver.factorizations();
  return answer;
}

// Decoupled actuators (B diagonal) each asked for more than it has: the unconstrained optimum
// violates every upper bound, and so does the optimum.
struct Overreached {
  Eigen::MatrixXd B = Eigen::Vector4d(1, 2, 3, 4).asDiagonal();
  Eigen::VectorXd tau = Eigen::Vector4d(10, 10, 10, 10);
  Eigen::VectorXd lower = -Eigen::VectorXd::Ones(4), upper = Eigen::VectorXd::Ones(4);
  Eigen::VectorXd preferred = Eigen::VectorXd::Zero(4), d = Eigen::VectorXd::Ones(4);
  Eigen::VectorXd c = Eigen::VectorXd::Constant(4, 1e-3);
};

// One bound at a time takes a subproblem per actuator; holding them together, two in all.
TEST(WlsColdStart, HoldsEveryViolatorOfTheUnconstrainedOptimumInOneChange) {
  const Overreached p;
  const ColdAnswer together = SolveCold(true, p.B, p.tau, p.lower, p.upper, p.preferred, p.d, p.c);
  const ColdAnswer one_by_one = SolveCold(false, p.B, p.tau, p.lower, p.upper, p.preferred, p.d, p.c);
  const Eigen::VectorXd& upper = p.upper;
  ASSERT_EQ(together.status, Status::kExact);
  ASSERT_EQ(one_by_one.status, Status::kExact);
  EXPECT_EQ(together.u, upper);
  EXPECT_EQ(one_by_one.u, upper);
  EXPECT_EQ(together.iterations, 4);
  EXPECT_EQ(one_by_one.iterations, 4);
  EXPECT_EQ(together.subproblems, 2);
  EXPECT_EQ(one_by_one.subproblems, 5);
}

// On DESIGN.md's random families, attainable and not, with weights and a preferred command:
// the same optimum (strictly convex: unique) — the same working set and the same command, which
// the last subproblem computes from that working set alone.
TEST(WlsColdStart, ReachesTheAnswerOfTheOneBoundAtATimeMethod) {
  test::Rng rng(21);
  const int sizes[][2] = {{3, 4}, {5, 8}, {6, 8}, {3, 10}, {6, 32}, {2, 19}};
  long subproblems_together = 0, subproblems_one_by_one = 0;
  for (const auto& size : sizes) {
    const int m = size[0], n = size[1];
    for (int k = 0; k < 200; ++k) {
      const Eigen::MatrixXd B = test::RandomMatrix(rng, m, n);
      const double reach = test::Uniform(rng, 0.5, 4.0);
      const Eigen::VectorXd tau = B * test::RandomVector(rng, n, -reach, reach);
      const Eigen::VectorXd lower = -test::RandomVector(rng, n, 0.2, 1.0), upper = test::RandomVector(rng, n, 0.2, 1.0);
      const Eigen::VectorXd preferred = test::RandomVector(rng, n, -0.1, 0.1);
      const Eigen::VectorXd d = test::RandomVector(rng, n, 0.5, 2.0).cwiseAbs2().cwiseInverse();
      const Eigen::VectorXd c = (std::pow(10.0, test::Uniform(rng, 1, 6)) * Eigen::VectorXd::Ones(m)).cwiseInverse();
      const ColdAnswer together = SolveCold(true, B, tau, lower, upper, preferred, d, c);
      const ColdAnswer one_by_one = SolveCold(false, B, tau, lower, upper, preferred, d, c);
      std::string where = "(";  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "(" + string
      where += std::to_string(m) + "," + std::to_string(n) + ") case " + std::to_string(k);
      ASSERT_EQ(together.status, Status::kExact) << where;
      ASSERT_EQ(one_by_one.status, Status::kExact) << where;
      EXPECT_TRUE(together.state == one_by_one.state) << where;
      const double difference = (together.u - one_by_one.u).cwiseAbs().maxCoeff();
      EXPECT_LE(difference, 1e-12) << where << "\n" << together.u.transpose() << "\n" << one_by_one.u.transpose();
      subproblems_together += together.subproblems;
      subproblems_one_by_one += one_by_one.subproblems;
    }
  }
  RecordProperty("subproblems_holding_violators", static_cast<int>(subproblems_together));
  RecordProperty("subproblems_one_bound_at_a_time", static_cast<int>(subproblems_one_by_one));
}

// A warm start (some actuator already held) is left to the method: the guess is for cold starts.
TEST(WlsColdStart, AWarmStartIsNotGuessed) {
  const Overreached p;
  BoxActiveSet solver(ColdStart(true));
  solver.Resize(4, 4);
  Eigen::VectorXd u = p.preferred;
  u[0] = 1.0;
  States state = States::Constant(4, BoundState::kFree);
  state[0] = BoundState::kAtUpper;
  int iterations = 0;
  ASSERT_EQ(solver.Solve(p.B, p.tau, p.lower, p.upper, p.preferred, p.d, p.c, u, state, &iterations), Status::kExact);
  EXPECT_EQ(u, p.upper);
  EXPECT_EQ(iterations, 3);
  EXPECT_EQ(solver.factorizations(), 4);  // one bound at a time: 3 changes, 4 subproblems
}

}  // namespace
}  // namespace ftalloc
