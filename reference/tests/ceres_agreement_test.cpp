// ceres-wls, the independent reference (Ceres' bounded least squares), agrees with the exact
// active-set-wls on the same WLS problem
//   min ‖W_u,eff(u−u_p)‖² + γ‖W_v(Bu−τ)‖²  s.t. u̲ ≤ u ≤ ū,   W_u,eff = diag(1/inverse_weight),
// on the vehicles in data/ (healthy and every fault case, both fault models; attainable,
// boundary and unattainable demands) and on random problems with and without faults: the same
// status, the objective within 1e-8 of the problem's scale, every command within 1e-7 of its
// actuator's range.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <limits>
#include <cmath>
#include <map>
#include <random>
#include <sstream>
#include <string>

#include "ftalloc/eigen_abi.h"
#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/all_allocators.h"
#include "ftalloc/reference/demand_sets.h"
#include "ftalloc/reference/vehicle_json.h"

namespace ftalloc::reference {
namespace {

// Ceres is prebuilt with Eigen's default alignment; linked beside ftalloc's 64 it must not supply
// the Eigen allocator ftalloc's code calls (algorithms/ceres/CMakeLists.txt), or a block allocated
// one way is freed the other.
TEST(CeresLink, TheEigenAllocatorLinkedIsTheLibrarys) { EXPECT_TRUE(LinkedEigenAllocatorIsLibrarys()); }

// The WLS objective on the faulted problem. Actuators the allocator cannot move (removed, or an
// inverse weight that underflowed to 0) are left out: their column of B is 0 or their command
// is pinned at u_p by both solvers.
double WlsObjective(const EffectiveProblem& e, const Eigen::VectorXd& u) {
  double effort = 0.0;
  for (int j = 0; j < e.actuators(); ++j) {
    if (!e.free[j] || e.inverse_weight[j] == 0.0) continue;
    const double r = (u[j] - e.preferred[j]) / e.inverse_weight[j];
    effort += r * r;
  }
  return effort + e.gamma * e.demand_weight.cwiseProduct(e.B * u - e.tau).squaredNorm();
}

// The magnitude objectives are compared against (as WlsScale in proptests/support/small_problems.h):
// the cost of the largest command plus the cost of ignoring the demand.
double WlsScale(const EffectiveProblem& e) {
  double effort = 0.0;
  for (int j = 0; j < e.actuators(); ++j) {
    if (!e.free[j] || e.inverse_weight[j] == 0.0) continue;
    const double reach = std::max(std::abs(e.lower[j]), std::abs(e.upper[j])) + std::abs(e.preferred[j]);
    const double r = reach / e.inverse_weight[j];
    effort += r * r;
  }
  return effort + e.gamma * e.demand_weight.cwiseProduct(e.tau).squaredNorm() + 1e-300;
}

// Counts the disagreements and, per ceres-wls message (its termination type), how many.
struct Tally {
  int cases = 0;
  int failures = 0;
  std::map<std::string, int> failures_by_message;
  std::map<std::string, int> messages;
  std::vector<std::string> first_failures;

  std::string Report() const {
    std::ostringstream out;
    out << failures << " of " << cases << " cases disagree";
    for (const auto& [message, count] : failures_by_message) out << "\n  failing, " << message << ": " << count;
    for (const auto& [message, count] : messages) out << "\n  all, " << message << ": " << count;
    for (const std::string& f : first_failures) out << "\n  " << f;
    return out.str();
  }
};

// Solves `p` with both allocators (fresh instances: neither is warm) and records whether they agree.
void Compare(const Problem& p, const std::string& what, Tally* tally) {
  EffectiveProblemBuilder builder;
  builder.Build(p);
  const EffectiveProblem& e = builder.effective();
  auto exact = AllAllocators().Create("active-set-wls");
  auto ceres = AllAllocators().Create("ceres-wls");
  Solution a, c;
  const Status exact_status = exact->allocate(p, &a);
  const Status ceres_status = ceres->allocate(p, &c);
  // A problem both reject (say, every actuator failed) agrees when the statuses do; its
  // solutions hold no commands to compare.
  const bool usable = exact_status == Status::kExact || exact_status == Status::kBestEffort;
  double command_error = 0.0, objective_error = 0.0;
  if (usable && c.u.size() == e.actuators() && a.u.size() == e.actuators()) {
    const Eigen::VectorXd range = (e.upper - e.lower).cwiseMax(1e-300);
    for (int j = 0; j < e.actuators(); ++j) {
      if (e.free[j]) command_error = std::max(command_error, std::abs(c.u[j] - a.u[j]) / range[j]);
    }
    objective_error = std::abs(WlsObjective(e, c.u) - WlsObjective(e, a.u)) / WlsScale(e);
  } else if (usable) {
    command_error = objective_error = std::numeric_limits<double>::infinity();
  }
  const bool agree = ceres_status == exact_status && command_error <= 1e-7 && objective_error <= 1e-8;
  const std::string message(c.message());
  ++tally->cases;
  ++tally->messages[message];
  if (agree) return;
  ++tally->failures;
  ++tally->failures_by_message[message];
  if (tally->first_failures.size() < 12) {
    std::ostringstream out;
    out << what << ": active-set-wls " << ToString(exact_status) << ", ceres-wls " << ToString(ceres_status) << " ("
        << message << ", " << c.iterations << " iterations), command error " << command_error
        << " of range, objective error " << objective_error << " of scale";
    tally->first_failures.push_back(out.str());
  }
}

TEST(CeresAgreement, CeresWlsMatchesActiveSetWlsOnEveryVehicleFaultAndDemand) {
  std::vector<Vehicle> vehicles;
  std::string error;
  ASSERT_TRUE(LoadVehicles(std::string(FTALLOC_DATA_DIR) + "/vehicles", &vehicles, &error)) << error;
  Tally tally;
  for (const Vehicle& vehicle : vehicles) {
    std::vector<const FaultCase*> cases = {nullptr};
    for (const FaultCase& f : vehicle.fault_cases) cases.push_back(&f);
    for (FaultModel model : {FaultModel::kEffectivenessAware, FaultModel::kWeightOnly}) {
      for (const FaultCase* fault : cases) {
        Problem p = VehicleProblem(vehicle, fault, model);
        for (DemandKind kind : {DemandKind::kAttainable, DemandKind::kBoundary, DemandKind::kUnattainable}) {
          for (const Eigen::VectorXd& tau : MakeDemands(p, kind, 12, 17)) {
            p.tau = tau;
            Compare(p,
                    vehicle.name + " / " + (fault ? fault->name : "healthy") + " / " +
                        (model == FaultModel::kWeightOnly ? "weight-only" : "effectiveness-aware") + " / " +
                        DemandKindName(kind),
                    &tally);
          }
        }
      }
    }
  }
  EXPECT_EQ(tally.failures, 0) << tally.Report();
  std::cout << tally.Report() << "\n";
}

// Random problems in the families of proptests/support/small_problems.h, larger (n up to 12) and
// with faults: m 1..6, n m..12, B ∈ U[−1,1], bounds with push-only actuators, actuator and
// demand weights, a preferred command, γ ∈ {1e2, 1e4, 1e6}.
TEST(CeresAgreement, CeresWlsMatchesActiveSetWlsOnRandomProblems) {
  std::mt19937_64 random(20261213);
  auto uniform = [&](double low, double high) { return std::uniform_real_distribution<double>(low, high)(random); };
  auto chance = [&](double p) { return std::bernoulli_distribution(p)(random); };
  const double gammas[] = {1e2, 1e4, 1e6};
  Tally tally;
  for (int k = 0; k < 600; ++k) {
    const int m = 1 + k % 6;
    const int n = m + static_cast<int>(random() % static_cast<unsigned>(13 - m));
    Problem p;
    p.B.resize(m, n);
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < m; ++i) p.B(i, j) = uniform(-1.0, 1.0);
    }
    p.lower.resize(n);
    p.upper.resize(n);
    for (int j = 0; j < n; ++j) {
      p.lower[j] = -uniform(0.0, 1.0);
      p.upper[j] = uniform(0.1, 1.5);
      if (chance(0.25)) p.lower[j] = uniform(0.0, 0.5) * p.upper[j];  // push only
    }
    if (chance(0.5)) {
      p.actuator_weight.resize(n);
      p.demand_weight.resize(m);
      for (int j = 0; j < n; ++j) p.actuator_weight[j] = uniform(0.2, 5.0);
      for (int i = 0; i < m; ++i) p.demand_weight[i] = uniform(0.5, 2.0);
    }
    if (chance(0.5)) {
      p.preferred.resize(n);
      for (int j = 0; j < n; ++j) p.preferred[j] = uniform(-0.5, 0.5);
    }
    p.gamma = gammas[random() % 3];
    const bool faulty = chance(0.5);
    if (faulty) {
      p.health.assign(static_cast<std::size_t>(n), ActuatorHealth{});
      p.fault_model = chance(0.5) ? FaultModel::kEffectivenessAware : FaultModel::kWeightOnly;
      for (int j = 0; j < n; ++j) {
        if (!chance(0.3)) continue;
        ActuatorHealth& h = p.health[static_cast<std::size_t>(j)];
        switch (random() % 4) {
          case 0: h.effectiveness = 0.0; break;
          case 1: h.effectiveness = uniform(0.2, 0.9); break;
          case 2: h.range = uniform(0.3, 0.9); break;
          default: h.stuck = uniform(p.lower[j], p.upper[j]); break;
        }
      }
    }
    // Attainable (u* inside the box), boundary (a vertex) or unattainable (U[−6, 6]^m).
    const int kind = k % 3;
    Eigen::VectorXd u(n);
    for (int j = 0; j < n; ++j) {
      u[j] = kind == 1 ? (chance(0.5) ? p.upper[j] : p.lower[j]) : uniform(p.lower[j], p.upper[j]);
    }
    p.tau = p.B * u;
    if (kind == 2) {
      for (int i = 0; i < m; ++i) p.tau[i] = uniform(-6.0, 6.0);
    }
    std::ostringstream what;
    what << "random #" << k << " (m " << m << ", n " << n << ", gamma " << p.gamma << (faulty ? ", faults" : "")
         << ", " << (kind == 0 ? "attainable" : kind == 1 ? "boundary" : "unattainable") << ")";
    Compare(p, what.str(), &tally);
  }
  EXPECT_EQ(tally.failures, 0) << tally.Report();
  std::cout << tally.Report() << "\n";
}

}  // namespace
}  // namespace ftalloc::reference
