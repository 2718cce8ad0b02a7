// The allocator a benchmark drives: a registered allocator, or — to prove that the regression
// gate catches a slowdown — the same allocator made deliberately slower without touching
// algorithms/.
//
// FTALLOC_BENCH_SLOWDOWN=extra-solve (environment, read when the allocator is created): every
// cycle first solves the same problem with a second, private instance of the allocator (its own
// warm-start state, its own factorisations) and throws that answer away, then solves with the
// real one. Results, iterations and allocations are those of the real instance; the cost of a
// cycle roughly doubles, as an accidental extra refactorisation per cycle would make it.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "ftalloc/allocator.h"
#include "problem_families.h"

namespace ftalloc::bench {

class BenchAllocator {
 public:
  // nullptr-equivalent (ok() false) when `name` is not registered.
  explicit BenchAllocator(const std::string& name);
  // Same, with the slowdown given explicitly rather than read from the environment.
  BenchAllocator(const std::string& name, bool extra_solve);
  // An allocator made by `create` (one not in the registry: other options), the slowdown read
  // from the environment.
  using Factory = std::function<std::unique_ptr<Allocator>()>;
  explicit BenchAllocator(const Factory& create);

  bool ok() const { return allocator_ != nullptr; }
  bool extra_solve() const { return shadow_ != nullptr; }
  const Allocator& allocator() const { return *allocator_; }
  Allocator& allocator() { return *allocator_; }

  Status Solve(const Problem& problem, Solution* solution) noexcept {
    if (shadow_) shadow_->allocate(problem, &shadow_solution_);
    return allocator_->allocate(problem, solution);
  }
  // The per-cycle interface (Allocator::set_vehicle, then per demand the set's changes
  // announced and allocate(τ)): SetVehicle once, then Cycle(set, k) for demand k.
  bool SetVehicle(const Problem& vehicle) noexcept {
    if (shadow_) shadow_->set_vehicle(vehicle, &shadow_solution_);
    return allocator_->set_vehicle(vehicle, &announce_solution_);
  }
  Status Cycle(const ProblemSet& set, std::size_t k, Solution* solution) noexcept {
    if (shadow_) {
      Announce(*shadow_, set, k, &shadow_solution_);
      shadow_->allocate(set.demands[k], &shadow_solution_);
    }
    Announce(*allocator_, set, k, &announce_solution_);
    return allocator_->allocate(set.demands[k], solution);
  }
  void Reset() noexcept {
    allocator_->reset();
    if (shadow_) shadow_->reset();
  }

 private:
  // Before demand k: set_effectiveness where the set changes B, set_health where the health
  // differs from demand k − 1's (cyclically).
  static void Announce(Allocator& allocator, const ProblemSet& set, std::size_t k, Solution* solution) noexcept;

  std::unique_ptr<Allocator> allocator_;
  Solution announce_solution_;
  std::unique_ptr<Allocator> shadow_;  // set only with the deliberate slowdown
  Solution shadow_solution_;
};

// True when FTALLOC_BENCH_SLOWDOWN is "extra-solve". Any other non-empty value is an error
// reported on stderr, and the process exits with status 2: a misspelt slowdown must not pass
// as a clean run.
bool ExtraSolveRequested();

}  // namespace ftalloc::bench
