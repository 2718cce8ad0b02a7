#include "bench_allocator.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "ftalloc/reference/all_allocators.h"

namespace ftalloc::bench {

bool ExtraSolveRequested() {
  const char* value = std::getenv("FTALLOC_BENCH_SLOWDOWN");
  if (value == nullptr || *value == '\0') return false;
  if (std::strcmp(value, "extra-solve") == 0) return true;
  std::fprintf(stderr, "FTALLOC_BENCH_SLOWDOWN=%s: the only slowdown is \"extra-solve\"\n", value);
  std::exit(2);
}

BenchAllocator::BenchAllocator(const std::string& name)
    : BenchAllocator(name, ExtraSolveRequested()) {}

BenchAllocator::BenchAllocator(const std::string& name, bool extra_solve)
    : allocator_(reference::AllAllocators().Create(name)) {
  if (allocator_ && extra_solve) shadow_ = reference::AllAllocators().Create(name);
}

BenchAllocator::BenchAllocator(const Factory& create) : allocator_(create()) {
  if (allocator_ && ExtraSolveRequested()) shadow_ = create();
}

void BenchAllocator::Announce(Allocator& allocator, const ProblemSet& set, std::size_t k, Solution* solution) noexcept {
  if (set.changes_effectiveness()) allocator.set_effectiveness(set.effectiveness[k], solution);
  if (set.health.empty()) return;
  const auto& now = set.health[k];
  const auto& before = set.health[(k + set.health.size() - 1) % set.health.size()];
  for (std::size_t j = 0; j < now.size(); ++j) {
    if (now[j].effectiveness != before[j].effectiveness || now[j].range != before[j].range ||
        now[j].stuck != before[j].stuck) {
      allocator.set_health(now, solution);
      return;
    }
  }
}

}  // namespace ftalloc::bench
