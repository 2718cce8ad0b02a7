// The exact allocators agree with each other on the vehicles in data/, healthy and under every
// fault case and both fault models, on attainable, boundary and unattainable demands.
#include <gtest/gtest.h>

#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/all_allocators.h"
#include "ftalloc/reference/demand_sets.h"
#include "ftalloc/reference/vehicle_json.h"

namespace ftalloc::reference {
namespace {

std::vector<Vehicle> Vehicles() {
  std::vector<Vehicle> vehicles;
  std::string error;
  EXPECT_TRUE(LoadVehicles(std::string(FTALLOC_DATA_DIR) + "/vehicles", &vehicles, &error)) << error;
  return vehicles;
}

enum class Compare {
  kCommands,        // u agrees to 1e-7 of each actuator's range, and the status
  kAchievedDemand,  // B u agrees to 1e-9 of the force scale (what SLS's first stage fixes)
};

// Runs `names` over the same demand sequence (each allocator a fresh instance, so warm ones
// carry their state along it) and checks every answer against the first allocator's.
void ExpectAgreement(const std::vector<std::string>& names, FaultModel model, const std::vector<DemandKind>& kinds,
                     Compare compare) {
  for (const Vehicle& vehicle : Vehicles()) {
    std::vector<const FaultCase*> cases = {nullptr};
    for (const FaultCase& f : vehicle.fault_cases) cases.push_back(&f);
    for (const FaultCase* fault : cases) {
      Problem p = VehicleProblem(vehicle, fault, model);
      EffectiveProblemBuilder faulted;
      faulted.Build(p);
      // u agrees to 1e-7 of each actuator's range (N for thrusters, rad for fins).
      const Eigen::VectorXd range = (faulted.effective().upper - faulted.effective().lower).cwiseMax(1e-300);
      std::vector<std::unique_ptr<Allocator>> allocators;
      for (const std::string& name : names) allocators.push_back(AllAllocators().Create(name));
      for (DemandKind kind : kinds) {
        for (const Eigen::VectorXd& tau : MakeDemands(p, kind, 25, 11)) {
          p.tau = tau;
          Solution first;
          const Status first_status = allocators[0]->allocate(p, &first);
          for (std::size_t a = 1; a < allocators.size(); ++a) {
            Solution s;
            const Status status = allocators[a]->allocate(p, &s);
            const std::string what = vehicle.name + " / " + (fault ? fault->name : "healthy") + " / " +
                                     DemandKindName(kind) + ": " + names[a] + " vs " + names[0];
            if (compare == Compare::kCommands) {
              EXPECT_EQ(status, first_status) << what << ": " << s.message();
              EXPECT_LE(((s.u - first.u).cwiseAbs().cwiseQuotient(range)).maxCoeff(), 1e-7) << what;
            } else {
              EXPECT_LE((s.tau_achieved - first.tau_achieved).lpNorm<Eigen::Infinity>(),
                        1e-9 * faulted.effective().force_scale)
                  << what;
            }
          }
        }
      }
    }
  }
}

const std::vector<DemandKind> kAllKinds = {DemandKind::kAttainable, DemandKind::kBoundary, DemandKind::kUnattainable};

TEST(ExactAgreement, WlsColdAndWarmAgreeOnEveryVehicleAndFault) {
  for (FaultModel model : {FaultModel::kEffectivenessAware, FaultModel::kWeightOnly}) {
    ExpectAgreement({"active-set-wls", "warm-active-set-wls"}, model, kAllKinds, Compare::kCommands);
  }
}

// Beyond the attainable set the SLS answer is unique too (the closest attainable τ*, then the
// least weighted norm among the commands producing it), also on the degenerate faces of the
// vehicles' twin fins and paired thrusters, which SlsSolver's face reduction resolves.
TEST(ExactAgreement, MinNormSlsColdAndWarmAgreeOnEveryVehicleFaultAndDemand) {
  for (FaultModel model : {FaultModel::kEffectivenessAware, FaultModel::kWeightOnly}) {
    ExpectAgreement({"active-set-min-norm", "warm-active-set-min-norm", "active-set-sls"}, model, kAllKinds,
                    Compare::kCommands);
  }
}

// SlsSolver falls back to its penalty stage only when the exact stage fails; on the shipped
// vehicles (twin fins, paired thrusters, faults that remove axes) it never should.
TEST(ExactAgreement, SlsExactStageAnswersEveryVehicleDemand) {
  for (const Vehicle& vehicle : Vehicles()) {
    std::vector<const FaultCase*> cases = {nullptr};
    for (const FaultCase& f : vehicle.fault_cases) cases.push_back(&f);
    for (const FaultCase* fault : cases) {
      for (FaultModel model : {FaultModel::kEffectivenessAware, FaultModel::kWeightOnly}) {
        Problem p = VehicleProblem(vehicle, fault, model);
        for (const char* name : {"active-set-sls", "warm-active-set-min-norm", "pseudo-inverse-qp"}) {
          auto allocator = AllAllocators().Create(name);
          for (DemandKind kind : kAllKinds) {
            for (const Eigen::VectorXd& tau : MakeDemands(p, kind, 60, 5)) {
              p.tau = tau;
              Solution s;
              allocator->allocate(p, &s);
              EXPECT_FALSE(s.diagnostics.penalty_stage)
                  << vehicle.name << " / " << (fault ? fault->name : "healthy") << " / " << DemandKindName(kind)
                  << ": " << name << ": " << s.message();
            }
          }
        }
      }
    }
  }
}

TEST(ExactAgreement, MinNormSlsColdAndWarmReachTheSameClosestAttainableDemand) {
  for (FaultModel model : {FaultModel::kEffectivenessAware, FaultModel::kWeightOnly}) {
    ExpectAgreement({"active-set-min-norm", "warm-active-set-min-norm", "active-set-sls"}, model, kAllKinds,
                    Compare::kAchievedDemand);
  }
}

TEST(ExactAgreement, PaperTwoStageMeetsEveryAttainableVehicleDemand) {
  for (const Vehicle& vehicle : Vehicles()) {
    std::vector<const FaultCase*> cases = {nullptr};
    for (const FaultCase& f : vehicle.fault_cases) cases.push_back(&f);
    for (const FaultCase* fault : cases) {
      Problem p = VehicleProblem(vehicle, fault, FaultModel::kEffectivenessAware);
      auto two_stage = AllAllocators().Create("pseudo-inverse-qp");
      for (DemandKind kind : {DemandKind::kAttainable, DemandKind::kBoundary}) {
        for (const Eigen::VectorXd& tau : MakeDemands(p, kind, 25, 13)) {
          p.tau = tau;
          Solution s;
          EXPECT_EQ(two_stage->allocate(p, &s), Status::kExact)
              << vehicle.name << " / " << (fault ? fault->name : "healthy") << " / " << DemandKindName(kind) << ": "
              << s.message();
        }
      }
    }
  }
}

}  // namespace
}  // namespace ftalloc::reference
