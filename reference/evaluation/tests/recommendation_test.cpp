// The ranking puts exact allocators first, excludes what exceeds the latency budget, and says why.
#include "ftalloc/reference/recommendation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "ftalloc/reference/all_allocators.h"
#include "ftalloc/reference/demand_sets.h"
#include "ftalloc/reference/least_miss.h"
#include "ftalloc/reference/solve_metrics.h"
#include "ftalloc/reference/vehicle_json.h"
#include "recommendation_parts.h"
#include "tiny_vehicle_fixture.h"

namespace ftalloc::reference {
namespace {

const AllocatorAssessment& Find(const Recommendation& r, const std::string& name) {
  for (const auto& a : r.ranking) {
    if (a.allocator == name) return a;
  }
  ADD_FAILURE() << name << " not ranked";
  return r.ranking.front();
}

TEST(Recommend, ExactAllocatorsRankAboveHeuristicsOnUnattainableDemands) {
  RecommendOptions options;
  options.demands_per_set = 10;
  options.latency_budget_us = 1e9;  // exclusions must not depend on the machine's speed (ASan, load)
  options.allocators = {"pseudo-inverse", "clipped-pseudo-inverse", "active-set-sls", "active-set-min-norm"};
  Recommendation r;
  std::string error;
  ASSERT_TRUE(Recommend(TinyVehicle(), options, AllAllocators(), &r, &error)) << error;
  ASSERT_EQ(r.ranking.size(), 4u);
  EXPECT_EQ(r.fault_cases, (std::vector<std::string>{"healthy", "port failed", "bow stuck at 0.5"}));
  const AllocatorAssessment& sls = Find(r, "active-set-sls");
  EXPECT_LE(sls.healthy_excess_max, 1e-6);
  EXPECT_LE(sls.fault_excess_max, 1e-6);
  EXPECT_EQ(sls.attainable_exact, sls.attainable_solves);
  EXPECT_EQ(sls.solves, 3 * 3 * 10);
  // The plain pseudo-inverse shortens its step on unattainable demands: it misses by more.
  const AllocatorAssessment& plain = Find(r, "pseudo-inverse");
  EXPECT_GT(plain.healthy_excess_max, 1e-3);
  EXPECT_LT(sls.rank, plain.rank);
  for (const auto& a : r.ranking) {
    EXPECT_FALSE(a.excluded) << a.allocator << ": " << a.exclusion;
    EXPECT_EQ(a.bound_violations, 0) << a.allocator;
    EXPECT_GT(a.latency_p99_us, 0.0);
    EXPECT_GE(a.latency_p99_us, a.latency_p50_us);
    EXPECT_GE(a.reasons.size(), 3u);
  }
  const nlohmann::json json = RecommendationToJson(r, options);
  EXPECT_EQ(json["ranking"].size(), 4u);
  EXPECT_TRUE(json.contains("provenance"));
}

TEST(Recommend, LatencyBudgetExcludesWithTheReasonAndRanksThemLast) {
  RecommendOptions options;
  options.demands_per_set = 5;
  options.fault_cases = {"port failed"};
  options.allocators = {"active-set-sls", "weighted-pseudo-inverse"};
  options.latency_budget_us = 1e-6;  // nothing is that fast
  Recommendation r;
  std::string error;
  ASSERT_TRUE(Recommend(TinyVehicle(), options, AllAllocators(), &r, &error)) << error;
  EXPECT_EQ(r.fault_cases, std::vector<std::string>{"port failed"});
  for (const auto& a : r.ranking) {
    EXPECT_TRUE(a.excluded) << a.allocator;
    EXPECT_NE(a.exclusion.find("exceeds the budget"), std::string::npos) << a.exclusion;
  }
}

TEST(Recommend, UnknownFaultCaseOrAllocatorIsNamed) {
  RecommendOptions options;
  options.fault_cases = {"rudder gone"};
  Recommendation r;
  std::string error;
  EXPECT_FALSE(Recommend(TinyVehicle(), options, AllAllocators(), &r, &error));
  EXPECT_NE(error.find("--faults"), std::string::npos) << error;
  EXPECT_NE(error.find("'rudder gone'"), std::string::npos) << error;
  EXPECT_NE(error.find("'port failed'"), std::string::npos) << error;  // lists what exists
  options.fault_cases.clear();
  options.allocators = {"nope"};
  EXPECT_FALSE(Recommend(TinyVehicle(), options, AllAllocators(), &r, &error));
  EXPECT_NE(error.find("'nope'"), std::string::npos) << error;
}

TEST(Recommend, TierBoundsAreTheStatedTolerances) {
  EXPECT_EQ(ExcessTier(0.0), 0);
  EXPECT_EQ(ExcessTier(kTieExcess), 0);  // a tie with 0
  EXPECT_EQ(ExcessTier(1.5e-9), 1);
  EXPECT_EQ(ExcessTier(1e-6), 1);
  EXPECT_EQ(ExcessTier(2e-4), 2);
  EXPECT_EQ(ExcessTier(0.05), 3);
  EXPECT_EQ(ExcessTier(1.0), 4);
  EXPECT_EQ(ExcessTier(1.0000001), 5);
  EXPECT_EQ(ExcessTier(std::nan("")), 5);
  EXPECT_EQ(ExcessTier(INFINITY), 5);
  EXPECT_STREQ(ExcessTierName(5), "defect");
}

// The ranking is the lexicographic order of (excluded, healthy tier, fault tier, p99, name) (the
// ranking_ ones: a warm start's include its trajectories); the
// reference is the least-miss solve, whose KKT check holds on every demand, and active-set-sls
// ties with it.
TEST(Recommend, RanksByTiersThenP99AgainstAnIndependentReference) {
  RecommendOptions options;
  options.demands_per_set = 12;
  options.latency_repeats = 3;
  options.latency_budget_us = 1e9;
  options.allocators = {"active-set-sls", "active-set-sls-f32", "active-set-min-norm", "active-set-wls",
                        "pseudo-inverse", "clipped-pseudo-inverse", "redistributed-pseudo-inverse"};
  Recommendation r;
  std::string error;
  ASSERT_TRUE(Recommend(TinyVehicle(), options, AllAllocators(), &r, &error)) << error;
  EXPECT_EQ(r.reference_demands, 3 * (3 * 12 + 2 * 12));  // the sets and the trajectory per case
  EXPECT_EQ(r.reference_kkt_failures, 0);
  EXPECT_LE(r.reference_worst_kkt, kLeastMissKktTolerance);
  EXPECT_GT(r.reference_us_per_demand, 0.0);
  EXPECT_EQ(r.samples_per_pass, 3 * 3 * 12);
  EXPECT_EQ(r.defect_total, 0);
  const AllocatorAssessment& sls = Find(r, "active-set-sls");
  EXPECT_LE(sls.healthy_excess_max, kTieExcess);
  EXPECT_LE(sls.fault_excess_max, kTieExcess);
  for (std::size_t i = 0; i < r.ranking.size(); ++i) {
    const AllocatorAssessment& a = r.ranking[i];
    EXPECT_EQ(a.healthy_tier, ExcessTier(a.healthy_excess_max)) << a.allocator;
    EXPECT_EQ(a.fault_tier, ExcessTier(a.fault_excess_max)) << a.allocator;
    EXPECT_EQ(a.latency_pass_p99_us.size(), 3u) << a.allocator;
    std::vector<double> passes = a.latency_pass_p99_us;
    std::sort(passes.begin(), passes.end());
    EXPECT_EQ(a.latency_p99_us, passes[1]) << a.allocator << ": the median of the passes' p99";
    if (i == 0) continue;
    const AllocatorAssessment& b = r.ranking[i - 1];
    EXPECT_LE(std::make_tuple(b.excluded, b.healthy_tier, b.ranking_fault_tier, b.ranking_latency_p99_us, b.allocator),
              std::make_tuple(a.excluded, a.healthy_tier, a.ranking_fault_tier, a.ranking_latency_p99_us, a.allocator))
        << b.allocator << " ranked above " << a.allocator;
  }
  const nlohmann::json json = RecommendationToJson(r, options);
  EXPECT_EQ(json["method"]["reference"]["kkt_failures"], 0);
  EXPECT_EQ(json["method"]["tiers"]["tie_excess"], kTieExcess);
  EXPECT_EQ(json["defects"].size(), 0u);
  EXPECT_EQ(json["ranking"][0]["latency_pass_p99_us"].size(), 3u);
  EXPECT_EQ(json["method"]["latency"]["pinned"], r.pinned_cpu >= 0);
}

// The BlueROV2 Heavy with every horizontal thruster failed and τ = 0 (after two demands on the
// warm float WLS, ../shared/repro/warm_f32_zero_demand_min.json): a 3.2e-4 N miss once read
// 3.2e+296 (÷ max(‖W_v τ‖, 1e-300)). On the force scale it is small and finite; the warm
// allocator's own answer on that sequence is judged the same way.
TEST(Recommend, ZeroDemandMissHasASmallFiniteExcess) {
  Vehicle vehicle;
  std::string error;
  ASSERT_TRUE(LoadVehicle(std::string(FTALLOC_DATA_DIR) + "/vehicles/bluerov2_heavy.json", &vehicle, &error)) << error;
  const FaultCase* horizontal = nullptr;
  for (const FaultCase& f : vehicle.fault_cases) {
    if (f.name.rfind("all horizontal", 0) == 0) horizontal = &f;
  }
  ASSERT_NE(horizontal, nullptr);
  Problem p = VehicleProblem(vehicle, horizontal, FaultModel::kEffectivenessAware);
  auto warm = AllAllocators().Create("warm-active-set-wls-f32");
  Solution solution;
  using Tau = Eigen::Matrix<double, 6, 1>;
  for (const Tau& tau : {Tau(0, 0, -91.7, 19.995185, -11.004, 0), Tau(0, 0, 0, 0, 22.008, 0), Tau::Zero().eval()}) {
    p.tau = tau;
    warm->allocate(p, &solution);
    ASSERT_TRUE(solution.IsUsable());
  }
  EffectiveProblemBuilder faulted;
  faulted.Build(p);
  const LeastMiss least = LeastMissSolver().Solve(faulted.effective());
  EXPECT_TRUE(least.kkt_holds);
  EXPECT_EQ(least.miss, 0.0);
  const Eigen::VectorXd reported_miss = Tau(0, 0, 3.2231302459064334e-4, 0, 0, 0);  // the report's row
  for (const Eigen::VectorXd& tau_achieved : {reported_miss, solution.tau_achieved}) {
    const double excess = RelativeExcess(p, faulted.effective(), tau_achieved, least.miss);
    EXPECT_TRUE(std::isfinite(excess));
    EXPECT_LE(excess, 1e-5) << "miss " << AllocationError(p, tau_achieved);
  }
}

// An allocator that commands ten times past the bound against the demand: its excess is above
// 1, listed as a defect naming it, the case and the demand, and it is excluded for its bounds.
class OutOfBox final : public Allocator {
 public:
  std::string_view name() const noexcept override { return "out-of-box"; }
  std::string_view summary() const noexcept override { return "test: commands outside its box"; }
  AllocatorTraits traits() const noexcept override { return {}; }

 protected:
  Status DoAllocate(const EffectiveProblem& e, Solution* solution) override {
    for (int j = 0; j < e.actuators(); ++j) {
      solution->u[j] = e.B.col(j).dot(e.tau) >= 0.0 ? 10.0 * e.lower[j] - 1.0 : 10.0 * e.upper[j] + 1.0;
    }
    return Status::kBestEffort;
  }
};

TEST(Recommend, AnExcessAboveOneIsADefectListedNotAveragedSilently) {
  Registry registry;
  registry.Add(AllAllocators().Find("active-set-sls")->create);
  registry.Add([] { return std::make_unique<OutOfBox>(); });
  RecommendOptions options;
  options.demands_per_set = 4;
  options.latency_budget_us = 1e9;
  options.fault_cases = {"port failed"};
  Recommendation r;
  std::string error;
  ASSERT_TRUE(Recommend(TinyVehicle(), options, registry, &r, &error)) << error;
  const AllocatorAssessment& bad = Find(r, "out-of-box");
  EXPECT_GT(bad.defect_count, 0);
  EXPECT_EQ(bad.fault_tier, ExcessTier(bad.fault_excess_max));
  EXPECT_TRUE(std::isfinite(bad.fault_excess_max));
  EXPECT_TRUE(bad.excluded);
  EXPECT_EQ(Find(r, "active-set-sls").defect_count, 0);
  ASSERT_FALSE(r.defects.empty());
  EXPECT_EQ(r.defect_total, bad.defect_count);
  EXPECT_EQ(r.defects[0].kind, "above-1");
  EXPECT_EQ(r.defects[0].allocator, "out-of-box");
  EXPECT_EQ(r.defects[0].fault_case, "port failed");
  EXPECT_GT(r.defects[0].excess, 1.0);
  EXPECT_NE(bad.reasons[0].find("defect"), std::string::npos) << bad.reasons[0];
  const nlohmann::json json = RecommendationToJson(r, options);
  EXPECT_EQ(json["defects"][0]["allocator"], "out-of-box");
  EXPECT_EQ(json["defects"][0]["demand_kind"], r.defects[0].demand_kind);
  EXPECT_NE(RecommendationTable(r, options).find("DEFECTS"), std::string::npos);
}

// Each fault case's trajectory: 2 × demands steps, healthy until the middle one, then faulted;
// consecutive demands close (a smooth path), and the healthy case never switches.
TEST(Recommend, TrajectoriesSwitchTheFaultOnMidWaySmoothly) {
  RecommendOptions options;
  options.demands_per_set = 20;
  const Vehicle vehicle = TinyVehicle();
  const RegisteredAllocator& sls = *AllAllocators().Find("active-set-sls");
  Recommendation r;
  const detail::Trajectory t = detail::MakeTrajectory(vehicle, &vehicle.fault_cases[0], "port failed", options, sls, &r);
  ASSERT_EQ(t.demands.size(), 40u);
  EXPECT_EQ(t.switch_step, 20);
  EXPECT_EQ(r.reference_demands, 40);
  EXPECT_EQ(r.reference_kkt_failures, 0);
  double largest = 0.0, step = 0.0;
  for (std::size_t k = 0; k < t.demands.size(); ++k) {
    largest = std::max(largest, t.demands[k].norm());
    if (k > 0) step = std::max(step, (t.demands[k] - t.demands[k - 1]).norm());
  }
  EXPECT_LT(step, 0.5 * largest) << "not a smooth path";
  auto failed = [](const Problem& p) {
    return std::any_of(p.health.begin(), p.health.end(), [](const ActuatorHealth& h) { return h.effectiveness == 0.0; });
  };
  EXPECT_FALSE(failed(t.healthy));
  EXPECT_TRUE(failed(t.faulted));
  EXPECT_EQ(detail::MakeTrajectory(vehicle, nullptr, "healthy", options, sls, &r).switch_step, 40);
}

// Warm-started allocators rank and are excluded by their p99 along the trajectories, the others
// by the independent sets'; both measurements are in the JSON for every allocator.
TEST(Recommend, WarmAllocatorsAreJudgedOnTheTrajectories) {
  RecommendOptions options;
  options.demands_per_set = 10;
  options.latency_repeats = 3;
  options.latency_budget_us = 1e9;
  options.allocators = {"active-set-sls", "warm-active-set-min-norm", "active-set-wls", "warm-active-set-wls"};
  Recommendation r;
  std::string error;
  ASSERT_TRUE(Recommend(TinyVehicle(), options, AllAllocators(), &r, &error)) << error;
  EXPECT_EQ(r.reference_demands, 3 * (3 * 10 + 2 * 10));
  EXPECT_EQ(r.trajectory_samples_per_pass, 3 * 2 * 10);
  for (const AllocatorAssessment& a : r.ranking) {
    const bool warm = a.allocator.rfind("warm-", 0) == 0;
    EXPECT_EQ(a.warm_start, warm) << a.allocator;
    EXPECT_EQ(a.ranking_latency_p99_us, warm ? a.trajectory_latency_p99_us : a.latency_p99_us) << a.allocator;
    EXPECT_EQ(a.ranking_fault_tier, warm ? std::max(a.fault_tier, a.trajectory_tier) : a.fault_tier) << a.allocator;
    EXPECT_EQ(a.trajectory_latency_pass_p99_us.size(), 3u) << a.allocator;
    EXPECT_GT(a.trajectory_latency_p99_us, 0.0) << a.allocator;
  }
  EXPECT_LE(Find(r, "active-set-sls").trajectory_excess_max, kTieExcess);
  EXPECT_LE(Find(r, "warm-active-set-min-norm").trajectory_excess_max, kTieExcess);
  const nlohmann::json json = RecommendationToJson(r, options);
  for (const auto& entry : json["ranking"]) {
    EXPECT_TRUE(entry["trajectory"].contains("latency_p99_us")) << entry["allocator"];
    EXPECT_EQ(entry["judged_on"], entry["warm_start"].get<bool>() ? "trajectories" : "independent demands");
  }
  EXPECT_TRUE(json["method"]["demands"].contains("trajectories"));
}

}  // namespace
}  // namespace ftalloc::reference
