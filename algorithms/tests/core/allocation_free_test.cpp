// Zero heap allocation per cycle (DESIGN.md: `allocate` never allocates after the first call
// with the same dimensions), proven with the process-wide allocation counter. Every problem is
// built before the counted region, and nothing inside it asserts, so only allocate() counts.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdlib>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "allocation_counter.h"
#include "ftalloc/allocator.h"
#include "ftalloc/registry.h"
#include "random_problems.h"

namespace ftalloc::test {
namespace {

using ::ftalloc::testing::ScopedAllocationCounter;

// --- The counter itself, so that a zero below means something ------------------------------
// Results go through volatile pointers, so the compiler cannot elide the allocations.
void* volatile sink = nullptr;

TEST(AllocationCounter, CountsOperatorNew) {
  ScopedAllocationCounter counter;
  int* volatile allocated = new int(42);
  const auto count = counter.count();
  delete allocated;
  EXPECT_GE(count, 1u) << ftalloc::testing::AllocationCountingMethod();
}

TEST(AllocationCounter, CountsTheCMallocFamily) {
  std::uint64_t counts[6];
  {
    ScopedAllocationCounter counter;
    sink = std::malloc(24);
    counts[0] = counter.count();
    sink = std::realloc(sink, 4096);
    counts[1] = counter.count();
    std::free(sink);
    sink = std::calloc(3, 8);
    counts[2] = counter.count();
    std::free(sink);
    sink = std::aligned_alloc(64, 128);
    counts[3] = counter.count();
    std::free(sink);
    void* aligned = nullptr;
    if (posix_memalign(&aligned, 64, 256) == 0) sink = aligned;
    counts[4] = counter.count();
    std::free(sink);
    sink = ::operator new(100, std::align_val_t{128});
    counts[5] = counter.count();
    ::operator delete(sink, std::align_val_t{128});
  }
  for (int k = 0; k < 6; ++k) EXPECT_EQ(counts[k], static_cast<std::uint64_t>(k + 1)) << "call " << k;
}

TEST(AllocationCounter, CountsEigenAndStandardContainers) {
  std::uint64_t eigen_count = 0, vector_count = 0;
  {
    ScopedAllocationCounter counter;
    Eigen::MatrixXd matrix(7, 9);
    sink = matrix.data();
    eigen_count = counter.count();
    std::vector<double> values(100);
    sink = values.data();
    vector_count = counter.count() - eigen_count;
  }
  EXPECT_GE(eigen_count, 1u);
  EXPECT_GE(vector_count, 1u);
}

TEST(AllocationCounter, CountsNothingInAnEmptyRegion) {
  std::uint64_t count = 1;
  {
    ScopedAllocationCounter counter;
    count = counter.count();
  }
  EXPECT_EQ(count, 0u);
}

// --- The problems of one cycle set: 6 axes, 10 actuators ------------------------------------
constexpr int kAxes = 6;
constexpr int kActuators = 10;

struct CycleProblem {
  const char* what;
  Problem problem;
};

std::vector<CycleProblem> SameSizeProblems() {
  Rng rng(2024);
  std::vector<CycleProblem> set;
  const Problem healthy = RandomInteriorProblem(rng, kAxes, kActuators, false);
  set.push_back({"healthy", healthy});

  Problem faulted = healthy;  // same B, other weights: the pseudo-inverse is recomputed
  faulted.health = RandomDegradation(rng, kActuators, 0.2, 0.5);
  faulted.health[1].effectiveness = 0.0;
  faulted.health[4].stuck = 0.3;
  faulted.health[7].effectiveness = 1e-10;  // ω underflows to 0
  faulted.actuator_weight = RandomVector(rng, kActuators, 0.5, 2.0);
  faulted.preferred = RandomVector(rng, kActuators, -0.1, 0.1);
  set.push_back({"faulted", faulted});
  Problem weight_only = faulted;
  weight_only.fault_model = FaultModel::kWeightOnly;
  set.push_back({"faulted, weight-only", weight_only});

  Problem saturated = healthy;
  SetUnattainableDemand(rng, &saturated);
  set.push_back({"saturated", saturated});
  Problem saturated_faulted = faulted;
  SetUnattainableDemand(rng, &saturated_faulted);
  set.push_back({"saturated, faulted", saturated_faulted});
  Problem mildly_saturated = healthy;
  mildly_saturated.tau *= 3.0;  // redistribution takes several passes
  set.push_back({"mildly saturated", mildly_saturated});

  Problem zero_row = healthy;  // another B: recomputed again
  zero_row.B.row(3).setZero();
  zero_row.tau[3] = 0.4;
  set.push_back({"rank-deficient (zero row)", zero_row});
  Problem nearly_singular = healthy;
  nearly_singular.B.row(5) = nearly_singular.B.row(4) + 1e-12 * RandomMatrix(rng, 1, kActuators);
  set.push_back({"nearly singular", nearly_singular});
  set.push_back({"other B", RandomProblem(rng, kAxes, kActuators)});
  Problem rate_limited = saturated_faulted;  // bounds from the rate box ∩ the position box
  rate_limited.previous_command = RandomVector(rng, kActuators, -0.5, 0.5);
  rate_limited.rate_limit = Eigen::VectorXd::Constant(kActuators, 2.0);
  rate_limited.cycle_time = 0.05;
  set.push_back({"rate-limited", rate_limited});
  Problem rate_missing = rate_limited;  // a rate box that misses the position box
  rate_missing.previous_command[0] = 5.0;
  set.push_back({"rate-limited, boxes apart", rate_missing});

  Problem nan_tau = healthy;
  nan_tau.tau[2] = kNaN;
  set.push_back({"invalid: NaN in tau", nan_tau});
  Problem crossed = faulted;
  crossed.lower[3] = 0.9, crossed.upper[3] = -0.9;
  set.push_back({"invalid: lower > upper", crossed});
  Problem short_health = faulted;
  short_health.health.pop_back();
  set.push_back({"invalid: health size", short_health});
  Problem stuck_outside = faulted;
  stuck_outside.health[4].stuck = 7.0;
  set.push_back({"invalid: stuck outside bounds", stuck_outside});
  return set;
}

bool IsInvalid(const CycleProblem& entry) { return std::string(entry.what).starts_with("invalid"); }

std::vector<std::string> AllocationFreeNames() {
  std::vector<std::string> names;
  for (const RegisteredAllocator& entry : Registry::Global().entries())
    if (entry.traits.allocation_free) names.push_back(entry.name);
  return names;
}

class AllocationFree : public ::testing::TestWithParam<std::string> {
 protected:
  static constexpr int kMaxProblems = 32;
  static constexpr int kRounds = 5;

  void SetUp() override {
    allocator_ = Registry::Global().Create(GetParam());
    ASSERT_NE(allocator_, nullptr);
    ASSERT_LE(problems_.size(), static_cast<std::size_t>(kMaxProblems));
  }

  // kRounds passes over every problem; allocations and statuses per problem go into fixed
  // arrays, checked after the counted region.
  void RunCountedCycles() {
    ScopedAllocationCounter counter;
    for (int round = 0; round < kRounds; ++round) {
      for (std::size_t k = 0; k < problems_.size(); ++k) {
        const std::uint64_t before = counter.count();
        statuses_[k] = allocator_->allocate(problems_[k].problem, &solution_);
        allocations_[k] += counter.count() - before;
      }
    }
    total_ = counter.count();
  }

  void ExpectNoAllocationAndMeaningfulStatuses() {
    std::string by_problem;
    for (std::size_t k = 0; k < problems_.size(); ++k) {
      if (allocations_[k] != 0) {
        by_problem += std::string(problems_[k].what) + ": " + std::to_string(allocations_[k]) + "; ";
      }
      if (IsInvalid(problems_[k])) {
        EXPECT_EQ(statuses_[k], Status::kInvalidInput) << problems_[k].what;
      } else {
        EXPECT_TRUE(statuses_[k] == Status::kExact || statuses_[k] == Status::kBestEffort)
            << problems_[k].what << ": " << ToString(statuses_[k]);
      }
    }
    EXPECT_EQ(total_, 0u) << "heap allocations in " << kRounds << " rounds over "
                          << problems_.size() << " problems, by problem: " << by_problem;
  }

  std::unique_ptr<Allocator> allocator_;
  const std::vector<CycleProblem> problems_ = SameSizeProblems();
  Solution solution_;
  std::array<Status, kMaxProblems> statuses_{};
  std::array<std::uint64_t, kMaxProblems> allocations_{};
  std::uint64_t total_ = 0;
};

TEST_P(AllocationFree, RepeatedCyclesOnOneProblemDoNotAllocate) {
  const Problem& problem = problems_[1].problem;  // faulted
  allocator_->allocate(problem, &solution_);      // warm-up: sizes the storage
  std::uint64_t count = 0;
  Status status = Status::kNotRun;
  {
    ScopedAllocationCounter counter;
    for (int cycle = 0; cycle < 100; ++cycle) status = allocator_->allocate(problem, &solution_);
    count = counter.count();
  }
  EXPECT_EQ(count, 0u);
  EXPECT_TRUE(status == Status::kExact || status == Status::kBestEffort) << ToString(status);
}

// The documented contract: one call with these dimensions, then never again.
TEST_P(AllocationFree, CyclesOverVaryingProblemsDoNotAllocateAfterTheFirstCall) {
  allocator_->allocate(problems_[0].problem, &solution_);  // the one warm-up call
  RunCountedCycles();
  ExpectNoAllocationAndMeaningfulStatuses();
}

// Weaker: every problem seen once before counting. Separates "allocates on the first
// saturation / recomputation" from "allocates every time".
TEST_P(AllocationFree, CyclesOverVaryingProblemsDoNotAllocateOnceEachWasSeen) {
  for (const CycleProblem& entry : problems_) allocator_->allocate(entry.problem, &solution_);
  RunCountedCycles();
  ExpectNoAllocationAndMeaningfulStatuses();
}

// The counted problems exercise what they claim to (else a zero would prove little).
TEST(AllocationFreeProblems, CoverExactBestEffortRankLossAndInvalidCases) {
  for (const char* name : {"redistributed-pseudo-inverse", "redistributed-pseudo-inverse-f32"}) {
    std::unique_ptr<Allocator> allocator = Registry::Global().Create(name);
    ASSERT_NE(allocator, nullptr) << name;
    const std::vector<CycleProblem> problems = SameSizeProblems();
    int exact = 0, best_effort = 0, invalid = 0, rank_loss = 0, multi_pass = 0;
    for (const CycleProblem& entry : problems) {
      EXPECT_EQ(entry.problem.axes(), kAxes) << entry.what;
      EXPECT_EQ(entry.problem.actuators(), kActuators) << entry.what;
      Solution solution;
      const Status status = allocator->allocate(entry.problem, &solution);
      exact += status == Status::kExact;
      best_effort += status == Status::kBestEffort;
      invalid += status == Status::kInvalidInput;
      rank_loss += solution.IsUsable() && solution.rank < kAxes;
      multi_pass += solution.iterations >= 2;
    }
    EXPECT_GE(exact, 2) << name;
    EXPECT_GE(best_effort, 3) << name;
    EXPECT_EQ(invalid, 4) << name;
    EXPECT_GE(rank_loss, 2) << name;
    EXPECT_GE(multi_pass, 2) << name;
  }
}

// Every allocator that declares itself allocation-free is counted above — the float32 ones too.
TEST(AllocationFreeProblems, CountEveryFloatAllocator) {
  const std::vector<std::string> names = AllocationFreeNames();
  for (const char* name : {"clipped-pseudo-inverse-f32", "redistributed-pseudo-inverse-f32", "pseudo-inverse-qp-f32",
                           "active-set-wls-f32", "warm-active-set-wls-f32", "active-set-min-norm-f32",
                           "warm-active-set-min-norm-f32", "active-set-sls-f32", "eigen-pseudo-inverse-f32",
                           "pseudo-inverse-f32"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(EveryAllocationFreeAllocator, AllocationFree,
                         ::testing::ValuesIn(AllocationFreeNames()),
                         [](const auto& info) { return ParamName(info.param); });

}  // namespace
}  // namespace ftalloc::test
