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

struct RegisteredAllocator {
  std::string name;
  std::string summary;
  AllocatorTraits traits;
  std::function<std::unique_ptr<Allocator>()> create;  // with default options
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

  const RegisteredAllocator* Find(std::string_view name) const;
  std::unique_ptr<Allocator> Create(std::string_view name) const;  // nullptr if unknown
  const std::vector<RegisteredAllocator>& entries() const { return entries_; }
  std::vector<std::string> names() const;

 private:
  std::vector<RegisteredAllocator> entries_;
};

// Adds the allocators defined in ftalloc::algorithms. Called once by Registry::Global().
void RegisterBuiltinAllocators(Registry& registry);

}  // namespace ftalloc
