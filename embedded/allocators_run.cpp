// The image `allocators_run`: every registered allocator on the target, on a fixed problem set
// of the shipped sizes — (3,4), (6,8), (6,16) — attainable, far out of reach, actuator 0
// failed, actuator 1 stuck. Each answer must be finite, within the bounds, with the removed
// actuators at their command; an allocator that claims allocation_free must allocate nothing
// after its first call of each size (newlib's malloc counted through --wrap). Prints one line
// per allocator and exits 0 when all hold, 1 otherwise.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "ftalloc/registry.h"

extern "C" {
void* __real_malloc(std::size_t size);
void* __real_calloc(std::size_t count, std::size_t size);
void* __real_realloc(void* block, std::size_t size);
long ftalloc_heap_allocations = 0;  // calls of the malloc family since start-up
void* __wrap_malloc(std::size_t size) { ++ftalloc_heap_allocations; return __real_malloc(size); }
void* __wrap_calloc(std::size_t count, std::size_t size) { ++ftalloc_heap_allocations; return __real_calloc(count, size); }
void* __wrap_realloc(void* block, std::size_t size) { ++ftalloc_heap_allocations; return __real_realloc(block, size); }
}

namespace {

using ftalloc::Problem;

// A deterministic B ∈ [−1, 1]^(m×n) (a linear congruential sequence), bounds [−1, 1], τ = B u*
// with u* inside the box.
Problem Attainable(int axes, int actuators, std::uint32_t seed) {
  Problem p;
  p.B.resize(axes, actuators);
  std::uint32_t state = seed;
  for (Eigen::Index k = 0; k < p.B.size(); ++k) {
    state = state * 1664525u + 1013904223u;
    p.B.data()[k] = 2.0 * (state >> 8) / double(1u << 24) - 1.0;
  }
  p.lower = Eigen::VectorXd::Constant(actuators, -1.0);
  p.upper = Eigen::VectorXd::Constant(actuators, 1.0);
  p.tau = p.B * Eigen::VectorXd::LinSpaced(actuators, -0.5, 0.5);
  p.health.assign(static_cast<std::size_t>(actuators), ftalloc::ActuatorHealth{});
  return p;
}

std::vector<Problem> ProblemSet() {
  std::vector<Problem> set;
  const int sizes[3][2] = {{3, 4}, {6, 8}, {6, 16}};
  for (const auto& size : sizes) {
    const Problem base = Attainable(size[0], size[1], 2463534242u + static_cast<std::uint32_t>(size[1]));
    set.push_back(base);
    set.push_back(base);
    set.back().tau = 10.0 * base.B.cwiseAbs().rowwise().sum();  // far out of reach
    set.push_back(base);
    set.back().health[0].effectiveness = 0.0;                   // failed
    set.push_back(base);
    set.back().health[1].stuck = 0.2;                           // stuck
  }
  return set;
}

// Finite, within the bounds, the failed actuator at 0 and the stuck one at its command.
bool Sound(const Problem& p, const ftalloc::Solution& s, ftalloc::Status status) {
  if (status == ftalloc::Status::kInvalidInput || status == ftalloc::Status::kNotRun) return false;
  for (int j = 0; j < p.actuators(); ++j) {
    const ftalloc::ActuatorHealth& h = p.health[static_cast<std::size_t>(j)];
    if (!std::isfinite(s.u[j]) || s.u[j] < p.lower[j] || s.u[j] > p.upper[j]) return false;
    if (h.effectiveness == 0.0 && s.u[j] != 0.0) return false;
    if (h.stuck.has_value() && s.u[j] != *h.stuck) return false;
  }
  return true;
}

}  // namespace

int main() {
  const std::vector<Problem> set = ProblemSet();
  int failures = 0;
  for (const ftalloc::RegisteredAllocator& entry : ftalloc::Registry::Global().entries()) {
    auto allocator = entry.create();
    ftalloc::Solution solution;
    int sound = 0;
    long after_first = 0;
    for (std::size_t k = 0; k < set.size(); ++k) {
      const bool first_of_size = k % 4 == 0;
      const long before = ftalloc_heap_allocations;
      if (Sound(set[k], solution, allocator->allocate(set[k], &solution))) ++sound;
      if (!first_of_size) after_first += ftalloc_heap_allocations - before;
    }
    const bool heap_ok = !entry.traits.allocation_free || after_first == 0;
    const bool ok = sound == static_cast<int>(set.size()) && heap_ok;
    failures += ok ? 0 : 1;
    std::printf("%s %s: %d/%d sound, %ld heap allocations after the first call%s\n", ok ? "ok" : "FAILED",
                entry.name.c_str(), sound, static_cast<int>(set.size()), after_first,
                entry.traits.allocation_free ? " (allocation-free)" : "");
  }
  std::printf("%d allocators, %d failed\n", static_cast<int>(ftalloc::Registry::Global().entries().size()), failures);
  return failures == 0 ? 0 : 1;
}
