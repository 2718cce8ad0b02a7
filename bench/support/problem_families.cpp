#include "problem_families.h"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "ftalloc/reference/demand_sets.h"
#include "ftalloc/reference/vehicle_json.h"
#include "ftalloc/reference/build_info.h"

namespace ftalloc::bench {

std::string SizeTag(int axes, int actuators) {
  return "(" + std::to_string(axes) + "," + std::to_string(actuators) + ")";
}

std::string Slug(const std::string& text) {
  std::string slug;
  for (char c : text) {
    const char lower = (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
    const bool keep = (lower >= 'a' && lower <= 'z') || (lower >= '0' && lower <= '9');
    if (keep) {
      slug += lower;
    } else if (!slug.empty() && slug.back() != '-') {
      slug += '-';
    }
  }
  while (!slug.empty() && slug.back() == '-') slug.pop_back();
  return slug;
}

ProblemSet RandomFamily(int axes, int actuators, bool trajectory, int demands) {
  std::mt19937 random(kRandomSeed + static_cast<unsigned>(100 * axes + actuators));
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  ProblemSet set;
  set.name = std::string(trajectory ? "warm-trajectory/" : "cold-set/") + SizeTag(axes, actuators);
  set.trajectory = trajectory;
  Problem& p = set.problem;
  p.B = Eigen::MatrixXd::NullaryExpr(axes, actuators, [&] { return unit(random); });
  p.lower = -Eigen::VectorXd::Ones(actuators);
  p.upper = Eigen::VectorXd::Ones(actuators);
  p.gamma = 1e3;
  const Eigen::VectorXd phase =
      Eigen::VectorXd::NullaryExpr(actuators, [&] { return std::numbers::pi * unit(random); });
  Eigen::VectorXd u_star(actuators);
  for (int k = 0; k < demands; ++k) {
    for (int j = 0; j < actuators; ++j) {
      u_star[j] = trajectory ? 1.3 * std::sin(0.01 * k + phase[j]) : 1.3 * unit(random);
    }
    set.demands.push_back(p.B * u_star);  // τ = B u*
  }
  p.tau = set.demands.front();
  return set;
}

void ProblemSet::Apply(std::size_t k, Problem* problem) const {
  problem->tau = demands[k];
  if (!effectiveness.empty()) problem->B = effectiveness[k];
  if (!health.empty()) problem->health = health[k];
}

ProblemSet NewEffectivenessFamily(int axes, int actuators, int demands) {
  std::mt19937 random(kNewBSeed + static_cast<unsigned>(100 * axes + actuators));
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  ProblemSet set = RandomFamily(axes, actuators, false, 1);
  set.name = "cold-new-b/" + SizeTag(axes, actuators);
  set.demands.clear();
  for (int k = 0; k < demands; ++k) {
    set.effectiveness.push_back(Eigen::MatrixXd::NullaryExpr(axes, actuators, [&] { return unit(random); }));
    const Eigen::VectorXd u_star = Eigen::VectorXd::NullaryExpr(actuators, [&] { return 1.3 * unit(random); });
    set.demands.push_back(set.effectiveness.back() * u_star);  // τ = B u*
  }
  set.problem.B = set.effectiveness.front();
  set.problem.tau = set.demands.front();
  return set;
}

ProblemSet FaultTrajectoryFamily(int axes, int actuators, int demands) {
  ProblemSet set = RandomFamily(axes, actuators, true, demands);
  set.name = "fault-trajectory/" + SizeTag(axes, actuators);
  std::vector<ActuatorHealth> failed(static_cast<std::size_t>(actuators));
  failed[0].effectiveness = 0.0;
  for (int k = 0; k < demands; ++k) {
    set.health.push_back(k < demands / 2 ? std::vector<ActuatorHealth>(static_cast<std::size_t>(actuators)) : failed);
  }
  set.problem.health = set.health.front();
  return set;
}

std::vector<ProblemSet> ChangingProblemSets(int demands) {
  std::vector<ProblemSet> sets;
  for (const Size& size : kRandomSizes) {
    sets.push_back(NewEffectivenessFamily(size.axes, size.actuators, demands));
    sets.push_back(FaultTrajectoryFamily(size.axes, size.actuators, demands));
  }
  return sets;
}

std::vector<ProblemSet> VehicleSets(int demands_per_kind, const std::string& vehicles_directory) {
  const std::string directory =
      vehicles_directory.empty() ? reference::DataDirectory() + "/vehicles" : vehicles_directory;
  std::vector<reference::Vehicle> vehicles;
  std::string error;
  if (!reference::LoadVehicles(directory, &vehicles, &error)) {
    throw std::runtime_error("cannot load the vehicles of " + directory + ": " + error);
  }
  constexpr reference::DemandKind kKinds[] = {reference::DemandKind::kAttainable,
                                              reference::DemandKind::kBoundary,
                                              reference::DemandKind::kUnattainable};
  std::vector<ProblemSet> sets;
  for (std::size_t v = 0; v < vehicles.size(); ++v) {
    const reference::Vehicle& vehicle = vehicles[v];
    for (std::size_t f = 0; f <= vehicle.fault_cases.size(); ++f) {
      const reference::FaultCase* fault = f == 0 ? nullptr : &vehicle.fault_cases[f - 1];
      ProblemSet set;
      set.name = "vehicle/" + Slug(vehicle.name) + "/" + (fault ? Slug(fault->name) : "healthy");
      set.problem = reference::VehicleProblem(vehicle, fault, FaultModel::kEffectivenessAware);
      std::vector<std::vector<Eigen::VectorXd>> by_kind;
      for (int kind = 0; kind < 3; ++kind) {
        by_kind.push_back(reference::MakeDemands(
            set.problem, kKinds[kind], demands_per_kind,
            kVehicleSeed + 1000 * v + 10 * f + static_cast<std::uint64_t>(kind)));
      }
      for (int k = 0; k < demands_per_kind; ++k) {
        for (int kind = 0; kind < 3; ++kind) set.demands.push_back(by_kind[kind][k]);
      }
      set.problem.tau = set.demands.front();
      sets.push_back(std::move(set));
    }
  }
  return sets;
}

std::vector<ProblemSet> LibraryVehicleSets(int demands_per_kind) {
  std::vector<ProblemSet> sets = VehicleSets(demands_per_kind, reference::DataDirectory() + "/vehicles/library");
  for (ProblemSet& set : sets) set.name.replace(0, std::string("vehicle/").size(), "library/");
  return sets;
}

}  // namespace ftalloc::bench
