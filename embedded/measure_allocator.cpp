// The image of one allocator: FTALLOC_BUILTIN_INDEX picks it from builtin_allocators.h, so that
// the image links that allocator alone; −1 builds the harness without an allocator, the size the
// others are measured against. It solves every problem of problem_set/problem_set.inc in order
// with one instance and prints, per problem, the status, core-clock ticks, stack depth, heap
// calls, whether the answer is sound, and u (the bits of each entry). embedded/image_run.py runs
// it under QEMU and judges the lines; embedded/README.md has the format.
#include <cmath>
#include <cstdint>
#include <memory>
#include <string_view>

#include "builtin_allocators.h"
#include "problem_record.h"
#include "problem_set/problem_set.inc"
#include "target_probe.h"

namespace {

using namespace ftalloc;
using namespace ftalloc::embedded;

struct Measured {
  Status status = Status::kNotRun;
  std::uint32_t ticks = 0;
  std::size_t stack_bytes = 0;
};

// One allocate() between two clock reads, on a painted stack.
__attribute__((noinline)) Measured MeasuredSolve(Allocator& allocator, const Problem& problem, Solution* solution) {
  const void* stack_pointer;
  __asm volatile("mov %0, sp" : "=r"(stack_pointer));
  PaintStackBelow(stack_pointer);
  Measured measured;
  const std::uint32_t start = ClockNow();
  measured.status = allocator.allocate(problem, solution);
  measured.ticks = TicksBetween(start, ClockNow());
  measured.stack_bytes = StackUsedBelow(stack_pointer);
  return measured;
}

// Finite, within the bounds, a failed actuator at 0 and a stuck one at its command.
bool Sound(const Problem& p, const Solution& s, Status status) {
  if (status == Status::kInvalidInput || status == Status::kNotRun || s.u.size() != p.actuators()) return false;
  for (int j = 0; j < p.actuators(); ++j) {
    const ActuatorHealth& h = p.health[static_cast<std::size_t>(j)];
    if (!std::isfinite(s.u[j]) || s.u[j] < p.lower[j] || s.u[j] > p.upper[j]) return false;
    if (h.effectiveness == 0.0 && s.u[j] != 0.0) return false;
    if (h.stuck.has_value() && s.u[j] != *h.stuck) return false;
  }
  return true;
}

void PrintAnswer(int k, const Measured& measured, long heap_calls, bool sound, bool first_of_size,
                 const Solution& solution) {
  Line line;
  line.Text("answer ").Int(k).Text(" ").Int(static_cast<long>(measured.status)).Text(" ").Int(measured.ticks);
  line.Text(" ").Int(static_cast<long>(measured.stack_bytes)).Text(" ").Int(heap_calls);
  line.Text(" ").Int(sound ? 1 : 0).Text(" ").Int(first_of_size ? 1 : 0);
  line.Text(" u");
  for (Eigen::Index j = 0; j < solution.u.size(); ++j) line.Text(" ").Hex(solution.u[j]);
  line.Text(" tau");
  for (Eigen::Index i = 0; i < solution.tau_achieved.size(); ++i) line.Text(" ").Hex(solution.tau_achieved[i]);
  line.End();
}

// False, but not known to the compiler: the harness image links the printing and the checks
// too, so that its size is the part of every image that is not the allocator.
volatile bool print_in_the_harness = false;

void SolveTheSet([[maybe_unused]] Allocator* allocator) {
  SetHarnessAllocating(true);  // the caller's objects; what allocate() adds to them is the allocator's
  Problem problem;
  Solution solution;
  SetHarnessAllocating(false);
  const double* record = kProblemRecords;
  int axes = -1, actuators = -1;
  for (int k = 0; k < kProblemCount; ++k) {
    SetHarnessAllocating(true);
    record += ReadProblemRecord(record, &problem);
    SetHarnessAllocating(false);
    if (allocator == nullptr) {
      if (print_in_the_harness) {
        // Through a pointer the compiler cannot follow: else it sees the solution stay empty
        // and drops the printing of u and τ, which every other image then pays for.
        Solution* volatile unknown = &solution;
        PrintAnswer(k, Measured{}, 0, Sound(problem, *unknown, Status::kExact), false, *unknown);
      }
      continue;
    }
    const bool first_of_size = problem.axes() != axes || problem.actuators() != actuators;
    axes = problem.axes();
    actuators = problem.actuators();
    const long calls_before = Heap().calls;
    const Measured measured = MeasuredSolve(*allocator, problem, &solution);
    const long heap_calls = Heap().calls - calls_before;
    PrintAnswer(k, measured, heap_calls, Sound(problem, solution, measured.status), first_of_size, solution);
  }
}

}  // namespace

int main() {
  StartClock();
  constexpr std::uint32_t kLoopTurns = 1000000;  // two instructions each
  Line().Text("calibration ").Int(2 * static_cast<long>(kLoopTurns)).Text(" ").Int(CalibrationTicks(kLoopTurns)).End();
  Line().Text("problems ").Int(kProblemCount).End();
  std::unique_ptr<Allocator> allocator;
  ResetHeapPeak();
#if FTALLOC_BUILTIN_INDEX >= 0
  allocator = builtin::MakeBuiltin<FTALLOC_BUILTIN_INDEX>();
  Line().Text("allocator ").Text(allocator->name()).Text(" ").Int(allocator->traits().allocation_free ? 1 : 0).End();
#else
  Line().Text("allocator none 0").End();
#endif
  SolveTheSet(allocator.get());
  Line().Text("heap_peak ").Int(static_cast<long>(Heap().peak - Heap().at_reset)).End();
  Line().Text("end").End();
  return 0;
}
