// The registry: every built-in allocator is registered under its name, created fresh on
// request, and a name can be taken only once.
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

TEST(Registry, ListsNamesInRegistrationOrder) {
  const std::vector<std::string> names = Registry::Global().names();
  const auto& entries = Registry::Global().entries();
  ASSERT_EQ(names.size(), entries.size());
  for (std::size_t k = 0; k < names.size(); ++k) EXPECT_EQ(names[k], entries[k].name);
}

}  // namespace
}  // namespace ftalloc::test
