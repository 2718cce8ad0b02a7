#include "cycle_census.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "allocation_counter.h"
#include "ftalloc/effective_problem_builder.h"

namespace ftalloc::bench {

CycleCensus TakeCensus(BenchAllocator& allocator, ProblemSet& set) {
  EffectiveProblemBuilder builder;
  set.Apply(0, &set.problem);
  builder.Build(set.problem);  // the fault-adjusted box; rebuilt where the set changes B or health
  const EffectiveProblem& box = builder.effective();
  const bool box_changes = set.changes_effectiveness() || !set.health.empty();

  Solution solution;
  allocator.Solve(set.problem, &solution);  // sizes every workspace: not counted
  allocator.Reset();

  CycleCensus c;
  std::vector<int> iterations;
  iterations.reserve(set.demands.size());
  double allocations = 0;
  int saturated = 0, exact = 0, best_effort = 0, unusable = 0;
  for (std::size_t k = 0; k < set.demands.size(); ++k) {
    set.Apply(k, &set.problem);
    if (box_changes) builder.Build(set.problem);
    const std::uint64_t before = testing::AllocationCount();
    const Status status = allocator.Solve(set.problem, &solution);
    const double allocated = static_cast<double>(testing::AllocationCount() - before);
    allocations += allocated;
    c.allocations_max = std::max(c.allocations_max, allocated);
    iterations.push_back(solution.iterations);
    exact += status == Status::kExact;
    best_effort += status == Status::kBestEffort;
    unusable += !solution.IsUsable();
    bool at_bound = false;
    for (int j = 0; j < box.actuators() && solution.IsUsable(); ++j) {
      if (!box.free[j]) continue;
      const double slack = 1e-9 * std::max(1.0, std::max(std::abs(box.lower[j]), std::abs(box.upper[j])));
      at_bound |= solution.u[j] <= box.lower[j] + slack || solution.u[j] >= box.upper[j] - slack;
    }
    saturated += at_bound;
  }
  allocator.Reset();

  const double n = static_cast<double>(set.demands.size());
  c.solves = static_cast<int>(set.demands.size());
  std::sort(iterations.begin(), iterations.end());
  const std::size_t half = iterations.size() / 2;
  c.iterations_median = iterations.size() % 2 ? iterations[half] : 0.5 * (iterations[half - 1] + iterations[half]);
  c.iterations_max = iterations.back();
  double sum = 0;
  for (int i : iterations) sum += i;
  c.iterations_mean = sum / n;
  c.allocations_per_solve = allocations / n;
  c.saturated_share = saturated / n;
  c.exact_share = exact / n;
  c.best_effort_share = best_effort / n;
  c.unusable_share = unusable / n;
  return c;
}

}  // namespace ftalloc::bench
