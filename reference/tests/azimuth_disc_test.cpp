// An azimuth thruster's inscribed-square bounds keep every allocator inside its thrust disc
// |F| ≤ max_thrust, saturated or not (docs/vehicles.md).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ftalloc/registry.h"
#include "ftalloc/reference/demand_sets.h"
#include "ftalloc/reference/vehicle_json.h"

namespace ftalloc::reference {
namespace {

TEST(AzimuthDisc, EveryAllocatorStaysInsideEachAzimuthsThrustDisc) {
  Vehicle vehicle;
  std::string error;
  ASSERT_TRUE(LoadVehicle(std::string(FTALLOC_DATA_DIR) + "/vehicles/examples/azimuth_vessel.json", &vehicle, &error))
      << error;
  const double max_thrust = 250000.0;  // N, both azimuths of the example
  const int fx[] = {vehicle.ActuatorIndex("azimuth-port.Fx"), vehicle.ActuatorIndex("azimuth-starboard.Fx")};
  ASSERT_GE(fx[0], 0);
  ASSERT_GE(fx[1], 0);
  std::mt19937_64 random(22);
  // Demands up to twice what the vessel can give: most of them saturate.
  std::uniform_real_distribution<double> force(-8e5, 8e5), moment(-3e7, 3e7);
  int checked = 0;
  for (const std::string& name : Registry::Global().names()) {
    auto allocator = Registry::Global().Create(name);
    Problem p = VehicleProblem(vehicle, nullptr, FaultModel::kEffectivenessAware);
    for (int k = 0; k < 50; ++k) {
      p.tau = Eigen::Vector3d(force(random), force(random), moment(random));
      Solution s;
      allocator->allocate(p, &s);
      if (s.u.size() != vehicle.actuator_count() || !s.u.allFinite()) continue;
      for (int j : fx) {
        EXPECT_LE(std::hypot(s.u[j], s.u[j + 1]), max_thrust * (1 + 1e-6)) << name << " demand " << k;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

}  // namespace
}  // namespace ftalloc::reference
