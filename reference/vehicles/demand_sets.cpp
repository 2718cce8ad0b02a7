#include "ftalloc/reference/demand_sets.h"

#include <random>

#include "ftalloc/effective_problem_builder.h"

namespace ftalloc::reference {

const char* DemandKindName(DemandKind kind) {
  switch (kind) {
    case DemandKind::kAttainable: return "attainable";
    case DemandKind::kBoundary: return "boundary";
    case DemandKind::kUnattainable: return "unattainable";
  }
  return "unknown";
}

Problem VehicleProblem(const Vehicle& vehicle, const FaultCase* fault, FaultModel model) {
  Problem p;
  p.B = vehicle.Effectiveness();
  p.lower = vehicle.Lower();
  p.upper = vehicle.Upper();
  p.tau = Eigen::VectorXd::Zero(vehicle.axis_count());
  if (fault != nullptr) p.health = fault->health;
  p.fault_model = model;
  return p;
}

std::vector<Eigen::VectorXd> MakeDemands(const Problem& problem, DemandKind kind, int count,
                                         std::uint64_t seed) {
  EffectiveProblemBuilder builder;
  builder.Build(problem);  // the faulted box and the real effect of each actuator
  const EffectiveProblem& e = builder.effective();
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::bernoulli_distribution coin(0.5);
  std::vector<Eigen::VectorXd> demands;
  Eigen::VectorXd u(problem.actuators());
  for (int k = 0; k < count; ++k) {
    for (int j = 0; j < problem.actuators(); ++j) {
      if (!e.free[j]) {
        u[j] = builder.removed_command()[j];
        continue;
      }
      const double middle = 0.5 * (e.lower[j] + e.upper[j]);
      const double half = 0.5 * (e.upper[j] - e.lower[j]);
      u[j] = kind == DemandKind::kAttainable ? middle + 0.9 * half * unit(random)
                                             : (coin(random) ? e.upper[j] : e.lower[j]);
    }
    Eigen::VectorXd tau = builder.model_B() * u;  // τ = B_model u*
    if (kind == DemandKind::kUnattainable) tau *= 3.0;
    demands.push_back(tau);
  }
  return demands;
}

}  // namespace ftalloc::reference
