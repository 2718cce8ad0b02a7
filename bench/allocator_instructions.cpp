// A fixed workload for instruction counts under callgrind: every registered allocator solves a
// small, seeded problem set (problem_families.h) once, in order, from a reset state. The solves
// of one allocator on one set are the only code callgrind collects (client requests toggle
// collection around them), and each such window is dumped as its own profile named
//   ftalloc|<allocator>/<set>|solves=<N>
// so that bench/regression_gate.py can read instructions per solve from the dumps' totals.
// Instruction counts do not depend on the load of the machine: they are the gate's numbers.
//
//   valgrind --tool=callgrind --collect-atstart=no --callgrind-out-file=/tmp/cg/out
//            build/release/bench/allocator_instructions
// Outside valgrind it runs the same workload and prints the sets and solve counts.
#include <valgrind/callgrind.h>

#include <cstdio>
#include <string>
#include <vector>

#include "bench_allocator.h"
#include "ftalloc/reference/all_allocators.h"
#include "plugin_defects.h"
#include "plugin_host.h"
#include "problem_families.h"

namespace ftalloc::bench {
namespace {

constexpr int kRandomDemands = 32;        // per random set
constexpr int kVehicleDemandsPerKind = 8;  // × 3 kinds per vehicle fault case
constexpr Size kSizes[] = {{3, 4}, {6, 8}, {6, 32}};
// An allocator that does not claim to be allocation-free (the Ceres reference) costs ~100× a
// per-cycle one under callgrind; it solves every 4th demand only, to keep the gate's run short.
constexpr std::size_t kReferenceAllocatorStride = 4;

std::vector<ProblemSet> WorkloadSets() {
  std::vector<ProblemSet> sets;
  for (const Size& size : kSizes) {
    for (bool trajectory : {false, true}) {
      sets.push_back(RandomFamily(size.axes, size.actuators, trajectory, kRandomDemands));
    }
    sets.push_back(NewEffectivenessFamily(size.axes, size.actuators, kRandomDemands));
    sets.push_back(FaultTrajectoryFamily(size.axes, size.actuators, kRandomDemands));
  }
  for (ProblemSet& set : VehicleSets(kVehicleDemandsPerKind)) sets.push_back(std::move(set));
  return sets;
}

int Run(const std::vector<const RegisteredAllocator*>& allocators) {
  std::vector<ProblemSet> sets = WorkloadSets();
  std::printf("{\"under_valgrind\": %s, \"windows\": [\n", RUNNING_ON_VALGRIND ? "true" : "false");
  bool first = true;
  for (const RegisteredAllocator* chosen : allocators) {
    const RegisteredAllocator& entry = *chosen;
    BenchAllocator allocator(entry.name);
    Solution solution;
    for (ProblemSet& set : sets) {
      set.Apply(0, &set.problem);
      allocator.Solve(set.problem, &solution);  // sizes the workspace: not collected
      allocator.Reset();
      const std::size_t stride = entry.traits.allocation_free ? 1 : kReferenceAllocatorStride;
      std::size_t solves = 0;
      CALLGRIND_TOGGLE_COLLECT;
      for (std::size_t k = 0; k < set.demands.size(); k += stride, ++solves) {
        set.Apply(k, &set.problem);
        allocator.Solve(set.problem, &solution);
      }
      CALLGRIND_TOGGLE_COLLECT;
      const std::string window = "ftalloc|" + entry.name + "/" + set.name +
                                 "|solves=" + std::to_string(solves);
      CALLGRIND_DUMP_STATS_AT(window.c_str());
      std::printf("%s  \"%s\"", first ? "" : ",\n", window.c_str());
      first = false;
    }
  }
  std::printf("\n]}\n");
  return 0;
}

}  // namespace
}  // namespace ftalloc::bench

int main() {
  // FTALLOC_PLUGINS: plugin allocators get windows of their own; FTALLOC_TEST_ALLOCATORS: only
  // those named are measured (the test kit's benchmarks).
  std::string error;
  std::vector<const ftalloc::RegisteredAllocator*> allocators;
  if (!ftalloc::plugins::LoadPluginsFromEnvironment(ftalloc::reference::AllAllocators(), &error) ||
      !ftalloc::plugins::SelectAllocatorsUnderTest(ftalloc::reference::AllAllocators(), &allocators, &error)) {
    std::fprintf(stderr, "allocator_instructions: %s\n", error.c_str());
    return 2;
  }
  const int status = ftalloc::bench::Run(allocators);
  if (ftalloc::plugins::PluginDefectCount() == 0) return status;
  ftalloc::plugins::PrintPluginDefects(stderr);
  return 3;
}
