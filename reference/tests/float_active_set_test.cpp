// The float32 active-set allocators ("-f32") against their double counterparts on the vehicles
// in data/vehicles, healthy and under every fault case, both fault models, on attainable,
// boundary and unattainable demands: the same status, commands and achieved demand within
// tolerances derived from float's ε, and the working-set changes compared.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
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

struct Agreement {
  double command = 0.0;     // max_j |u_f − u_d| / (ū_j − u̲_j)
  double demand = 0.0;      // ‖τ_f − τ_d‖∞ / force_scale (τ achieved)
  double condition = 0.0;   // the largest κ seen
  long double_iterations = 0, float_iterations = 0;
  int cases = 0, status_differs = 0;
};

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
            const double demand = (f.tau_achieved - d.tau_achieved).lpNorm<Eigen::Infinity>() / e.force_scale;
            // Both meet the same τ (or the same closest attainable τ*) to their declared tolerances.
            EXPECT_LE(demand, demand_tolerance) << what;
            // The unique answer moves by about κ ε_f of the range (FloatCommandTolerance).
            EXPECT_LE(command, FloatCommandTolerance(condition)) << what << " (kappa " << condition << ")";
            EXPECT_EQ(float_status, double_status) << what;
            EXPECT_EQ(f.message().find("penalty-stage"), std::string_view::npos) << what;
            total.command = std::max(total.command, command);
            total.demand = std::max(total.demand, demand);
            total.double_iterations += d.iterations;
            total.float_iterations += f.iterations;
            total.status_differs += float_status != double_status ? 1 : 0;
            ++total.cases;
          }
        }
      }
    }
  }
  std::printf("%-26s cases %4d  max |du|/range %.2e  max |dtau|/scale %.2e  kappa <= %.1f  iterations double %ld float %ld\n",
              (name + "-f32").c_str(), total.cases, total.command, total.demand, total.condition,
              total.double_iterations, total.float_iterations);
  return total;
}

class FloatActiveSet : public ::testing::TestWithParam<std::string> {};

TEST_P(FloatActiveSet, AgreesWithDoubleOnEveryVehicleFaultAndDemandWithinFloatTolerances) {
  const Agreement a = Compare(GetParam());
  EXPECT_GT(a.cases, 0);
  // The same working-set path up to rounding: at most one extra change per four cycles.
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
