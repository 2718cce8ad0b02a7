// Latency that can rank and exclude: measured on a thread pinned to one CPU, over repeated
// passes, summarised so that one disturbed pass cannot decide.
#pragma once

#include <vector>

namespace ftalloc::reference {

// Pins the calling thread to one CPU of its allowed set for its lifetime, and restores the
// previous set after: the highest numbered (CPU 0 takes most interrupts) for rank 0, the next
// lower for rank 1, and so on round the set.
class PinnedThread {
 public:
  explicit PinnedThread(int rank = 0);
  ~PinnedThread();
  PinnedThread(const PinnedThread&) = delete;
  PinnedThread& operator=(const PinnedThread&) = delete;

  bool pinned() const { return cpu_ >= 0; }
  int cpu() const { return cpu_; }  // −1 when sched_setaffinity failed or is unavailable

 private:
  alignas(8) unsigned char previous_[128];  // the cpu_set_t before pinning
  int cpu_ = -1;
};

// The number of CPUs the process may run on (sched_getaffinity; 1 when unknown).
int AllowedCpuCount();

struct LatencySummary {
  double p50_us = 0.0;  // median of every sample of every pass
  // The median over passes of each pass's p99: one pass slowed by another process moves it
  // only if most passes are; the p99 of one pass needs ≥ 100 samples to be more than its maximum.
  double p99_us = 0.0;
  std::vector<double> pass_p99_us;  // each pass's p99, in pass order
};

// samples[r]: the µs of every allocate() of pass r.
LatencySummary SummariseLatency(const std::vector<std::vector<double>>& samples);

}  // namespace ftalloc::reference
