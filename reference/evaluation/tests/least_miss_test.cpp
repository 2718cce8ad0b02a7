// The least-miss reference against the proptests' exhaustive long-double enumeration (every
// working set of the box) on small random problems and on the vehicles' fault cases; its own
// optimality check must hold.
#include "ftalloc/reference/least_miss.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <chrono>
#include <cstdio>
#include <random>

#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/all_allocators.h"
#include "ftalloc/reference/demand_sets.h"
#include "ftalloc/reference/solve_metrics.h"
#include "ftalloc/reference/vehicle_json.h"
#include "oracle.h"

namespace ftalloc::reference {
namespace {

using oracle::LongMatrix;
using oracle::LongVector;

// min ‖W_v(B u − τ)‖ by enumeration: for each working set (free / lower / upper), the
// minimum-norm least squares over the free ones (long-double SVD), kept when inside the box.
// A basic optimum (free columns independent) exists, and its working set is enumerated.
double EnumeratedLeastMiss(const EffectiveProblem& e) {
  const int n = e.actuators();
  const LongVector w = e.demand_weight.cast<long double>();
  const LongMatrix A = w.asDiagonal() * e.B.cast<long double>();
  const LongVector b = w.cwiseProduct(e.tau.cast<long double>());
  long double best = std::numeric_limits<long double>::infinity();
  oracle::ForEachWorkingSet(n, [&](const std::vector<int>& state) {
    LongVector u(n);
    std::vector<int> free;
    for (int j = 0; j < n; ++j) {
      if (state[j] == 0 && e.lower[j] < e.upper[j]) free.push_back(j);
      if (state[j] == 0 && e.lower[j] == e.upper[j]) return;  // enumerated as a bound already
      u[j] = state[j] == 2 ? e.upper[j] : e.lower[j];
    }
    if (!free.empty()) {
      LongMatrix A_free(A.rows(), static_cast<Eigen::Index>(free.size()));
      for (std::size_t a = 0; a < free.size(); ++a) A_free.col(static_cast<Eigen::Index>(a)) = A.col(free[a]);
      for (int j : free) u[j] = 0;
      const LongVector rest = b - A * u;
      const Eigen::JacobiSVD<LongMatrix> svd(A_free, Eigen::ComputeThinU | Eigen::ComputeThinV);
      const LongVector z = svd.solve(rest);
      for (std::size_t a = 0; a < free.size(); ++a) {
        const int j = free[a];
        const long double x = z[static_cast<Eigen::Index>(a)];
        const long double slack = 1e-13L * (e.upper[j] - e.lower[j]);
        if (x < e.lower[j] - slack || x > e.upper[j] + slack) return;
        u[j] = std::clamp<long double>(x, e.lower[j], e.upper[j]);
      }
    }
    best = std::min(best, (A * u - b).norm());
  });
  return static_cast<double>(best);
}

Problem RandomProblem(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> axes(1, 6), actuators(1, 7), kind(0, 5);
  std::uniform_real_distribution<double> entry(-1.0, 1.0), weight(0.1, 3.0), range(0.2, 1.0);
  const int m = axes(rng), n = actuators(rng);
  Problem p;
  p.B = Eigen::MatrixXd::NullaryExpr(m, n, [&] { return entry(rng); });
  if (n > 2 && kind(rng) == 0) p.B.col(1) = 2.0 * p.B.col(0);  // rank-deficient columns
  p.lower = Eigen::VectorXd::NullaryExpr(n, [&] { return kind(rng) == 0 ? 0.0 : -weight(rng); });
  p.upper = Eigen::VectorXd::NullaryExpr(n, [&] { return weight(rng); });
  p.demand_weight = Eigen::VectorXd::NullaryExpr(m, [&] { return weight(rng); });
  p.tau = Eigen::VectorXd::NullaryExpr(m, [&] { return 3.0 * entry(rng); });
  p.health.resize(static_cast<std::size_t>(n));
  for (ActuatorHealth& h : p.health) {
    const int k = kind(rng);
    if (k == 0) h.effectiveness = 0.0;
    if (k == 1) h.stuck = 0.5 * p.upper[&h - p.health.data()];
    if (k == 2) h.effectiveness = range(rng), h.range = range(rng);
  }
  return p;
}

void ExpectMatchesEnumeration(const EffectiveProblem& e, const LeastMiss& got, const std::string& where) {
  const double scale = MissScale(e);
  EXPECT_TRUE(got.kkt_holds) << where << ": KKT violation " << got.kkt_violation;
  EXPECT_NEAR(got.miss, EnumeratedLeastMiss(e), 1e-12 * scale) << where;
}

TEST(LeastMiss, MatchesTheEnumerationOnRandomSmallProblems) {
  std::mt19937_64 rng(23);
  LeastMissSolver solver;
  EffectiveProblemBuilder faulted;
  for (int trial = 0; trial < 400; ++trial) {
    const Problem p = RandomProblem(rng);
    faulted.Build(p);
    ExpectMatchesEnumeration(faulted.effective(), solver.Solve(faulted.effective()), "trial " + std::to_string(trial));
  }
}

// Every vehicle, healthy and under each of its fault cases, on the three demand kinds: the
// enumeration where the box is small enough (n ≤ 8), never worse than active-set-sls elsewhere.
TEST(LeastMiss, MatchesTheEnumerationAndSlsOnTheVehiclesFaultCases) {
  std::vector<Vehicle> vehicles;
  std::string error;
  ASSERT_TRUE(LoadVehicles(std::string(FTALLOC_DATA_DIR) + "/vehicles", &vehicles, &error)) << error;
  std::vector<Vehicle> library;
  ASSERT_TRUE(LoadVehicles(std::string(FTALLOC_DATA_DIR) + "/vehicles/library", &library, &error)) << error;
  vehicles.insert(vehicles.end(), library.begin(), library.end());
  auto sls = AllAllocators().Create("active-set-sls");
  LeastMissSolver solver;
  EffectiveProblemBuilder faulted;
  Solution solution;
  double seconds = 0.0;
  int solves = 0;
  for (const Vehicle& vehicle : vehicles) {
    std::vector<const FaultCase*> cases = {nullptr};
    for (const FaultCase& f : vehicle.fault_cases) cases.push_back(&f);
    for (const FaultCase* fault : cases) {
      Problem p = VehicleProblem(vehicle, fault, FaultModel::kEffectivenessAware);
      for (DemandKind kind : {DemandKind::kAttainable, DemandKind::kBoundary, DemandKind::kUnattainable}) {
        for (const Eigen::VectorXd& tau : MakeDemands(p, kind, 8, 5)) {
          p.tau = tau;
          faulted.Build(p);
          const EffectiveProblem& e = faulted.effective();
          const auto start = std::chrono::steady_clock::now();
          const LeastMiss got = solver.Solve(e);
          seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          ++solves;
          const std::string where = vehicle.name + " / " + (fault ? fault->name : "healthy");
          if (e.actuators() <= 8) {
            ExpectMatchesEnumeration(e, got, where);
          } else {
            EXPECT_TRUE(got.kkt_holds) << where << ": KKT violation " << got.kkt_violation;
          }
          ASSERT_NE(sls->allocate(p, &solution), Status::kInvalidInput) << where;
          EXPECT_LE(got.miss, AllocationError(p, solution.tau_achieved) + 1e-9 * MissScale(e)) << where;
        }
      }
    }
  }
  std::printf("least miss: %d solves, %.2f µs each\n", solves, 1e6 * seconds / solves);
}

// A box with one actuator whose column is the demand: the least miss is 0 at u = 1; with the
// bound at 0.5 the miss is half the demand, and the check holds at the bound.
TEST(LeastMiss, OneActuatorAtItsBound) {
  Problem p;
  p.B = Eigen::MatrixXd::Identity(2, 1);
  p.tau = Eigen::Vector2d(1.0, 0.0);
  p.lower = Eigen::VectorXd::Constant(1, -0.5);
  p.upper = Eigen::VectorXd::Constant(1, 0.5);
  EffectiveProblemBuilder faulted;
  faulted.Build(p);
  const LeastMiss got = LeastMissSolver().Solve(faulted.effective());
  EXPECT_TRUE(got.kkt_holds);
  EXPECT_NEAR(got.miss, 0.5, 1e-15);
  EXPECT_LE(got.iterations, 1);
}

}  // namespace
}  // namespace ftalloc::reference
