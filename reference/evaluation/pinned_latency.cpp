#include "ftalloc/reference/pinned_latency.h"

#include <algorithm>
#include <cstring>

#include "ftalloc/reference/percentile.h"

#if defined(__linux__)
#include <sched.h>
#endif

namespace ftalloc::reference {

#if defined(__linux__)
static_assert(sizeof(cpu_set_t) <= 128, "cpu_set_t fits PinnedThread::previous_");

PinnedThread::PinnedThread(int rank) {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) return;
  std::memcpy(previous_, &allowed, sizeof allowed);
  std::vector<int> cpus;  // highest first
  for (int cpu = CPU_SETSIZE - 1; cpu >= 0; --cpu) {
    if (CPU_ISSET(cpu, &allowed)) cpus.push_back(cpu);
  }
  if (cpus.empty() || rank < 0) return;
  const int chosen = cpus[static_cast<std::size_t>(rank) % cpus.size()];
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(chosen, &one);
  if (sched_setaffinity(0, sizeof one, &one) == 0) cpu_ = chosen;
}

int AllowedCpuCount() {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) return 1;
  return std::max(1, CPU_COUNT(&allowed));
}

PinnedThread::~PinnedThread() {
  if (cpu_ < 0) return;
  cpu_set_t previous;
  std::memcpy(&previous, previous_, sizeof previous);
  sched_setaffinity(0, sizeof previous, &previous);
}
#else
PinnedThread::PinnedThread(int) {}
PinnedThread::~PinnedThread() {}
int AllowedCpuCount() { return 1; }
#endif

LatencySummary SummariseLatency(const std::vector<std::vector<double>>& samples) {
  LatencySummary summary;
  std::vector<double> all;
  for (const std::vector<double>& pass : samples) {
    all.insert(all.end(), pass.begin(), pass.end());
    summary.pass_p99_us.push_back(Percentile(pass, 0.99));
  }
  summary.p50_us = Percentile(all, 0.50);
  summary.p99_us = Percentile(summary.pass_p99_us, 0.50);
  return summary;
}

}  // namespace ftalloc::reference
