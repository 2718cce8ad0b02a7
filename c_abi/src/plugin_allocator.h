// One plugin allocator (ftalloc/plugin.h) behind ftalloc's Allocator interface: the host hands
// it the effective problem as plain arrays and checks what it returns.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ftalloc/allocator.h"
#include "ftalloc/plugin.h"

namespace ftalloc::plugins {

// A registered plugin allocator: its description as the plugin gave it, the strings copied.
struct PluginAllocatorType {
  std::string library;  // the path it was loaded from
  std::string name, summary;
  ftalloc_plugin_allocator api;  // api.name and api.summary point into the strings above
};

class PluginAllocator final : public Allocator {
 public:
  // Takes ownership of `instance` (api.create's), destroyed with api.destroy.
  PluginAllocator(std::shared_ptr<const PluginAllocatorType> type, void* instance);
  ~PluginAllocator() override;
  PluginAllocator(const PluginAllocator&) = delete;
  PluginAllocator& operator=(const PluginAllocator&) = delete;

  std::string_view name() const noexcept override { return type_->name; }
  std::string_view summary() const noexcept override { return type_->summary; }
  AllocatorTraits traits() const noexcept override;
  void reset() noexcept override;

 protected:
  // Calls the plugin; a status it may not return, or a command not finite or outside the box,
  // is its defect: recorded (plugin_defects.h), u set to u_p clamped into the box, status
  // kNumericalFailure and the message naming the defect.
  Status DoAllocate(const EffectiveProblem& problem, Solution* solution) override;

 private:
  std::shared_ptr<const PluginAllocatorType> type_;
  void* instance_;
  std::vector<unsigned char> free_;  // the problem's free flags as bytes, n
};

// Why `u` (from the plugin, for `problem`) breaks the contract, written into `what`; false when
// it does not.
bool FindDefect(int status, const ftalloc_plugin_problem& problem, const double* u, char* what, std::size_t size);

}  // namespace ftalloc::plugins
