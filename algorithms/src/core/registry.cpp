#include "ftalloc/registry.h"

namespace ftalloc {

Registry& Registry::Global() {
  static Registry* registry = [] {
    auto* r = new Registry;
    RegisterBuiltinAllocators(*r);
    return r;
  }();
  return *registry;
}

bool Registry::Add(std::function<std::unique_ptr<Allocator>()> factory) { return Add(std::move(factory), {}); }

bool Registry::Add(std::function<std::unique_ptr<Allocator>()> factory,
                   std::function<std::unique_ptr<Allocator>(const AllocatorConfig&)> configured_factory) {
  std::unique_ptr<Allocator> probe = factory();
  if (probe == nullptr || Find(probe->name()) != nullptr) return false;
  entries_.push_back({std::string(probe->name()), std::string(probe->summary()), probe->traits(),
                      std::move(factory), std::move(configured_factory)});
  return true;
}

std::unique_ptr<Allocator> RegisteredAllocator::Create(const AllocatorConfig& config) const {
  if (config.axis_priority.empty() || !create_configured) return create();
  return create_configured(config);
}

const RegisteredAllocator* Registry::Find(std::string_view name) const {
  for (const RegisteredAllocator& entry : entries_) {
    if (entry.name == name) return &entry;
  }
  return nullptr;
}

std::unique_ptr<Allocator> Registry::Create(std::string_view name) const {
  const RegisteredAllocator* entry = Find(name);
  return entry == nullptr ? nullptr : entry->create();
}

std::unique_ptr<Allocator> Registry::Create(std::string_view name, const AllocatorConfig& config) const {
  const RegisteredAllocator* entry = Find(name);
  return entry == nullptr ? nullptr : entry->Create(config);
}

std::vector<std::string> Registry::names() const {
  std::vector<std::string> result;
  for (const RegisteredAllocator& entry : entries_) result.push_back(entry.name);
  return result;
}

}  // namespace ftalloc
