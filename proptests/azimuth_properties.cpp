// Azimuth thrusters (docs/vehicles.md): whatever an allocator commands, each azimuth's thrust
// vector — the sum of its commands along their directions — stays inside the disc |F| ≤ F_max
// under the inscribed square and the inscribed polygon; and the polygon reaches its inradius
// F_max·cos(π/sides) in every direction.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "counterexample.h"
#include "ftalloc/reference/all_allocators.h"
#include "ftalloc/reference/demand_sets.h"
#include "ftalloc/reference/vehicle_json.h"
#include "generators.h"

namespace ftalloc::proptest {
namespace {

struct AzimuthSpec {
  std::string name;
  double max_thrust;
};

nlohmann::json AzimuthEntry(const std::string& name, double x, double y, double max_thrust) {
  nlohmann::json entry = {{"name", name}, {"type", "azimuth_thruster"}, {"position", {x, y, 0.0}},
                          {"max_thrust", max_thrust}};
  if (Pick(0, 2) == 1) {
    entry["approximation"] = "inscribed_polygon";
    entry["sides"] = 2 * Pick(2, 9);  // 4 … 16
  }
  return entry;
}

// A vessel (axes X Y N) with one or two azimuths (square or polygon) and up to two tunnel or
// main thrusters, at random positions, thrusts from 1 N to 1 MN.
reference::Vehicle RandomVessel(std::vector<AzimuthSpec>* azimuths) {
  nlohmann::json actuators = nlohmann::json::array();
  const int azimuth_count = Pick(1, 3);
  for (int k = 0; k < azimuth_count; ++k) {
    const double max_thrust = std::pow(10.0, Number(0.0, 6.0));
    const std::string name = "az" + std::to_string(k);
    actuators.push_back(AzimuthEntry(name, Number(-40, 40), Number(-10, 10), max_thrust));
    azimuths->push_back({name, max_thrust});
  }
  const int thruster_count = Pick(0, 3);
  for (int k = 0; k < thruster_count; ++k) {
    const double limit = std::pow(10.0, Number(0.0, 6.0));
    actuators.push_back({{"name", "t" + std::to_string(k)}, {"type", "thruster"},
                         {"position", {Number(-40, 40), Number(-10, 10), 0.0}},
                         {"direction", {Number(-1, 1), Pick(0, 2) == 0 ? 1.0 : -1.0, 0.0}},
                         {"lower", -limit}, {"upper", limit}});
  }
  const nlohmann::json vessel = {{"name", "vessel"}, {"axes", {"X", "Y", "N"}}, {"actuators", actuators}};
  reference::Vehicle vehicle;
  std::string error;
  RC_ASSERT(reference::ParseVehicle(vessel, "generated", &vehicle, &error));
  RC_LOG() << vessel.dump() << "\n";
  return vehicle;
}

// The azimuth's thrust vector (N, body x and y) from the commands u.
Eigen::Vector2d ThrustVector(const reference::Vehicle& vehicle, const std::string& azimuth, const Eigen::VectorXd& u) {
  Eigen::Vector2d force = Eigen::Vector2d::Zero();
  for (int j = 0; j < vehicle.actuator_count(); ++j) {
    const reference::Actuator& a = vehicle.actuators[static_cast<std::size_t>(j)];
    if (a.physical_actuator == azimuth) force += u[j] * a.direction.head<2>();
  }
  return force;
}

FTALLOC_PROPERTY(AzimuthThruster, EveryAllocatorKeepsEachThrustVectorInsideItsDisc) {
  std::vector<AzimuthSpec> azimuths;
  const reference::Vehicle vehicle = RandomVessel(&azimuths);
  Problem p = reference::VehicleProblem(vehicle, nullptr, FaultModel::kEffectivenessAware);
  internal::GenerateFaults(p);
  // Up to twice the reach on each axis: most demands saturate some azimuth.
  const Eigen::VectorXd reach = p.B.cwiseAbs() * p.upper.cwiseAbs().cwiseMax(p.lower.cwiseAbs());
  for (int i = 0; i < p.axes(); ++i) p.tau[i] = Number(-2, 2) * reach[i];
  Keep(p);
  const Registry& registry = reference::AllAllocators();
  for (const std::string& name : registry.names()) {
    auto allocator = registry.Create(name);
    Solution s;
    allocator->allocate(p, &s);
    if (!s.IsUsable()) continue;
    for (const AzimuthSpec& azimuth : azimuths) {
      const double thrust = ThrustVector(vehicle, azimuth.name, s.u).norm();
      RC_LOG() << name << ": " << azimuth.name << " |F| = " << thrust << " of " << azimuth.max_thrust << "\n";
      RC_ASSERT(thrust <= azimuth.max_thrust * (1 + 1e-12));
    }
  }
}

// One azimuth at the origin, axes X and Y: a demand inside the inscribed polygon's incircle is
// met exactly; one beyond the disc is not, and the answer stays on the disc.
FTALLOC_PROPERTY(AzimuthThruster, InscribedPolygonReachesItsInradiusInEveryDirection) {
  const int sides = 2 * Pick(2, 19);  // 4 … 36
  const double max_thrust = std::pow(10.0, Number(0.0, 6.0));
  const nlohmann::json vessel = {
      {"name", "one-azimuth"},
      {"axes", {"X", "Y"}},
      {"actuators",
       {{{"name", "az"}, {"type", "azimuth_thruster"}, {"position", {0, 0, 0}}, {"max_thrust", max_thrust},
         {"approximation", "inscribed_polygon"}, {"sides", sides}}}}};
  reference::Vehicle vehicle;
  std::string error;
  RC_ASSERT(reference::ParseVehicle(vessel, "generated", &vehicle, &error));
  Problem p = reference::VehicleProblem(vehicle, nullptr, FaultModel::kEffectivenessAware);
  const double angle = Number(0, 2 * M_PI);
  const Eigen::Vector2d direction(std::cos(angle), std::sin(angle));
  const double inradius = max_thrust * std::cos(M_PI / sides);
  const bool inside = Pick(0, 2) == 0;
  const double magnitude = inside ? inradius * Number(0, 0.999) : max_thrust * (1 + Number(1e-6, 1));
  p.tau = magnitude * direction;
  Keep(p);
  auto sls = reference::AllAllocators().Create("active-set-sls");
  Solution s;
  RC_ASSERT(sls->allocate(p, &s) != Status::kInvalidInput);
  RC_LOG() << sides << " sides, |tau| = " << magnitude << ", inradius " << inradius << ": " << ToString(s.status) << "\n";
  RC_ASSERT((s.status == Status::kExact) == inside);
  RC_ASSERT(ThrustVector(vehicle, "az", s.u).norm() <= max_thrust * (1 + 1e-12));
}

}  // namespace
}  // namespace ftalloc::proptest
