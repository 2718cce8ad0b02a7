// Margins of the tiny vehicle against values worked out by hand (tiny_vehicle.h).
#include "ftalloc/reference/fault_margins.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ftalloc/reference/all_allocators.h"
#include "ftalloc/reference/problem_json.h"
#include "ftalloc/reference/vehicle_json.h"
#include "shipped_vehicles.h"
#include "tiny_vehicle_fixture.h"

namespace ftalloc::reference {
namespace {

VehicleMargins TinyMargins(const MarginOptions& options = {}) {
  VehicleMargins m;
  std::string error;
  EXPECT_TRUE(ComputeMargins(TinyVehicle(), options, AllAllocators(), &m, &error)) << error;
  return m;
}

struct Expected {
  double support_min, support_max, pure_min, pure_max;
};

void ExpectAxis(const AxisMargin& a, Expected e, const std::string& where) {
  constexpr double kTolerance = 1e-6;  // bisection stops at 1e-9 relative; attainability at 1e-9
  EXPECT_NEAR(a.support_min, e.support_min, 1e-12) << where;
  EXPECT_NEAR(a.support_max, e.support_max, 1e-12) << where;
  EXPECT_NEAR(a.pure_min, e.pure_min, kTolerance) << where;
  EXPECT_NEAR(a.pure_max, e.pure_max, kTolerance) << where;
}

TEST(FaultMargins, HealthySupportIsSeparableAndPureForceIsSmaller) {
  const VehicleMargins m = TinyMargins();
  ASSERT_EQ(m.cases.size(), 3u);
  EXPECT_EQ(m.cases[0].fault_case, "healthy");
  ASSERT_EQ(m.cases[0].axes.size(), 2u);
  // X = u1 + u2: extremes −2, 4, and with N = u1 − u2 + u3 = 0 reachable at both (u1 = u2).
  ExpectAxis(m.cases[0].axes[0], {-2, 4, -2, 4}, "healthy X");
  // N: support Σ max(c_j lower_j, c_j upper_j) = 2 + 1 + 1 = 4; pure N needs u2 = −u1 with
  // u1 ∈ [−1, 1]: N = 2u1 + u3 ∈ [−3, 3].
  ExpectAxis(m.cases[0].axes[1], {-4, 4, -3, 3}, "healthy N");
  EXPECT_EQ(m.cases[0].attainable_share, 1.0);
  EXPECT_EQ(m.cases[0].boundary_share, 1.0);
}

TEST(FaultMargins, FailedThrusterShrinksTheAttainableSet) {
  const VehicleMargins m = TinyMargins();
  const FaultCaseMargins& c = m.cases[1];
  EXPECT_EQ(c.fault_case, "port failed");
  // Left: X = u2 ∈ [−1, 2], N = −u2 + u3. Pure X needs u3 = u2 ∈ [−1, 1]; pure N = u3.
  ExpectAxis(c.axes[0], {-1, 2, -1, 1}, "port failed X");
  ExpectAxis(c.axes[1], {-3, 2, -1, 1}, "port failed N");
}

TEST(FaultMargins, StuckThrusterShiftsTheSetByItsForce) {
  const VehicleMargins m = TinyMargins();
  const FaultCaseMargins& c = m.cases[2];
  // bow stuck at 0.5 adds (0, 0.5). X: pure needs u1 = u2 − 0.5 → X = 2u2 − 0.5 ∈ [−1.5, 3.5].
  ExpectAxis(c.axes[0], {-2, 4, -1.5, 3.5}, "stuck X");
  // N = u1 − u2 + 0.5: support [−2.5, 3.5]; pure (u2 = −u1, u1 ∈ [−1, 1]) [−1.5, 2.5].
  ExpectAxis(c.axes[1], {-2.5, 3.5, -1.5, 2.5}, "stuck N");
}

TEST(FaultMargins, AttainableShareAgreesWithTheClosedFormSet) {
  MarginOptions options;
  options.demands_per_set = 300;
  const VehicleMargins m = TinyMargins(options);
  // With port failed, τ = (x, n) is attainable iff x = u2 ∈ [−1, 2] and n + x = u3 ∈ [−1, 1].
  auto attainable = [](const Eigen::VectorXd& tau) {
    return tau[0] >= -1 - 1e-9 && tau[0] <= 2 + 1e-9 && std::abs(tau[1] + tau[0]) <= 1 + 1e-9;
  };
  for (auto [kind, share] : {std::pair{DemandKind::kAttainable, m.cases[1].attainable_share},
                             std::pair{DemandKind::kBoundary, m.cases[1].boundary_share}}) {
    const auto demands = MarginDemands(TinyVehicle(), options, kind);
    int met = 0;
    for (const auto& tau : demands) met += attainable(tau) ? 1 : 0;
    EXPECT_DOUBLE_EQ(share, static_cast<double>(met) / demands.size()) << DemandKindName(kind);
    EXPECT_LT(share, 1.0) << DemandKindName(kind);
  }
  EXPECT_GT(m.cases[1].attainable_share, 0.0);
}

TEST(FaultMargins, ShippedVehiclesLoseTheUnreachableAxis) {
  MarginOptions options;
  options.demands_per_set = 20;
  VehicleMargins m;
  std::string error;
  ASSERT_TRUE(ComputeMargins(LoadShippedVehicle("paper_auv"), options, AllAllocators(), &m, &error)) << error;
  for (const FaultCaseMargins& c : m.cases) {
    for (const AxisMargin& a : c.axes) {
      EXPECT_LE(a.support_min, a.pure_min + 1e-9) << c.fault_case << " " << AxisName(a.axis);
      EXPECT_GE(a.support_max, a.pure_max - 1e-9) << c.fault_case << " " << AxisName(a.axis);
    }
    if (c.fault_case == "both stern thrusters failed (X unreachable)") {
      EXPECT_EQ(c.axes[0].axis, Axis::kX);
      EXPECT_EQ(c.axes[0].support_max, 0.0);
      EXPECT_EQ(c.axes[0].support_min, 0.0);
      EXPECT_LT(c.attainable_share, 0.5);
    }
  }
}

TEST(FaultMargins, SupportFunctionPicksTheBoundMatchingTheSign) {
  Eigen::MatrixXd B(1, 2);
  B << 2, -3;
  const Eigen::VectorXd lower = Eigen::Vector2d(-1, -2), upper = Eigen::Vector2d(4, 5);
  EXPECT_EQ(SupportFunction(B, lower, upper, Eigen::VectorXd::Ones(1)), 2 * 4 + -3 * -2);
  EXPECT_EQ(SupportFunction(B, lower, upper, -Eigen::VectorXd::Ones(1)), 2 * 1 + 3 * 5);
}

// Case 13 of `ftalloc campaign --vehicle paper_auv.json --vehicle bluerov2_heavy.json --cases 24
// --seed 5 --fault-probability 0.4`: τ = B_f u* with u* at a vertex of the faulted box, so it is
// attainable; active-set-sls with unit weights stalled on a degenerate face (best-effort, 1.5e-7
// short) when this was written. The oracle must still call it attainable, and 3τ not.
TEST(AttainabilityOracle, AVertexDemandIsAttainableEvenWhereSlsStalls) {
  Problem problem;
  std::string error;
  ASSERT_TRUE(ParseProblem(nlohmann::json::parse(R"json({"B": [[1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 4.82, 4.82, 0.0, 0.0], [0.0, 0.0, 1.0, 1.0, 0.0, 0.0, -4.82, -4.82], [0.0, 0.0, -0.4, 0.4, 0.0, 0.0, -3.0751600000000003, -3.0751600000000003], [0.1, -0.1, 0.0, -0.0, -3.0751600000000003, -3.0751600000000003, 0.0, -0.0]], "tau": [9.213451626742085, 0.0, 7.855719172726829, -1.168333161026355, -1.0786548373257916], "lower": [-5.0, -5.0, -5.0, -5.0, -0.2374, -0.2374, -0.2374, -0.2374], "upper": [10.0, 10.0, 5.0, 5.0, 0.2374, 0.2374, 0.2374, 0.2374], "health": [{"effectiveness": 0.1573096746515831, "range": 1.0}, {"effectiveness": 1.0, "range": 1.0}, {"effectiveness": 1.0, "range": 1.0}, {"effectiveness": 1.0, "range": 0.8321697422067831}, {"effectiveness": 1.0, "range": 1.0}, {"effectiveness": 1.0, "range": 1.0}, {"effectiveness": 1.0, "range": 1.0, "stuck": 0.033373763134250334}, {"effectiveness": 1.0, "range": 1.0}], "gamma": 1000000.0})json"), "case13", &problem, &error)) << error;
  AttainabilityOracle oracle(AllAllocators().Create("active-set-sls"), problem);
  EXPECT_TRUE(oracle.Attainable(problem.tau));
  EXPECT_FALSE(oracle.Attainable(3.0 * problem.tau));
}

}  // namespace
}  // namespace ftalloc::reference
