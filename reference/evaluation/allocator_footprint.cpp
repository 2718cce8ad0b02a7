#include "ftalloc/reference/allocator_footprint.h"

#include <cstdint>
#include <cstdlib>
#include <vector>

#include "allocation_counter.h"

namespace ftalloc::reference {
namespace {

std::size_t HeapInUse() { return static_cast<std::size_t>(testing::HeapBytesInUse()); }

// True when HeapInUse() sees a block of known size (the counter's hooks may fail to install
// under a sanitizer).
bool HeapIsReadable() {
  constexpr std::size_t kProbe = 4096;
  const std::size_t before = HeapInUse();
  void* volatile block = std::malloc(kProbe);
  const std::size_t during = HeapInUse();
  std::free(block);
  return block != nullptr && during >= before + kProbe;
}

// A deterministic B ∈ [−1, 1]^(m×n) (a linear congruential sequence), bounds [−1, 1].
Problem ProbeProblem(int axes, int actuators) {
  Problem problem;
  problem.B.resize(axes, actuators);
  std::uint32_t state = 12345u;
  for (Eigen::Index k = 0; k < problem.B.size(); ++k) {
    state = state * 1664525u + 1013904223u;
    problem.B.data()[k] = 2.0 * (state >> 8) / double(1u << 24) - 1.0;
  }
  problem.lower = Eigen::VectorXd::Constant(actuators, -1.0);
  problem.upper = Eigen::VectorXd::Constant(actuators, 1.0);
  problem.tau = problem.B * Eigen::VectorXd::LinSpaced(actuators, -0.5, 0.5);
  return problem;
}

// The probes: attainable, far out of reach, actuator 0 failed, actuator 1 stuck, rate-limited.
std::vector<Problem> ProbeProblems(int axes, int actuators) {
  const Problem base = ProbeProblem(axes, actuators);
  std::vector<Problem> probes(5, base);
  probes[1].tau = 10.0 * base.B.cwiseAbs().rowwise().sum();
  probes[2].health.assign(actuators, ActuatorHealth{});
  probes[2].health[0].effectiveness = 0.0;
  probes[3].health.assign(actuators, ActuatorHealth{});
  if (actuators > 1) probes[3].health[1].stuck = 0.2;
  probes[4].previous_command = Eigen::VectorXd::Zero(actuators);
  probes[4].rate_limit = Eigen::VectorXd::Constant(actuators, 10.0);
  probes[4].cycle_time = 0.01;
  return probes;
}

// Counts the heap's bytes for its lifetime.
struct CountingHeapBytes {
  CountingHeapBytes() { testing::CountHeapBytes(true); }
  ~CountingHeapBytes() { testing::CountHeapBytes(false); }
};

}  // namespace

std::optional<AllocatorFootprint> MeasureFootprint(const RegisteredAllocator& allocator, int axes, int actuators) {
  const CountingHeapBytes counting;
  if (!HeapIsReadable()) return std::nullopt;
  const std::vector<Problem> probes = ProbeProblems(axes, actuators);
  // The Solution's own storage is not the allocator's: a first instance sizes it, outside.
  Solution solution;
  {
    std::unique_ptr<Allocator> first = allocator.create();
    if (!first) return std::nullopt;
    for (const Problem& probe : probes) first->allocate(probe, &solution);
  }
  const std::size_t before = HeapInUse();
  std::unique_ptr<Allocator> instance = allocator.create();
  AllocatorFootprint footprint{axes, actuators, HeapInUse() - before, 0};
  std::size_t held = footprint.created_bytes;
  for (int pass = 0; pass < 2; ++pass) {
    for (const Problem& probe : probes) {
      instance->allocate(probe, &solution);
      const std::size_t now = HeapInUse();
      if (now > before + held) held = now - before;
    }
  }
  footprint.sized_bytes = held;
  return footprint;
}

}  // namespace ftalloc::reference
