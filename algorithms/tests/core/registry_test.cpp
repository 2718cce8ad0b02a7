// The registry: every built-in allocator is registered under its name, created fresh on
// request, configured for a vehicle's axis priorities where it takes them, and a name can be
// taken only once.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "pseudo_inverse.h"
#include "ftalloc/registry.h"
#include "random_problems.h"

namespace ftalloc::test {
namespace {

using ::testing::Contains;

TEST(Registry, HoldsThePseudoInverseFamily) {
  const std::vector<std::string> names = Registry::Global().names();
  for (const std::string& name : kPseudoInverseFamily) {
    EXPECT_THAT(names, Contains(name));
    EXPECT_NE(Registry::Global().Find(name), nullptr) << name;
  }
}

TEST(Registry, CreatesAllocatorsNamedAsRegistered) {
  ASSERT_FALSE(Registry::Global().entries().empty());
  for (const RegisteredAllocator& entry : Registry::Global().entries()) {
    std::unique_ptr<Allocator> allocator = Registry::Global().Create(entry.name);
    ASSERT_NE(allocator, nullptr) << entry.name;
    EXPECT_EQ(allocator->name(), entry.name);
    EXPECT_EQ(allocator->summary(), entry.summary) << entry.name;
    EXPECT_FALSE(entry.summary.empty()) << entry.name;
    EXPECT_EQ(allocator->traits().solves, entry.traits.solves) << entry.name;
    EXPECT_EQ(allocator->traits().allocation_free, entry.traits.allocation_free) << entry.name;
    EXPECT_EQ(allocator->traits().warm_start, entry.traits.warm_start) << entry.name;
  }
}

TEST(Registry, CreatesAFreshInstanceEachTime) {
  std::unique_ptr<Allocator> first = Registry::Global().Create("pseudo-inverse");
  std::unique_ptr<Allocator> second = Registry::Global().Create("pseudo-inverse");
  ASSERT_NE(first, nullptr);
  EXPECT_NE(first.get(), second.get());
}

TEST(Registry, DeclaresThePseudoInverseFamilyHeuristic) {
  for (const std::string& name : kPseudoInverseFamily) {
    std::unique_ptr<Allocator> allocator = Registry::Global().Create(name);
    ASSERT_NE(allocator, nullptr) << name;
    EXPECT_EQ(allocator->traits().solves, ProblemClass::kHeuristic) << name;
    EXPECT_EQ(Registry::Global().Find(name)->traits.solves, ProblemClass::kHeuristic) << name;
  }
}

TEST(Registry, RejectsADuplicateNameAndChangesNothing) {
  Registry& registry = Registry::Global();
  const std::size_t before = registry.entries().size();
  EXPECT_FALSE(registry.Add([] {
    return std::make_unique<PseudoInverseAllocator>(PseudoInverseMethod::kEigenMatrix, PseudoInverseWeights::kUnit,
                                                    PseudoInverseCaching::kWhileSameActuators);
  }));
  EXPECT_EQ(registry.entries().size(), before);

  Registry local;
  EXPECT_TRUE(local.Add([] { return std::make_unique<ClippedPseudoInverseAllocator>(); }));
  EXPECT_FALSE(local.Add([] { return std::make_unique<ClippedPseudoInverseAllocator>(); }));
  EXPECT_EQ(local.names(), std::vector<std::string>{"clipped-pseudo-inverse"});
}

TEST(Registry, RejectsAFactoryThatCreatesNothing) {
  Registry local;
  EXPECT_FALSE(local.Add([] { return std::unique_ptr<Allocator>(); }));
  EXPECT_TRUE(local.entries().empty());
}

TEST(Registry, ReturnsNullForAnUnknownName) {
  EXPECT_EQ(Registry::Global().Create("nope"), nullptr);
  EXPECT_EQ(Registry::Global().Find("nope"), nullptr);
  EXPECT_EQ(Registry::Global().Create(""), nullptr);
}

// Two rows that two actuators in [0, 1] cannot both meet: row 0 wants u1 + u2 = 2, row 1 u1 − u2 = 1.
Problem ConflictingRows() {
  Problem p;
  p.B = (Eigen::MatrixXd(2, 2) << 1, 1, 1, -1).finished();
  p.tau = Eigen::Vector2d(2, 1);
  p.lower = Eigen::Vector2d::Zero();
  p.upper = Eigen::Vector2d::Ones();
  return p;
}

TEST(Registry, OnlyTheGroupPrioritizedAllocatorsTakeAxisPriorities) {
  std::vector<std::string> takers;
  for (const RegisteredAllocator& entry : Registry::Global().entries()) {
    if (entry.takes_axis_priority()) takers.push_back(entry.name);
  }
  // prioritized-yaw-last is yaw last by definition: it keeps its groups whatever the vehicle says.
  EXPECT_EQ(takers, (std::vector<std::string>{"prioritized-allocation", "warm-prioritized-allocation"}));
}

TEST(Registry, AxisPrioritiesConfigureThePrioritizedAllocator) {
  const Problem p = ConflictingRows();
  for (const std::string name : {"prioritized-allocation", "warm-prioritized-allocation"}) {
    Solution by_default, row_0_first;
    std::unique_ptr<Allocator> configured = Registry::Global().Create(name, {{0, 1}});
    ASSERT_NE(configured, nullptr);
    EXPECT_EQ(configured->name(), name);
    EXPECT_EQ(configured->traits().solves, ProblemClass::kHeuristic) << "two groups: not the SLS problem";
    configured->allocate(p, &row_0_first);
    Registry::Global().Create(name)->allocate(p, &by_default);
    EXPECT_NEAR(row_0_first.tau_achieved[0], 2.0, 1e-9) << name << ": row 0 met first, u = (1, 1)";
    EXPECT_NEAR(row_0_first.tau_achieved[1], 0.0, 1e-9) << name;
    EXPECT_LT(by_default.tau_achieved[0], 1.9) << name << ": one group, the SLS answer u = (1, 0.5)";
  }
}

TEST(Registry, WithoutPrioritiesOrForOtherAllocatorsTheConfigChangesNothing) {
  const Problem p = ConflictingRows();
  for (const RegisteredAllocator& entry : Registry::Global().entries()) {
    Solution plain, empty_config, with_priorities;
    Registry::Global().Create(entry.name)->allocate(p, &plain);
    entry.Create(AllocatorConfig{})->allocate(p, &empty_config);
    EXPECT_EQ(plain.u, empty_config.u) << entry.name;
    if (entry.takes_axis_priority()) continue;
    Registry::Global().Create(entry.name, {{0, 1}})->allocate(p, &with_priorities);
    EXPECT_EQ(plain.u, with_priorities.u) << entry.name << " ignores axis priorities";
  }
}

TEST(Registry, AnEntryAddedWithAConfiguredFactoryTakesTheConfig) {
  Registry local;
  int configured_calls = 0;
  EXPECT_TRUE(local.Add([] { return std::make_unique<ClippedPseudoInverseAllocator>(); },
                        [&](const AllocatorConfig&) {
                          ++configured_calls;
                          return std::make_unique<ClippedPseudoInverseAllocator>();
                        }));
  ASSERT_TRUE(local.entries()[0].takes_axis_priority());
  local.Create("clipped-pseudo-inverse", {});
  EXPECT_EQ(configured_calls, 0) << "no priorities: the default factory";
  local.Create("clipped-pseudo-inverse", {{0}});
  EXPECT_EQ(configured_calls, 1);
  EXPECT_EQ(local.Create("nope", {{0}}), nullptr);
}

TEST(Registry, ListsNamesInRegistrationOrder) {
  const std::vector<std::string> names = Registry::Global().names();
  const auto& entries = Registry::Global().entries();
  ASSERT_EQ(names.size(), entries.size());
  for (std::size_t k = 0; k < names.size(); ++k) EXPECT_EQ(names[k], entries[k].name);
}

}  // namespace
}  // namespace ftalloc::test
