// The WLS active set's kept factors (BoxActiveSetOptions::factor_cache_entries, WlsFactorCache): a
// free set met again is not factored again, and the answers are the same bits as without them —
// cold and warm, in double and float — and a change of B, d or c forgets them.
#include <gtest/gtest.h>

#include "box_active_set.h"
#include "wls_test_problems.h"

namespace ftalloc {
namespace {

using namespace test;  // the WLS problems, demands and SameBits of wls_test_problems.h

constexpr int kLargeCache = 256;  // more entries than free sets met, so that hits are many

// One solver with kept factors, one without, run side by side from the same starts.
template <typename Scalar>
struct SideBySide {
  BasicBoxActiveSet<Scalar> kept, plain;
  VectorOf<Scalar> u_kept, u_plain;
  States state_kept, state_plain;

  static BoxActiveSetOptions WithCache(int entries) {
    BoxActiveSetOptions options = BoxActiveSetOptionsFor<Scalar>();
    options.factor_cache_entries = entries;
    return options;
  }
  SideBySide(int m, int n, int entries = kLargeCache) : kept(WithCache(entries)), plain(WithCache(0)) {
    kept.Resize(m, n);
    plain.Resize(m, n);
  }
  void ColdStart(const WlsProblem<Scalar>& p) {
    u_kept = u_plain = p.preferred;
    state_kept.setConstant(p.B.cols(), BoundState::kFree);
    state_plain = state_kept;
  }
  // Solves τ with both from their own u and state; expects every output the same bits.
  void SolveAndCompare(const WlsProblem<Scalar>& p, const VectorOf<Scalar>& tau, const std::string& where) {
    int iterations_kept = -1, iterations_plain = -1;
    const Status status_kept =
        kept.Solve(p.B, tau, p.lower, p.upper, p.preferred, p.d, p.c, u_kept, state_kept, &iterations_kept);
    const Status status_plain =
        plain.Solve(p.B, tau, p.lower, p.upper, p.preferred, p.d, p.c, u_plain, state_plain, &iterations_plain);
    ASSERT_EQ(status_kept, status_plain) << where;
    ASSERT_EQ(iterations_kept, iterations_plain) << where;
    ASSERT_TRUE(SameBits(u_kept, u_plain)) << where << "\n u kept " << u_kept.transpose() << "\n u plain "
                                           << u_plain.transpose();
    ASSERT_TRUE(state_kept == state_plain) << where;
    ASSERT_TRUE(SameBits(kept.demand_multiplier(), plain.demand_multiplier())) << where;
    ASSERT_TRUE(SameBits(kept.bound_multiplier(), plain.bound_multiplier())) << where;
    ASSERT_EQ(kept.polish_changes(), plain.polish_changes()) << where;
  }
};

template <typename Scalar>
void ExpectColdAndWarmAnswersUnchanged(unsigned seed) {
  test::Rng rng(seed);
  const int sizes[][2] = {{5, 8}, {6, 8}, {3, 10}, {6, 32}, {2, 19}, {1, 3}};
  for (const auto& size : sizes) {
    for (double gamma : {1e3, 1e6, 1e8}) {
      const WlsProblem<Scalar> p = RandomWls<Scalar>(rng, size[0], size[1], gamma);
      std::string name = "(";  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "(" + string
      name += std::to_string(size[0]) + "," + std::to_string(size[1]) + ") γ " + std::to_string(gamma) + " seed " +
              std::to_string(seed);
      SideBySide<Scalar> cold(size[0], size[1]), warm(size[0], size[1]);
      warm.ColdStart(p);
      VectorOf<Scalar> trajectory_u = test::RandomVector(rng, size[1], -1.3, 1.3).cast<Scalar>();
      for (int k = 0; k < 150; ++k) {
        cold.ColdStart(p);
        cold.SolveAndCompare(p, RandomDemand(rng, p), name + " cold demand " + std::to_string(k));
        // A slowly moving demand for the warm pair, which resumes from its own last answer.
        trajectory_u += test::RandomVector(rng, size[1], -0.05, 0.05).cast<Scalar>();
        warm.SolveAndCompare(p, p.B * trajectory_u, name + " warm cycle " + std::to_string(k));
        if (testing::Test::HasFatalFailure()) return;
      }
      EXPECT_LE(cold.kept.kept_factors(), kLargeCache);
      // The kept factors did the work: fewer factorizations than without them.
      EXPECT_LT(cold.kept.factorizations(), cold.plain.factorizations()) << name;
      EXPECT_LE(warm.kept.factorizations(), warm.plain.factorizations()) << name;
    }
  }
}

TEST(WlsFactorCache, LeavesEveryColdAndWarmAnswerTheSameBitsInDouble) {
  for (unsigned seed : {1u, 2u, 3u}) ExpectColdAndWarmAnswersUnchanged<double>(seed);
}

TEST(WlsFactorCache, LeavesEveryColdAndWarmAnswerTheSameBitsInFloat) {
  for (unsigned seed : {4u, 5u}) ExpectColdAndWarmAnswersUnchanged<float>(seed);
}

// The all-free factor of a cold start is kept after the first solve: the same demand solved
// cold again factors nothing.
TEST(WlsFactorCache, AColdSolveRepeatedFactorsNothing) {
  test::Rng rng(11);
  const WlsProblem<double> p = RandomWls<double>(rng, 6, 8, 1e3);
  SideBySide<double> pair(6, 8);
  const Eigen::VectorXd tau = RandomDemand(rng, p);
  pair.ColdStart(p);
  pair.SolveAndCompare(p, tau, "first");
  const long first = pair.kept.factorizations();
  EXPECT_GE(first, 1);
  pair.ColdStart(p);
  pair.SolveAndCompare(p, tau, "again");
  EXPECT_EQ(pair.kept.factorizations(), first);
  EXPECT_EQ(pair.plain.factorizations(), 2 * first);
}

// A changed B, d or c — even in one entry — forgets every kept factor: the answer is that of a
// solver that never saw the old problem (a stale S would give another u).
TEST(WlsFactorCache, AChangedMatrixOrWeightForgetsTheKeptFactors) {
  test::Rng rng(12);
  const WlsProblem<double> original = RandomWls<double>(rng, 6, 8, 1e3);
  std::vector<Eigen::VectorXd> demands;
  for (int k = 0; k < 40; ++k) demands.push_back(RandomDemand(rng, original));
  for (int change = 0; change < 3; ++change) {
    BasicBoxActiveSet<double> solver;  // the default cache
    solver.Resize(6, 8);
    Eigen::VectorXd u;
    States state;
    int iterations = 0;
    for (const Eigen::VectorXd& tau : demands) {  // fills the cache for the original problem
      u = original.preferred;
      state.setConstant(8, BoundState::kFree);
      solver.Solve(original.B, tau, original.lower, original.upper, original.preferred, original.d, original.c, u,
                   state, &iterations);
    }
    ASSERT_GT(solver.kept_factors(), 1);
    WlsProblem<double> changed = original;
    if (change == 0) changed.B(2, 3) *= 2.0;
    if (change == 1) changed.d[5] *= 4.0;
    if (change == 2) changed.c[1] *= 100.0;
    SideBySide<double> fresh(6, 8);
    for (const Eigen::VectorXd& tau : demands) {
      u = changed.preferred;
      state.setConstant(8, BoundState::kFree);
      const Status status = solver.Solve(changed.B, tau, changed.lower, changed.upper, changed.preferred, changed.d,
                                         changed.c, u, state, &iterations);
      fresh.ColdStart(changed);
      fresh.SolveAndCompare(changed, tau, "change " + std::to_string(change));
      EXPECT_EQ(status, Status::kExact);
      EXPECT_TRUE(SameBits(u, fresh.u_plain)) << "change " << change << ": a stale factor\n"
                                              << u.transpose() << "\n" << fresh.u_plain.transpose();
    }
  }
}

// MIN-NORM (c = 0) factors by QR and keeps nothing; the effort polish of a WLS solve, MIN-NORM
// on the same B, leaves the WLS factors kept.
TEST(WlsFactorCache, MinNormKeepsNoFactor) {
  test::Rng rng(13);
  const WlsProblem<double> p = RandomWls<double>(rng, 4, 7, 1e3);
  BasicBoxActiveSet<double> solver;
  solver.Resize(4, 7);
  const Eigen::VectorXd no_demand_weight = Eigen::VectorXd::Zero(4);
  for (int k = 0; k < 20; ++k) {
    Eigen::VectorXd u = p.preferred;
    States state = States::Constant(7, BoundState::kFree);
    int iterations = 0;
    solver.Solve(p.B, RandomDemand(rng, p), p.lower, p.upper, p.preferred, p.d, no_demand_weight, u, state,
                 &iterations);
  }
  EXPECT_EQ(solver.kept_factors(), 0);
}

// The capacity is a power of two or nothing, and any capacity (one set of two included, where
// every key lands in the same set) leaves the answers the same bits as none.
TEST(WlsFactorCache, AnyCapacityGivesTheSameBitsAsNone) {
  EXPECT_EQ(WlsFactorCache<double>::CapacityFor(-3), 0);
  EXPECT_EQ(WlsFactorCache<double>::CapacityFor(1), 0);
  EXPECT_EQ(WlsFactorCache<double>::CapacityFor(2), 2);
  EXPECT_EQ(WlsFactorCache<double>::CapacityFor(13), 8);
  WlsFactorCache<double> none;
  none.Reserve(0);
  EXPECT_FALSE(none.IsCacheable(8));
  EXPECT_EQ(none.Find(5), nullptr);
  test::Rng rng(14);
  const WlsProblem<double> p = RandomWls<double>(rng, 6, 8, 1e3);
  for (int entries : {2, 8, kDefaultFactorCacheEntries, 64}) {
    SideBySide<double> pair(6, 8, entries);
    for (int k = 0; k < 200; ++k) {
      pair.ColdStart(p);
      pair.SolveAndCompare(p, RandomDemand(rng, p), "capacity " + std::to_string(entries));
      if (testing::Test::HasFatalFailure()) return;
      ASSERT_LE(pair.kept.kept_factors(), WlsFactorCache<double>::CapacityFor(entries));
    }
    EXPECT_LT(pair.kept.factorizations(), pair.plain.factorizations()) << "capacity " << entries;
  }
}

// The container itself: a kept factor is found under its own free set only; a set of two
// entries keeps the newest two of the free sets hashed to it; Clear() forgets all.
TEST(WlsFactorCache, FindsWhatWasAddedAndForgetsOnClear) {
  WlsFactorCache<double> cache;
  cache.Reserve(kLargeCache);
  EXPECT_EQ(cache.Find(0b1011), nullptr);
  for (std::uint64_t free_set = 1; free_set <= 20; ++free_set) cache.Add(free_set).rank = static_cast<int>(free_set);
  int found = 0;
  for (std::uint64_t free_set = 1; free_set <= 20; ++free_set) {
    const WlsFactorCache<double>::Factor* kept = cache.Find(free_set);
    if (kept == nullptr) continue;
    ++found;
    EXPECT_EQ(kept->rank, static_cast<int>(free_set)) << "another free set's factor";
  }
  EXPECT_EQ(found, cache.size());
  EXPECT_GE(found, 14);  // 20 keys over 128 sets of two: only a set hit three times loses one
  EXPECT_EQ(cache.Find(21), nullptr);
  // Many keys: at most two per set are kept, the newest ones, and size() never passes the capacity.
  for (std::uint64_t free_set = 100; free_set < 400; ++free_set) cache.Add(free_set).rank = static_cast<int>(free_set);
  EXPECT_LE(cache.size(), kLargeCache);
  EXPECT_NE(cache.Find(399), nullptr);  // the newest of its set
  EXPECT_NE(cache.Find(398), nullptr);
  cache.Clear();
  EXPECT_EQ(cache.size(), 0);
  for (std::uint64_t free_set = 1; free_set < 400; ++free_set) EXPECT_EQ(cache.Find(free_set), nullptr);
  cache.Add(7).rank = 70;
  ASSERT_NE(cache.Find(7), nullptr);
  EXPECT_EQ(cache.Find(7)->rank, 70);
  EXPECT_EQ(cache.size(), 1);
}

}  // namespace
}  // namespace ftalloc
