// The pseudo-inverse family on the paper's AUV and the BlueROV2 Heavy, healthy and faulted; in
// double and in float32 ("-f32"), each held to its own declared demand tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/registry.h"
#include "ftalloc/reference/demand_sets.h"
#include "ftalloc/reference/vehicle_json.h"
#include "float_tolerance.h"
#include "shipped_vehicles.h"

namespace ftalloc::reference {
namespace {

const char* const kPseudoInverses[] = {"pseudo-inverse", "weighted-pseudo-inverse",
                                       "clipped-pseudo-inverse", "redistributed-pseudo-inverse"};
// Their float32 twins. weighted-pseudo-inverse's is eigen-pseudo-inverse-f32: the same eq. 37
// by the eigen-decomposition of B W⁻¹ Bᵀ with the same shortening (README: no second name).
const char* const kFloatPseudoInverses[] = {"pseudo-inverse-f32", "eigen-pseudo-inverse-f32",
                                            "clipped-pseudo-inverse-f32", "redistributed-pseudo-inverse-f32"};

// The allocator's declared demand tolerance, relative to a force scale: 1e-9 for the double
// ones (the constant these checks used), 1024 ε_f = 1.2e-4 for the float ones.
double DemandTolerance(const char* name) { return Registry::Global().Find(name)->traits.demand_tolerance; }

Vehicle Load(const std::string& name) { return LoadShippedVehicle(name); }

const FaultCase* Fault(const Vehicle& v, const std::string& prefix) {
  for (const FaultCase& f : v.fault_cases) {
    if (f.name.rfind(prefix, 0) == 0) return &f;
  }
  ADD_FAILURE() << "no fault case " << prefix << " in " << v.name;
  return nullptr;
}

// τ = B u* with ‖u*‖₂ = 0.2 and u* = 0 on every faulted actuator: the minimum-W-norm solution
// then has every |u_j| ≤ 0.2 (all W ≥ 1 on healthy actuators), inside every bound here, so
// each pseudo-inverse must meet it exactly.
Eigen::VectorXd SmallDemand(const Problem& p, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(p.actuators());
  for (int j = 0; j < p.actuators(); ++j) {
    const bool healthy = p.health.empty() || (p.health[j].effectiveness == 1.0 &&
                                              p.health[j].range == 1.0 && !p.health[j].stuck);
    if (healthy) u[j] = unit(random);
  }
  u *= 0.2 / u.norm();
  return p.B * u;
}

double ScaleOf(const Problem& p, const Solution& s) {
  return p.tau.lpNorm<Eigen::Infinity>() + p.B.cwiseAbs().maxCoeff() * s.u.lpNorm<1>() + 1e-300;
}

void ExpectWithinBounds(const Problem& p, const Solution& s, const std::string& what) {
  for (int j = 0; j < p.actuators(); ++j) {
    const double range = p.health.empty() ? 1.0 : p.health[j].range;
    EXPECT_GE(s.u[j], range * p.lower[j]) << what << " actuator " << j;
    EXPECT_LE(s.u[j], range * p.upper[j]) << what << " actuator " << j;
  }
}

class PseudoInverseOnVehicles : public ::testing::TestWithParam<const char*> {
 protected:
  const double tolerance_ = DemandTolerance(GetParam());
};

TEST_P(PseudoInverseOnVehicles, MeetsSmallDemandsExactlyHealthyAndUnderFaults) {
  for (const char* vehicle_name : {"paper_auv", "bluerov2_heavy"}) {
    const Vehicle vehicle = Load(vehicle_name);
    std::vector<const FaultCase*> cases = {nullptr};
    for (const FaultCase& f : vehicle.fault_cases) {
      if (f.name.find("unreachable") == std::string::npos && f.name.find("only together") == std::string::npos &&
          f.name.find("lose a direction") == std::string::npos && f.name.find("stuck") == std::string::npos) {
        cases.push_back(&f);
      }
    }
    for (const FaultCase* fault : cases) {
      for (FaultModel model : {FaultModel::kWeightOnly, FaultModel::kEffectivenessAware}) {
        auto allocator = Registry::Global().Create(GetParam());
        Problem p = VehicleProblem(vehicle, fault, model);
        const std::string what = std::string(vehicle_name) + " / " + (fault ? fault->name : "healthy") +
                                 " / " + std::string(ToString(model));
        for (std::uint64_t seed = 1; seed <= 5; ++seed) {
          p.tau = SmallDemand(p, seed);
          // Under the weight-only model a degraded column is still nominal in the allocator's
          // belief, so τ = B u* as built is what it aims for.
          Solution s;
          ASSERT_EQ(allocator->allocate(p, &s), Status::kExact) << what << ": " << s.message();
          EXPECT_LE((s.tau_achieved - p.tau).lpNorm<Eigen::Infinity>(), tolerance_ * ScaleOf(p, s)) << what;
          ExpectWithinBounds(p, s, what);
        }
      }
    }
  }
}

TEST_P(PseudoInverseOnVehicles, AuvWithBothSternThrustersFailedReportsSurgeUnreachable) {
  const Vehicle vehicle = Load("paper_auv");
  Problem p = VehicleProblem(vehicle, Fault(vehicle, "both stern thrusters failed"),
                             FaultModel::kEffectivenessAware);
  p.tau = Eigen::VectorXd::Zero(5);
  p.tau << 2.0, 0.1, 0.3, -0.2, 0.05;  // X Y Z M N: surge cannot be produced by anything left
  auto allocator = Registry::Global().Create(GetParam());
  Solution s;
  EXPECT_EQ(allocator->allocate(p, &s), Status::kBestEffort) << s.message();
  EXPECT_TRUE(s.u.allFinite());
  // Left: the tunnel thrusters (Z, M), the stern planes (the same Z–M plane) and the rudders,
  // whose two columns are identical (sway and yaw only in the ratio N_uuδr / Y_uuδr): rank 3.
  EXPECT_EQ(s.rank, 3);
  EXPECT_EQ(s.unreachable_axes, 1u);  // bit 0 = X
  EXPECT_NE(s.message().find("rank 3 < 5"), std::string_view::npos) << s.message();
  EXPECT_DOUBLE_EQ(s.tau_achieved[0], 0.0);
  ExpectWithinBounds(p, s, "auv");
}

TEST_P(PseudoInverseOnVehicles, BlueRovWithoutHorizontalThrustersStillControlsDepthRollPitch) {
  const Vehicle vehicle = Load("bluerov2_heavy");
  Problem p = VehicleProblem(vehicle, Fault(vehicle, "all horizontal thrusters failed"),
                             FaultModel::kEffectivenessAware);
  p.tau = Eigen::VectorXd::Zero(6);
  p.tau << 10.0, 5.0, 20.0, 1.0, -0.5, 2.0;  // X Y Z K M N
  auto allocator = Registry::Global().Create(GetParam());
  Solution s;
  EXPECT_EQ(allocator->allocate(p, &s), Status::kBestEffort) << s.message();
  EXPECT_EQ(s.rank, 3);
  EXPECT_EQ(s.unreachable_axes, (1u << 0) | (1u << 1) | (1u << 5));
  // Z, K, M are still fully actuated by the four vertical thrusters and far from saturation.
  for (int axis : {2, 3, 4}) EXPECT_NEAR(s.tau_achieved[axis], p.tau[axis], tolerance_ * 50) << axis;
  for (int j = 0; j < 4; ++j) EXPECT_EQ(s.u[j], 0.0);  // failed: commanded to rest
}

TEST_P(PseudoInverseOnVehicles, BlueRovWithCoupledSurgeAndSwaySaysRankLossAndStaysBounded) {
  const Vehicle vehicle = Load("bluerov2_heavy");
  Problem p = VehicleProblem(vehicle, Fault(vehicle, "T1 and T4 failed"), FaultModel::kEffectivenessAware);
  p.tau = Eigen::VectorXd::Zero(6);
  p.tau[0] = 10.0;  // pure surge needs T1/T4's direction: unattainable without sway
  auto allocator = Registry::Global().Create(GetParam());
  Solution s;
  EXPECT_EQ(allocator->allocate(p, &s), Status::kBestEffort) << s.message();
  EXPECT_EQ(s.rank, 5);
  EXPECT_EQ(s.unreachable_axes, 0u);  // no single axis is lost, a combination is
  ExpectWithinBounds(p, s, "bluerov");
  p.tau << 7.0, 7.0, 0.0, 0.0, 0.0, 0.0;  // along T2 and T3: still attainable
  EXPECT_EQ(allocator->allocate(p, &s), Status::kExact) << s.message();
  EXPECT_LE((s.tau_achieved - p.tau).norm(), tolerance_ * 100);
}

TEST_P(PseudoInverseOnVehicles, LargeDemandsStayWithinBoundsAndSayBestEffort) {
  for (const char* vehicle_name : {"paper_auv", "bluerov2_heavy"}) {
    const Vehicle vehicle = Load(vehicle_name);
    Problem p = VehicleProblem(vehicle, nullptr, FaultModel::kEffectivenessAware);
    auto allocator = Registry::Global().Create(GetParam());
    for (const Eigen::VectorXd& tau : MakeDemands(p, DemandKind::kUnattainable, 20, 7)) {
      p.tau = tau;
      Solution s;
      const Status status = allocator->allocate(p, &s);
      EXPECT_TRUE(status == Status::kBestEffort || status == Status::kExact) << s.message();
      if (status == Status::kExact) {
        EXPECT_LE((s.tau_achieved - p.tau).lpNorm<Eigen::Infinity>(), 10.0 * tolerance_ * ScaleOf(p, s));
      }
      ExpectWithinBounds(p, s, vehicle_name);
    }
  }
}

std::string ParamName(const ::testing::TestParamInfo<const char*>& info) {
  std::string name = info.param;
  for (char& c : name) c = c == '-' ? '_' : c;
  return name;
}

INSTANTIATE_TEST_SUITE_P(Family, PseudoInverseOnVehicles, ::testing::ValuesIn(kPseudoInverses), ParamName);
INSTANTIATE_TEST_SUITE_P(FloatFamily, PseudoInverseOnVehicles, ::testing::ValuesIn(kFloatPseudoInverses), ParamName);

TEST(WeightedPseudoInverse, AvoidsADegradedThrusterInTheWeightOnlyModel) {
  const Vehicle vehicle = Load("bluerov2_heavy");
  Problem p = VehicleProblem(vehicle, Fault(vehicle, "T2 at 30 % effectiveness"), FaultModel::kWeightOnly);
  p.tau = Eigen::VectorXd::Zero(6);
  p.tau[0] = 20.0;  // surge: T2 and T3 point the same way; T3 is healthy
  Solution weighted, plain;
  ASSERT_EQ(Registry::Global().Create("weighted-pseudo-inverse")->allocate(p, &weighted), Status::kExact);
  ASSERT_EQ(Registry::Global().Create("pseudo-inverse")->allocate(p, &plain), Status::kExact);
  EXPECT_LT(std::abs(weighted.u[1]), 0.5 * std::abs(weighted.u[2]));  // eq. 32: w = exp(1/0.3 − 1) ≈ 10
  EXPECT_NEAR(plain.u[1], plain.u[2], 1e-9);  // the plain one does not know
}

// T2 at 30 %: the effectiveness-aware model meets the demand on the real (degraded) B, to the
// allocator's tolerance of the force scale (100 N); the weight-only one, which believes T2
// whole, misses it.
void ExpectEffectivenessAwareMeetsTheRealDemand(const char* name, double tolerance) {
  const Vehicle vehicle = Load("bluerov2_heavy");
  const FaultCase* fault = Fault(vehicle, "T2 at 30 % effectiveness");
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(6);
  tau << 15.0, 5.0, 0.0, 0.0, 0.0, 1.0;
  Eigen::VectorXd real_effect = Eigen::VectorXd::Ones(8);
  real_effect[1] = 0.3;
  const Eigen::MatrixXd real_B = vehicle.Effectiveness() * real_effect.asDiagonal();
  for (FaultModel model : {FaultModel::kWeightOnly, FaultModel::kEffectivenessAware}) {
    Problem p = VehicleProblem(vehicle, fault, model);
    p.tau = tau;
    Solution s;
    ASSERT_EQ(Registry::Global().Create(name)->allocate(p, &s), Status::kExact) << name << ": " << s.message();
    const double miss = (real_B * s.u - tau).norm();
    if (model == FaultModel::kEffectivenessAware) {
      EXPECT_LE(miss, tolerance * 100) << name;
    } else {
      EXPECT_GT(miss, 0.1) << name;  // it believed T2 whole, which it used a little
    }
  }
}

TEST(WeightedPseudoInverse, EffectivenessAwareModelMeetsTheRealDemandWeightOnlyDoesNot) {
  ExpectEffectivenessAwareMeetsTheRealDemand("weighted-pseudo-inverse", 1e-9);
}

// The float32 twins of the two above. A command is compared to 16·m·ε_f·κ^p·‖u‖ (p = the
// allocator's condition_power: 1 for the SVD of pseudo-inverse-f32, 2 for the eigen-decomposition),
// κ of B W^-1/2 over the free actuators; the plain twin's B W^-1/2 is B (W = I).
double FloatCommandBound(const char* name, const Problem& p, const Solution& s, bool unit_weights) {
  EffectiveProblemBuilder builder;
  builder.Build(p);
  EffectiveProblem e = builder.effective();
  if (unit_weights) {
    for (int j = 0; j < e.actuators(); ++j) e.inverse_weight[j] = e.free[j] ? 1.0 : 0.0;
  }
  const AllocatorTraits traits = Registry::Global().Find(name)->traits;
  return 16.0 * p.axes() * traits.epsilon * std::pow(WeightedCondition(e), traits.condition_power) *
         s.u.lpNorm<Eigen::Infinity>();
}

TEST(FloatWeightedPseudoInverse, AvoidsADegradedThrusterInTheWeightOnlyModel) {
  const Vehicle vehicle = Load("bluerov2_heavy");
  Problem p = VehicleProblem(vehicle, Fault(vehicle, "T2 at 30 % effectiveness"), FaultModel::kWeightOnly);
  p.tau = Eigen::VectorXd::Zero(6);
  p.tau[0] = 20.0;  // surge: T2 and T3 point the same way; T3 is healthy
  Solution weighted, plain;
  ASSERT_EQ(Registry::Global().Create("eigen-pseudo-inverse-f32")->allocate(p, &weighted), Status::kExact)
      << weighted.message();
  ASSERT_EQ(Registry::Global().Create("pseudo-inverse-f32")->allocate(p, &plain), Status::kExact) << plain.message();
  EXPECT_LT(std::abs(weighted.u[1]), 0.5 * std::abs(weighted.u[2]));  // eq. 32: w = exp(1/0.3 − 1) ≈ 10
  EXPECT_NEAR(plain.u[1], plain.u[2], FloatCommandBound("pseudo-inverse-f32", p, plain, true));  // it does not know
}

TEST(FloatWeightedPseudoInverse, EffectivenessAwareModelMeetsTheRealDemandWeightOnlyDoesNot) {
  ExpectEffectivenessAwareMeetsTheRealDemand("eigen-pseudo-inverse-f32", DemandTolerance("eigen-pseudo-inverse-f32"));
}

}  // namespace
}  // namespace ftalloc::reference
