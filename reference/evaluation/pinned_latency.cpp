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

PinnedThread::PinnedThread() {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) return;
  std::memcpy(previous_, &allowed, sizeof allowed);
  int chosen = -1;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (CPU_ISSET(cpu, &allowed)) chosen = cpu;
  }
  if (chosen < 0) return;
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(chosen, &one);
  if (sched_setaffinity(0, sizeof one, &one) == 0) cpu_ = chosen;
}

PinnedThread::~PinnedThread() {
  if (cpu_ < 0) return;
  cpu_set_t previous;
  std::memcpy(&previous, previous_, sizeof previous);
  sched_setaffinity(0, sizeof previous, &previous);
}
#else
PinnedThread::PinnedThread() {}
PinnedThread::~PinnedThread() {}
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
