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

}  // namespace ftalloc::bench
