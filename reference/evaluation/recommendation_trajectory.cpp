#include <chrono>
#include <cmath>
#include <functional>

#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/solve_metrics.h"
#include "recommendation_parts.h"

namespace ftalloc::reference::detail {

namespace {
constexpr int kStepsPerSegment = 10;
}

// τ(t) blends waypoints w_k → w_{k+1} by s = (1 − cos πt)/2 over each segment: continuous with a
// zero rate at the waypoints, as a controller's demand moves. The waypoints are demands of the
// three kinds for the faulted vehicle, in turn: the path saturates as the independent sets do.
Trajectory MakeTrajectory(const Vehicle& vehicle, const FaultCase* fault, const std::string& fault_name,
                          const RecommendOptions& options, const RegisteredAllocator& sls, Recommendation* out) {
  Trajectory t{fault_name, &vehicle.axis_priority, VehicleProblem(vehicle, nullptr, options.fault_model),
               VehicleProblem(vehicle, fault, options.fault_model), 0, {}, {}};
  const int steps = 2 * options.demands_per_set;
  t.switch_step = fault == nullptr ? steps : steps / 2;
  const std::uint64_t seed = options.seed ^ std::hash<std::string>{}(vehicle.name + "/" + fault_name + "/trajectory");
  // As hard as the independent sets: the waypoints cycle attainable, boundary, unattainable.
  const int count = steps / kStepsPerSegment + 2;
  std::vector<std::vector<Eigen::VectorXd>> kinds;
  for (DemandKind kind : {DemandKind::kAttainable, DemandKind::kBoundary, DemandKind::kUnattainable}) {
    kinds.push_back(MakeDemands(t.faulted, kind, count / 3 + 1, seed + kinds.size()));
  }
  std::vector<Eigen::VectorXd> waypoints;
  for (int k = 0; k < count; ++k) waypoints.push_back(kinds[k % 3][k / 3]);
  for (int step = 0; step < steps; ++step) {
    const int k = step / kStepsPerSegment;
    const double s = 0.5 * (1.0 - std::cos(M_PI * (step % kStepsPerSegment) / kStepsPerSegment));
    t.demands.push_back((1.0 - s) * waypoints[k] + s * waypoints[k + 1]);
  }
  LeastMissSolver solver;
  EffectiveProblemBuilder faulted;
  const auto start = std::chrono::steady_clock::now();
  for (int step = 0; step < steps; ++step) {
    Problem& problem = step < t.switch_step ? t.healthy : t.faulted;
    problem.tau = t.demands[step];
    faulted.Build(problem);
    const ExcessDefect where{"", "", fault_name, "trajectory", step, 0.0};
    t.least_error.push_back(LeastError(problem, faulted.effective(), where, solver, sls, out));
  }
  out->reference_us_per_demand +=
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  return t;
}

void AssessOnTrajectory(const Registry& registry, const RecommendOptions& options, Trajectory& t, Tally* tally,
                        Recommendation* out) {
  Totals& totals = tally->trajectory;
  auto allocator = registry.Create(tally->assessment.allocator, {*t.axis_priority});
  EffectiveProblemBuilder faulted;
  Solution solution;
  totals.latency_us.resize(static_cast<std::size_t>(std::max(1, options.latency_repeats)));
  for (std::size_t pass = 0; pass < totals.latency_us.size(); ++pass) {
    allocator->reset();
    t.healthy.tau = t.demands.front();
    allocator->allocate(t.healthy, &solution);  // warm-up: sizes the workspace, as at start-up
    for (std::size_t step = 0; step < t.demands.size(); ++step) {
      Problem& problem = static_cast<int>(step) < t.switch_step ? t.healthy : t.faulted;
      problem.tau = t.demands[step];
      const auto start = std::chrono::steady_clock::now();
      allocator->allocate(problem, &solution);
      const auto stop = std::chrono::steady_clock::now();
      totals.latency_us[pass].push_back(std::chrono::duration<double, std::micro>(stop - start).count());
      if (pass > 0) continue;
      double excess = 1.0;  // an unusable solve counts as a total miss
      if (solution.IsUsable()) {
        faulted.Build(problem);
        excess = JudgedExcess(problem, faulted.effective(), solution, t.least_error[step],
                              {"", "", t.fault_case, "trajectory", static_cast<int>(step), 0.0}, tally, out);
        tally->assessment.bound_violations += CountBoundViolations(faulted, solution.u);
      }
      totals.max = std::max(totals.max, excess);
      totals.sum += excess;
      ++totals.count;
    }
  }
}

}  // namespace ftalloc::reference::detail
