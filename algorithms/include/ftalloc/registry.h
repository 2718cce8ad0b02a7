// Named factories for every allocator, so that tests, benchmarks, the CLI and the report pick
// up a new allocator from one registration line.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "ftalloc/allocator.h"

namespace ftalloc {

// What the harness knows about the vehicle or problem an allocator is made for. Allocators
// that take a setting from it say so in their registration; the others ignore it.
struct AllocatorConfig {
  // One priority level per row of B, lower met first (PrioritizedOptions::axis_priority);
  // empty: the allocator's own default.
  std::vector<int> axis_priority;
};

struct RegisteredAllocator {
  std::string name;
  std::string summary;
  AllocatorTraits traits;  // of the default instance (priorities may make the answer kHeuristic)
  std::function<std::unique_ptr<Allocator>()> create;  // with default options
  // Set when the allocator takes AllocatorConfig::axis_priority (the prioritized allocators).
  std::function<std::unique_ptr<Allocator>(const AllocatorConfig&)> create_configured;

  bool takes_axis_priority() const { return static_cast<bool>(create_configured); }
  // create_configured(config) when it exists and config.axis_priority is not empty; else create().
  std::unique_ptr<Allocator> Create(const AllocatorConfig& config) const;
};

class Registry {
 public:
  // The process-wide registry, holding every allocator of ftalloc::algorithms (see
  // RegisterBuiltinAllocators). Targets with other dependencies (the Ceres allocator) add
  // theirs with their own Register…() function.
  static Registry& Global();

  // Registers a factory; name, summary and traits are read from one instance it creates.
  // Returns false (and changes nothing) when the name is already taken.
  bool Add(std::function<std::unique_ptr<Allocator>()> factory);
  // The same, for an allocator that also takes AllocatorConfig (see RegisteredAllocator).
  bool Add(std::function<std::unique_ptr<Allocator>()> factory,
           std::function<std::unique_ptr<Allocator>(const AllocatorConfig&)> configured_factory);

  const RegisteredAllocator* Find(std::string_view name) const;
  std::unique_ptr<Allocator> Create(std::string_view name) const;  // nullptr if unknown
  // Configured for a vehicle or problem (RegisteredAllocator::Create); nullptr if unknown.
  std::unique_ptr<Allocator> Create(std::string_view name, const AllocatorConfig& config) const;
  const std::vector<RegisteredAllocator>& entries() const { return entries_; }
  std::vector<std::string> names() const;

 private:
  std::vector<RegisteredAllocator> entries_;
};

// Adds the allocators defined in ftalloc::algorithms. Called once by Registry::Global().
void RegisterBuiltinAllocators(Registry& registry);

}  // namespace ftalloc
