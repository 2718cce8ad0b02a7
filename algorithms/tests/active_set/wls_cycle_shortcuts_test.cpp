// What a WLS cycle on an unchanged vehicle no longer redoes, and that each shortcut gives what
// the long way gives:
//  - the builder keeps EffectiveProblem::actuators_id while only τ changes, and WlsWeights forms
//    d = W⁻¹ and c = 1/(γ W_v²) again only when that id changes;
//  - BasicBoxActiveSet::Solve(…, problem_id) skips the byte comparison of B, d and c;
//  - BasicBoxActiveSet::demand_residual() is τ − Bu at the returned u, so the allocator's
//    status test need not form Bu again.
#include <gtest/gtest.h>

#include <string>

#include "box_active_set.h"
#include "ftalloc/effective_problem_builder.h"
#include "wls_weights.h"
#include "wls_test_problems.h"

namespace ftalloc {
namespace {

using namespace test;  // the WLS problems, demands and SameBits of wls_test_problems.h

// After every kExact solve, cold and warm, demand_residual() is τ − Bu to the rounding of
// forming it, 8ε(‖τ‖∞ + Σ_j ‖b_j‖∞|u_j|); a residual left from an intermediate system (r =
// τ − B_X u_X − B_F u_p,F, off by the whole of B_F(u_F − u_p,F)) is far outside that. (The
// one such case met — the primal path's λ solved from S, refused as ill-conditioned after r
// was formed in the residual's place — needed a vehicle's vertex demand at γ = 1e8, warm:
// RegressionReplay.WlsSolversAgreeOnEveryKeptCase on
// data/regressions/min_norm_max_iterations_bluerov2_t5_half_range.json catches it, as warm
// best-effort against cold exact; these random families do not reach it.)
template <typename Scalar>
void ExpectResidualIsTheMiss(unsigned seed) {
  test::Rng rng(seed);
  const int sizes[][2] = {{5, 8}, {6, 8}, {3, 10}, {2, 5}, {6, 16}, {1, 3}, {3, 3}, {4, 5}};
  int exact = 0;
  for (const auto& size : sizes) {
    for (double gamma : {1e3, 1e6, 1e8}) {
      for (bool twins : {false, true}) {
        const WlsProblem<Scalar> p = RandomWls<Scalar>(rng, size[0], size[1], gamma, twins);
        BasicBoxActiveSet<Scalar> solver;
        solver.Resize(size[0], size[1]);
        VectorOf<Scalar> warm_u = p.preferred;
        States warm_state = States::Constant(size[1], BoundState::kFree);
        for (int k = 0; k < 60; ++k) {
          VectorOf<Scalar> tau = RandomDemand(rng, p);
          VectorOf<Scalar> cold_u = p.preferred;
          States cold_state = States::Constant(size[1], BoundState::kFree);
          const bool cold = k % 3 == 0;
          if (k % 3 == 2) {
            // A boundary demand, τ = B u* with some u*_j on a bound, from the start u* holding
            // those: their multipliers are about 0, within rounding of either sign — where λ is
            // also solved from S (the primal path), and that solve may be refused.
            warm_u = test::RandomVector(rng, size[1], -0.9, 0.9).cast<Scalar>();
            warm_state.setConstant(BoundState::kFree);
            for (int j = 0; j < size[1]; ++j) {
              if (test::Uniform(rng, 0, 1) < 0.5) continue;
              const bool upper = test::Uniform(rng, 0, 1) < 0.5;
              warm_u[j] = upper ? p.upper[j] : p.lower[j];
              warm_state[j] = upper ? BoundState::kAtUpper : BoundState::kAtLower;
            }
            tau = p.B * warm_u;
          }
          VectorOf<Scalar>& u = cold ? cold_u : warm_u;
          States& state = cold ? cold_state : warm_state;
          int iterations = 0;
          if (solver.Solve(p.B, tau, p.lower, p.upper, p.preferred, p.d, p.c, u, state, &iterations) !=
              Status::kExact) {
            continue;
          }
          ++exact;
          const Eigen::VectorXd ud = u.template cast<double>();
          const Eigen::VectorXd taud = tau.template cast<double>();
          const Eigen::MatrixXd Bd = p.B.template cast<double>();
          const Eigen::VectorXd miss = taud - Bd * ud;
          double terms = taud.template lpNorm<Eigen::Infinity>();
          for (int j = 0; j < size[1]; ++j) terms += Bd.col(j).template lpNorm<Eigen::Infinity>() * std::abs(ud[j]);
          const double rounding = 8.0 * size[1] * std::numeric_limits<Scalar>::epsilon() * terms;
          const Eigen::VectorXd kept = solver.demand_residual().template cast<double>();
          ASSERT_LE((kept - miss).template lpNorm<Eigen::Infinity>(), rounding)
              << "seed " << seed << " (" << size[0] << "," << size[1] << ") γ " << gamma << " twins " << twins
              << " demand " << k << (cold ? " cold" : " warm") << "\n kept " << kept.transpose() << "\n miss "
              << miss.transpose();
        }
      }
    }
  }
  EXPECT_GT(exact, 1000);  // the property was looked at, not skipped
}

TEST(WlsCycleShortcuts, DemandResidualIsTheMissAtTheReturnedCommandInDouble) {
  for (unsigned seed : {1u, 2u, 3u}) ExpectResidualIsTheMiss<double>(seed);
}

TEST(WlsCycleShortcuts, DemandResidualIsTheMissAtTheReturnedCommandInFloat) {
  for (unsigned seed : {4u, 5u}) ExpectResidualIsTheMiss<float>(seed);
}

// A solver told each cycle the problem's id (Solve's problem_id) answers with
// the very bits of one that compares B, d and c every cycle — cold and warm, over demands that
// change the working set and run the effort polish; given a new name with a changed B, it
// forgets its factors as the comparing one does.
TEST(WlsCycleShortcuts, ANamedProblemGivesTheBitsOfACompared) {
  test::Rng rng(21);
  for (bool twins : {false, true}) {
    WlsProblem<double> p = RandomWls<double>(rng, 6, 8, 1e6, twins);
    BasicBoxActiveSet<double> named, compared;
    named.Resize(6, 8);
    compared.Resize(6, 8);
    Eigen::VectorXd u_named = p.preferred, u_compared = p.preferred;
    States state_named = States::Constant(8, BoundState::kFree), state_compared = state_named;
    std::uint64_t name = 1;
    for (int k = 0; k < 200; ++k) {
      if (k == 100) {  // the vehicle changes: a new id
        p.B(2, 3) *= 1.5;
        ++name;
      }
      const Eigen::VectorXd tau = RandomDemand(rng, p);
      if (k % 3 == 0) {  // cold now and then, warm otherwise
        u_named = u_compared = p.preferred;
        state_named.setConstant(BoundState::kFree);
        state_compared = state_named;
      }
      int iterations_named = -1, iterations_compared = -1;
      const Status status_named = named.Solve(p.B, tau, p.lower, p.upper, p.preferred, p.d, p.c, u_named, state_named,
                                              &iterations_named, name);
      const Status status_compared = compared.Solve(p.B, tau, p.lower, p.upper, p.preferred, p.d, p.c, u_compared,
                                                    state_compared, &iterations_compared);
      const std::string where = "twins " + std::to_string(twins) + " demand " + std::to_string(k);
      ASSERT_EQ(status_named, status_compared) << where;
      ASSERT_EQ(iterations_named, iterations_compared) << where;
      ASSERT_TRUE(SameBits(u_named, u_compared)) << where;
      ASSERT_TRUE(state_named == state_compared) << where;
      ASSERT_TRUE(SameBits(named.demand_multiplier(), compared.demand_multiplier())) << where;
      ASSERT_TRUE(SameBits(named.bound_multiplier(), compared.bound_multiplier())) << where;
      ASSERT_EQ(named.polish_changes(), compared.polish_changes()) << where;
    }
  }
}

// The id is the caller's promise: a problem whose B changed behind the same id is not compared,
// so a solver then keeps the old factor — which is why the builder hands out a new
// actuators_id whenever the vehicle changes. (This shows the comparison is really skipped: the
// test fails if problem_id is ignored.)
TEST(WlsCycleShortcuts, ASameNameSkipsTheComparison) {
  test::Rng rng(22);
  WlsProblem<double> p = RandomWls<double>(rng, 3, 4, 1e3, false);
  const Eigen::VectorXd tau = 0.1 * (p.B * Eigen::VectorXd::Ones(4));  // attainable, all free
  BasicBoxActiveSet<double> solver;
  solver.Resize(3, 4);
  Eigen::VectorXd u = p.preferred;
  States state = States::Constant(4, BoundState::kFree);
  int iterations = 0;
  ASSERT_EQ(solver.Solve(p.B, tau, p.lower, p.upper, p.preferred, p.d, p.c, u, state, &iterations, 7),
            Status::kExact);
  const long factored = solver.factorizations();
  const Eigen::MatrixXd original_B = p.B;
  p.B *= 1.01;  // a changed B under the same id: not seen, the kept factor is used
  u = p.preferred;
  state.setConstant(BoundState::kFree);
  solver.Solve(p.B, tau, p.lower, p.upper, p.preferred, p.d, p.c, u, state, &iterations, 7);
  EXPECT_EQ(solver.factorizations(), factored);
  u = p.preferred;  // no id: compared, seen, factored again
  state.setConstant(BoundState::kFree);
  solver.Solve(p.B, tau, p.lower, p.upper, p.preferred, p.d, p.c, u, state, &iterations);
  EXPECT_EQ(solver.factorizations(), factored + 1);
}

// The one identity: the builder keeps actuators_id while only τ changes and hands out a new
// one when γ, W_v or the actuators change; WlsWeights forms d and c for each id (and every time
// for a problem no builder made, id 0).
TEST(WlsCycleShortcuts, TheActuatorsIdNamesTheWeightsUntilTheyChange) {
  test::Rng rng(23);
  Problem problem = test::RandomProblem(rng, 4, 6);
  problem.demand_weight = Eigen::VectorXd::Constant(4, 2.0);
  problem.actuator_weight = test::RandomVector(rng, 6, 0.5, 2.0);
  problem.gamma = 1e4;
  EffectiveProblemBuilder builder;
  builder.Build(problem);
  WlsWeights weights;
  weights.Update(builder.effective());
  const std::uint64_t first = builder.effective().actuators_id;
  EXPECT_NE(first, 0u);
  const EffectiveProblem& e = builder.effective();
  for (int j = 0; j < 6; ++j) EXPECT_EQ(weights.d()[j], e.inverse_weight[j]);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(weights.c()[i], 1.0 / (1e4 * 4.0));

  problem.tau *= 3.0;  // a new demand only: the same id
  ASSERT_TRUE(builder.SameActuators(problem));
  builder.UpdateDemand(problem);
  EXPECT_EQ(builder.effective().actuators_id, first);

  problem.gamma = 1e5;  // γ: a new id, c formed again
  EXPECT_FALSE(builder.SameActuators(problem));
  builder.Build(problem);
  const std::uint64_t second = builder.effective().actuators_id;
  EXPECT_NE(second, first);
  weights.Update(builder.effective());
  EXPECT_EQ(weights.c()[0], 1.0 / (1e5 * 4.0));

  problem.demand_weight[2] = 3.0;  // W_v: a new id
  EXPECT_FALSE(builder.SameActuators(problem));
  builder.Build(problem);
  EXPECT_NE(builder.effective().actuators_id, second);
  weights.Update(builder.effective());
  EXPECT_EQ(weights.c()[2], 1.0 / (1e5 * 9.0));

  problem.actuator_weight[1] = 5.0;  // the actuators: a new id, d formed again
  EXPECT_FALSE(builder.SameActuators(problem));
  builder.Build(problem);
  weights.Update(builder.effective());
  EXPECT_EQ(weights.d()[1], builder.effective().inverse_weight[1]);

  problem.demand_weight.resize(0);  // W_v left out means ones: the same as given ones
  builder.Build(problem);
  Problem ones = problem;
  ones.demand_weight = Eigen::VectorXd::Ones(4);
  EXPECT_TRUE(builder.SameActuators(ones));

  EffectiveProblem unnamed = builder.effective();
  unnamed.actuators_id = 0;
  weights.Update(unnamed);
  unnamed.gamma = 1e6;  // no id: formed again each time
  weights.Update(unnamed);
  EXPECT_EQ(weights.c()[0], 1.0 / 1e6);
}

}  // namespace
}  // namespace ftalloc
