// Per-solve latency of every registered allocator on the problem sets of problem_families.h
// (random WLS families, cold sets and warm trajectories; B new every solve and a trajectory
// through a fault; the vehicles of data/vehicles and of the library, data/vehicles/library,
// with their fault cases), beside the in-run baselines of baselines.h, with the deterministic counters of
// cycle_census.h. Counters (state.counters, so in the JSON):
//   p50_ns p90_ns p99_ns p999_ns max_ns   per-solve latency percentiles (ns)
//   <baseline>_p50_ns, <baseline>_p99_ns  the baselines, timed interleaved with the allocator
//   p50_per_<baseline>, p99_per_<baseline> the allocator's percentile / the baseline's same one
//   iterations_median/_max/_mean, allocations_per_solve/_max, saturated_share, exact_share,
//   best_effort_share, unusable_share      one untimed pass over the set (deterministic)
//   timed_allocations_per_solve            heap allocations while timing (must match)
//   clock_read_ns                          what a sample adds to the solve (two clock reads)
//   peer_solve_p50_ns, peer_solve_p99_ns   a peer's solver call alone (-DFTALLOC_PEERS=ON only)
// The benchmark's own time (real_time, manual) is the allocator's solves only.
//
//   taskset -c 1 build/release/bench/allocator_latency --benchmark_min_time=0.2
//   taskset -c 1 build/release/bench/allocator_latency --ftalloc_mode=short   (the CI gate's run)
#include <benchmark/benchmark.h>
#include <sched.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "allocation_counter.h"
#ifdef FTALLOC_HAVE_PEERS
#include "ftalloc/peers.h"
#endif
#include "baselines.h"
#include "bench_allocator.h"
#include "cycle_census.h"
#include "ftalloc/allocators.h"
#include "ftalloc/eigen_abi.h"
#include "ftalloc/reference/all_allocators.h"
#include "ftalloc/reference/build_info.h"
#include "latency_recorder.h"
#include "plugin_defects.h"
#include "plugin_host.h"
#include "problem_families.h"

namespace ftalloc::bench {
namespace {

constexpr std::size_t kSolveCapacity = 1 << 20;
constexpr std::size_t kBaselineCapacity = 1 << 19;

std::string CounterName(BaselineKind kind) {
  std::string name(BaselineName(kind));
  for (char& c : name) c = c == '-' ? '_' : c;
  return name;
}

void SetLatencyCounters(benchmark::State& state, const LatencyPercentiles& p) {
  state.counters["p50_ns"] = p.p50;
  state.counters["p90_ns"] = p.p90;
  state.counters["p99_ns"] = p.p99;
  state.counters["p999_ns"] = p.p999;
  state.counters["max_ns"] = p.max;
  state.counters["solves"] = static_cast<double>(p.samples);
}

// per_cycle: through the per-cycle interface (BenchAllocator::Cycle: the set's changes
// announced, then allocate(τ)) instead of allocate(Problem); the census is allocate(Problem)'s,
// whose answers are the same bit for bit (algorithms.PerCycleInterface).
#ifdef FTALLOC_HAVE_PEERS
// A peer's solve alone (PeerSolveTimer), over one pass of the set from a reset, after the timed
// run: its solver call without ftalloc's validation, the forming of its QP or the output.
void CountPeerSolveAlone(benchmark::State& state, BenchAllocator& allocator, ProblemSet& set, bool per_cycle,
                         Solution* solution) {
  PeerSolveTimer* timer = SolveTimerOf(allocator.allocator());
  if (timer == nullptr) return;
  allocator.Reset();
  if (per_cycle) allocator.SetVehicle(set.problem);
  timer->TimeSolves(true);
  LatencyRecorder alone(set.demands.size());
  for (std::size_t i = 0; i < set.demands.size(); ++i) {
    set.Apply(i, &set.problem);
    if (per_cycle) {
      allocator.Cycle(set, i, solution);
    } else {
      allocator.Solve(set.problem, solution);
    }
    if (timer->last_solve_ns() > 0.0) alone.Add(timer->last_solve_ns());
  }
  timer->TimeSolves(false);
  const LatencyPercentiles p = alone.Summarize();
  state.counters["peer_solve_p50_ns"] = p.p50;
  state.counters["peer_solve_p99_ns"] = p.p99;
}
#endif

void BM_Allocator(benchmark::State& state, const std::string& name, const BenchAllocator::Factory& create,
                  std::shared_ptr<const ProblemSet> source, bool per_cycle) {
  ProblemSet set = *source;
  BenchAllocator allocator(create);
  if (!allocator.ok()) {
    state.SkipWithError(("no allocator " + name).c_str());
    return;
  }
  const CycleCensus census = TakeCensus(allocator, set);
  Baselines baselines(set.problem);
  Solution solution;
  set.Apply(0, &set.problem);
  allocator.Solve(set.problem, &solution);  // sizes this Solution
  if (per_cycle) {
    allocator.SetVehicle(set.problem);
    for (std::size_t i = 0; i < set.demands.size(); ++i) allocator.Cycle(set, i, &solution);  // sizes the announcements
  }
  allocator.Reset();

  LatencyRecorder solves(kSolveCapacity);
  std::vector<LatencyRecorder> baseline;  // one per kind; not copies (a copy drops the reserve)
  for (int kind = 0; kind < kBaselineCount; ++kind) baseline.emplace_back(kBaselineCapacity);
  const std::size_t count = set.demands.size();
  std::size_t k = 0;
  const std::uint64_t allocations_before = testing::AllocationCount();
  // The baselines that mean something here, in turn (baselines.h).
  const std::vector<BaselineKind> kinds =
      set.changes_effectiveness() ? std::vector<BaselineKind>{BaselineKind::kLltFormFactorSolve}
                                  : std::vector<BaselineKind>(kBaselineKinds.begin(), kBaselineKinds.end());
  for (auto _ : state) {
    set.Apply(k % count, &set.problem);
    const auto start = LatencyRecorder::Clock::now();
    if (per_cycle) {
      allocator.Cycle(set, k % count, &solution);
    } else {
      allocator.Solve(set.problem, &solution);
    }
    const auto stop = LatencyRecorder::Clock::now();
    benchmark::DoNotOptimize(solution.u.data());
    solves.Add(start, stop);
    state.SetIterationTime(std::chrono::duration<double>(stop - start).count());
    // One baseline solve after each allocator solve, the kinds in turn: both see the same
    // machine state, so their ratio survives a noisy machine better than either time.
    const BaselineKind kind = kinds[k % kinds.size()];
    const auto base_start = LatencyRecorder::Clock::now();
    benchmark::DoNotOptimize(baselines.Solve(kind, set.problem));
    const auto base_stop = LatencyRecorder::Clock::now();
    baseline[static_cast<int>(kind)].Add(base_start, base_stop);
    ++k;
  }
  const std::uint64_t timed_allocations = testing::AllocationCount() - allocations_before;
  // What one sample costs beyond the solve: two back-to-back clock reads, median of 1001.
  LatencyRecorder clock_reads(1001);
  for (int i = 0; i < 1001; ++i) {
    const auto a = LatencyRecorder::Clock::now();
    clock_reads.Add(a, LatencyRecorder::Clock::now());
  }

  const LatencyPercentiles p = solves.Summarize();
  SetLatencyCounters(state, p);
  for (BaselineKind kind : kBaselineKinds) {
    const LatencyPercentiles b = baseline[static_cast<int>(kind)].Summarize();
    if (b.samples == 0) continue;
    const std::string base = CounterName(kind);
    state.counters[base + "_p50_ns"] = b.p50;
    state.counters[base + "_p99_ns"] = b.p99;
    state.counters["p50_per_" + base] = p.p50 / b.p50;
    state.counters["p99_per_" + base] = p.p99 / b.p99;
  }
  state.counters["iterations_median"] = census.iterations_median;
  state.counters["iterations_max"] = census.iterations_max;
  state.counters["iterations_mean"] = census.iterations_mean;
  state.counters["allocations_per_solve"] = census.allocations_per_solve;
  state.counters["allocations_max"] = census.allocations_max;
  state.counters["timed_allocations_per_solve"] =
      k ? static_cast<double>(timed_allocations) / static_cast<double>(k) : 0.0;
  state.counters["allocation_free_claimed"] = allocator.allocator().traits().allocation_free;
  state.counters["saturated_share"] = census.saturated_share;
  state.counters["exact_share"] = census.exact_share;
  state.counters["best_effort_share"] = census.best_effort_share;
  state.counters["unusable_share"] = census.unusable_share;
  state.counters["set_size"] = static_cast<double>(count);
  state.counters["clock_read_ns"] = clock_reads.Summarize().p50;
#ifdef FTALLOC_HAVE_PEERS
  CountPeerSolveAlone(state, allocator, set, per_cycle, &solution);
#endif
}

void BM_Baseline(benchmark::State& state, BaselineKind kind, std::shared_ptr<const ProblemSet> set) {
  Baselines baselines(set->problem);
  Problem problem = set->problem;
  LatencyRecorder solves(kSolveCapacity);
  std::size_t k = 0;
  for (auto _ : state) {
    set->Apply(k % set->demands.size(), &problem);
    const auto start = LatencyRecorder::Clock::now();
    benchmark::DoNotOptimize(baselines.Solve(kind, problem));
    const auto stop = LatencyRecorder::Clock::now();
    solves.Add(start, stop);
    state.SetIterationTime(std::chrono::duration<double>(stop - start).count());
    ++k;
  }
  SetLatencyCounters(state, solves.Summarize());
}

std::string PinnedCpus() {
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  if (sched_getaffinity(0, sizeof(cpus), &cpus) != 0) return "unknown";
  std::string list;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (!CPU_ISSET(c, &cpus)) continue;
    if (!list.empty()) list += ',';
    list += std::to_string(c);
  }
  return list;
}

// In short mode every benchmark runs a fixed number of solves (two passes over its set), so the
// whole run takes seconds and is the same work every time.
void RegisterAll(bool short_mode) {
  auto fixed = [&](benchmark::internal::Benchmark* b, const ProblemSet& set) {
    b->UseManualTime();
    if (short_mode) b->Iterations(static_cast<benchmark::IterationCount>(2 * set.demands.size()));
  };
  std::vector<std::shared_ptr<const ProblemSet>> sets;
  for (const Size& size : kRandomSizes) {
    for (bool trajectory : {false, true}) {
      sets.push_back(std::make_shared<const ProblemSet>(RandomFamily(size.axes, size.actuators, trajectory)));
    }
    const auto& cold = sets[sets.size() - 2];
    for (BaselineKind kind : kFixedEffectivenessBaselines) {
      const std::string name = "baseline/" + std::string(BaselineName(kind)) + "/" + SizeTag(size.axes, size.actuators);
      fixed(benchmark::RegisterBenchmark(name.c_str(), BM_Baseline, kind, cold), *cold);
    }
    const auto new_b = std::make_shared<const ProblemSet>(NewEffectivenessFamily(size.axes, size.actuators));
    const std::string name = "baseline/" + std::string(BaselineName(BaselineKind::kLltFormFactorSolve)) + "/" +
                             SizeTag(size.axes, size.actuators);
    fixed(benchmark::RegisterBenchmark(name.c_str(), BM_Baseline, BaselineKind::kLltFormFactorSolve, new_b), *new_b);
  }
  for (ProblemSet& set : ChangingProblemSets()) sets.push_back(std::make_shared<const ProblemSet>(std::move(set)));
  for (ProblemSet& set : VehicleSets()) sets.push_back(std::make_shared<const ProblemSet>(std::move(set)));
  for (ProblemSet& set : LibraryVehicleSets()) sets.push_back(std::make_shared<const ProblemSet>(std::move(set)));
  // The per-cycle interface on the random families of two sizes: "<allocator>/per-cycle/<set>".
  std::vector<std::shared_ptr<const ProblemSet>> per_cycle_sets;
  for (const auto& set : sets) {
    const bool random_family = set->name.find("vehicle/") == std::string::npos && set->name.find("library/") == std::string::npos;
    if (random_family && (set->name.ends_with("(5,8)") || set->name.ends_with("(6,16)"))) per_cycle_sets.push_back(set);
  }
  for (const auto& entry : reference::AllAllocators().entries()) {
    for (const auto& set : sets) {
      const std::string name = entry.name + "/" + set->name;
      fixed(benchmark::RegisterBenchmark(name.c_str(), BM_Allocator, entry.name, entry.create, set, false), *set);
    }
    for (const auto& set : per_cycle_sets) {
      const std::string name = entry.name + "/per-cycle/" + set->name;
      fixed(benchmark::RegisterBenchmark(name.c_str(), BM_Allocator, entry.name, entry.create, set, true), *set);
    }
  }
  // What the factor cache's size buys (BoxActiveSetOptions::factor_cache_entries, default
  // kDefaultFactorCacheEntries): the exact WLS allocators with none and with 256, on the random
  // families with a fixed B, "<allocator>@factor-cache-<entries>/<set>".
  for (const auto& set : per_cycle_sets) {
    if (set->changes_effectiveness()) continue;
    for (int entries : {0, 256}) {
      for (WarmStart warm : {WarmStart::kCold, WarmStart::kWarm}) {
        ActiveSetWlsOptions options = ActiveSetWlsOptionsFor<double>();
        options.active_set.factor_cache_entries = entries;
        const std::string allocator = std::string(warm == WarmStart::kWarm ? "warm-" : "") + "active-set-wls@factor-cache-" +
                                      std::to_string(entries);
        const BenchAllocator::Factory create = [warm, options] { return MakeActiveSetWls<double>(warm, options); };
        const std::string name = allocator + "/" + set->name;
        fixed(benchmark::RegisterBenchmark(name.c_str(), BM_Allocator, allocator, create, set, false), *set);
      }
    }
  }
}

}  // namespace
}  // namespace ftalloc::bench

int main(int argc, char** argv) {
  if (!ftalloc::LinkedEigenAllocatorIsLibrarys()) {
    std::fprintf(stderr, "allocator_latency: the Eigen allocator linked is not ftalloc's (docs/library.md)\n");
    return 70;
  }
  std::string plugin_error;  // FTALLOC_PLUGINS: plugin allocators join every set
  if (!ftalloc::plugins::LoadPluginsFromEnvironment(ftalloc::reference::AllAllocators(), &plugin_error)) {
    std::fprintf(stderr, "allocator_latency: %s\n", plugin_error.c_str());
    return 2;
  }
  // Our one flag, taken out before Google Benchmark reads the rest.
  bool short_mode = false;
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--ftalloc_mode=short") == 0) {
      short_mode = true;
    } else if (std::strcmp(argv[i], "--ftalloc_mode=full") == 0) {
      short_mode = false;
    } else if (std::strncmp(argv[i], "--ftalloc_mode", 14) == 0) {
      std::fprintf(stderr, "%s: --ftalloc_mode is short or full\n", argv[i]);
      return 2;
    } else {
      argv[kept++] = argv[i];
    }
  }
  argc = kept;
  const bool extra_solve = ftalloc::bench::ExtraSolveRequested();
  benchmark::AddCustomContext("ftalloc_mode", short_mode ? "short" : "full");
  benchmark::AddCustomContext("ftalloc_slowdown", extra_solve ? "extra-solve" : "none");
  benchmark::AddCustomContext("ftalloc_pinned_cpus", ftalloc::bench::PinnedCpus());
  benchmark::AddCustomContext("ftalloc_compiler", __VERSION__);  // instruction counts depend on it
  benchmark::AddCustomContext("ftalloc_git_commit", ftalloc::reference::GitCommit());
  benchmark::AddCustomContext("ftalloc_allocation_counting", ftalloc::testing::AllocationCountingMethod());
  benchmark::AddCustomContext("ftalloc_seeds", "random families 20261213+100m+n (mt19937); vehicles 20261213+1000v+10f+kind (mt19937_64)");
  ftalloc::bench::RegisterAll(short_mode);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (ftalloc::plugins::PluginDefectCount() == 0) return 0;
  ftalloc::plugins::PrintPluginDefects(stderr);  // a plugin's defective answers are never timed silently
  return 3;
}
