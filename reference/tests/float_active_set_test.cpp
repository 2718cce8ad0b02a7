// The float32 active-set allocators ("-f32") against their double counterparts on the vehicles
// in data/vehicles, healthy and under every fault case, both fault models, on attainable,
// boundary and unattainable demands: the same status, commands and achieved demand within
// tolerances derived from float's ε, and the working-set changes compared.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <limits>

#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/all_allocators.h"
#include "ftalloc/reference/demand_sets.h"
#include "ftalloc/reference/vehicle_json.h"
#include "float_tolerance.h"

namespace ftalloc::reference {
namespace {

std::vector<Vehicle> Vehicles() {
  std::vector<Vehicle> vehicles;
  std::string error;
  EXPECT_TRUE(LoadVehicles(std::string(FTALLOC_DATA_DIR) + "/vehicles", &vehicles, &error)) << error;
  return vehicles;
}

std::string ToCsv(const Eigen::VectorXd& v) {
  std::string out;
  char buffer[32];
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    std::snprintf(buffer, sizeof(buffer), "%s%.6g", i ? " " : "", v[i]);
    out += buffer;
  }
  return out;
}

struct Agreement {
  double command = 0.0;     // max_j |u_f − u_d| / (ū_j − u̲_j)
  double command_by_kind[3] = {0.0, 0.0, 0.0};
  double demand = 0.0;      // ‖τ_f − τ_d‖∞ / force_scale (τ achieved)
  double condition = 0.0;   // the largest κ seen
  long double_iterations = 0, float_iterations = 0;
  long double_polish_changes = 0, float_polish_changes = 0;
  int cases = 0, status_differs = 0;
};

// The working-set changes of a kept WLS effort polish, else 0.
int PolishChanges(const Solution& s) {
  return std::max(s.diagnostics.effort_polish_changes, 0);
}

// Compares `name` with `name`-f32 over every vehicle, fault, fault model and demand kind.
Agreement Compare(const std::string& name) {
  Agreement total;
  const RegisteredAllocator* single = AllAllocators().Find(name + "-f32");
  EXPECT_NE(single, nullptr) << name;
  if (single == nullptr) return total;
  const double epsilon = single->traits.epsilon;
  EXPECT_EQ(epsilon, static_cast<double>(std::numeric_limits<float>::epsilon()));
  const double demand_tolerance = AllAllocators().Find(name)->traits.demand_tolerance + single->traits.demand_tolerance;
  for (const Vehicle& vehicle : Vehicles()) {
    std::vector<const FaultCase*> cases = {nullptr};
    for (const FaultCase& f : vehicle.fault_cases) cases.push_back(&f);
    for (const FaultCase* fault : cases) {
      for (FaultModel model : {FaultModel::kEffectivenessAware, FaultModel::kWeightOnly}) {
        Problem p = VehicleProblem(vehicle, fault, model);
        EffectiveProblemBuilder faulted;
        faulted.Build(p);
        const EffectiveProblem& e = faulted.effective();
        const Eigen::VectorXd range = (e.upper - e.lower).cwiseMax(1e-300);
        const double condition = WeightedCondition(e);
        total.condition = std::max(total.condition, condition);
        auto in_double = AllAllocators().Create(name);
        auto in_float = single->create();
        for (DemandKind kind : {DemandKind::kAttainable, DemandKind::kBoundary, DemandKind::kUnattainable}) {
          for (const Eigen::VectorXd& tau : MakeDemands(p, kind, 25, 17)) {
            p.tau = tau;
            Solution d, f;
            const Status double_status = in_double->allocate(p, &d);
            const Status float_status = in_float->allocate(p, &f);
            const std::string what = vehicle.name + " / " + (fault ? fault->name : "healthy") + " / " +
                                     (model == FaultModel::kWeightOnly ? "weight-only" : "effectiveness") + " / " +
                                     DemandKindName(kind) + ": " + name + "-f32: " + std::string(f.message());
            const double command = (f.u - d.u).cwiseAbs().cwiseQuotient(range).maxCoeff();
            // FTALLOC_SHOW_WORST=1: print each new worst command difference of a demand kind.
            if (command > total.command_by_kind[static_cast<int>(kind)] && std::getenv("FTALLOC_SHOW_WORST")) {
              std::printf("worst so far %.3e: %s\n  u_d %s\n  u_f %s\n", command, what.c_str(),
                          ToCsv(d.u).c_str(), ToCsv(f.u).c_str());
            }
            total.command_by_kind[static_cast<int>(kind)] = std::max(total.command_by_kind[static_cast<int>(kind)], command);
            const double demand = (f.tau_achieved - d.tau_achieved).lpNorm<Eigen::Infinity>() / e.force_scale;
            // Both meet the same τ (or the same closest attainable τ*) to their declared tolerances.
            EXPECT_LE(demand, demand_tolerance) << what;
            // The unique answer moves by about κ ε_f of the range (FloatCommandTolerance). For
            // WLS that holds because float finishes the effort along B's null space by MIN-NORM
            // (BoxActiveSetOptions::polish_effort): the split between the paper AUV's twin fins
            // is set by the effort term alone, 1/γ = 1e-6 below the demand term, which the WLS
            // iteration in float (ε_f = 1.2e-7) does not resolve (it differed from double by up
            // to the whole range before).
            EXPECT_LE(command, FloatCommandTolerance(condition)) << what << " (kappa " << condition << ")";
            // The same status, except where the double answer's miss lies between the double
            // tolerance and the float one plus the agreement bound on τ above: float may then call
            // it exact (its tolerance is 1024 ε_f, and its τ differs from double's by that bound).
            const double double_miss = e.demand_weight.cwiseProduct(d.tau_achieved - p.tau).lpNorm<Eigen::Infinity>() /
                                       (e.force_scale * e.demand_weight.maxCoeff());
            const bool between = float_status == Status::kExact && double_status == Status::kBestEffort &&
                                 double_miss <= single->traits.demand_tolerance + demand_tolerance;
            if (!between) {
              EXPECT_EQ(float_status, double_status) << what;
            }
            EXPECT_FALSE(f.diagnostics.penalty_stage) << what;
            total.command = std::max(total.command, command);
            total.demand = std::max(total.demand, demand);
            total.double_iterations += d.iterations;
            total.float_iterations += f.iterations;
            total.double_polish_changes += PolishChanges(d);
            total.float_polish_changes += PolishChanges(f);
            total.status_differs += float_status != double_status ? 1 : 0;
            ++total.cases;
          }
        }
      }
    }
  }
  std::printf("%-28s cases %4d  max |du|/range %.2e (attainable %.2e, boundary %.2e, unattainable %.2e)  max |dtau|/scale %.2e  "
              "kappa <= %.1f  iterations double %ld float %ld (effort polish: %ld, %ld more)  status differs %d\n",
              (name + "-f32").c_str(), total.cases, total.command, total.command_by_kind[0], total.command_by_kind[1],
              total.command_by_kind[2], total.demand, total.condition, total.double_iterations,
              total.float_iterations, total.double_polish_changes, total.float_polish_changes, total.status_differs);
  return total;
}

class FloatActiveSet : public ::testing::TestWithParam<std::string> {};

TEST_P(FloatActiveSet, AgreesWithDoubleOnEveryVehicleFaultAndDemandWithinFloatTolerances) {
  const Agreement a = Compare(GetParam());
  EXPECT_GT(a.cases, 0);
  // The same working-set path up to rounding: at most one extra change per four cycles (WLS:
  // the WLS method's changes; an effort polish's are counted apart, and double seldom needs one).
  EXPECT_LE(a.float_iterations, a.double_iterations + a.cases / 4) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(EveryFloatActiveSet, FloatActiveSet,
                         ::testing::Values("active-set-wls", "warm-active-set-wls", "active-set-min-norm",
                                           "warm-active-set-min-norm", "active-set-sls"),
                         [](const auto& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

}  // namespace
}  // namespace ftalloc::reference
