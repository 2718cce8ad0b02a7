// Loading plugin allocators (ftalloc/plugin.h) into a registry, and what their answers did wrong.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "ftalloc/plugin.h"
#include "ftalloc/registry.h"

namespace ftalloc::plugins {

// dlopen()s the shared library at `path`, checks its ABI version and adds its allocators to
// `registry`. False with the reason in *error (the library not found, no
// ftalloc_plugin_register, another ABI version, a name already taken); allocators added before
// the failure stay. Installs the crash report (plugin_defects.h) on first use.
bool LoadPlugin(const std::string& path, Registry& registry, std::string* error);

// Adds one allocator described through the plugin ABI (ftalloc/plugin.h) — a loaded library's,
// or one made in-process such as a Python class (python/) — to `registry`, its defects reported
// as coming from `origin`. False with the reason in *error (the description incomplete, the
// name taken, create returning NULL).
bool AddPluginAllocator(const std::string& origin, const ftalloc_plugin_allocator& description, Registry& registry,
                        std::string* error);

// Calls a registration function (ftalloc_plugin_register's signature: a loaded library's, or
// one linked into the test program, ftalloc/testing.h) and adds what it registers, its defects
// reported as coming from `origin`. False with the reason (another ABI version, a description
// refused, nothing registered), not prefixed with `origin`.
bool RegisterPluginAllocators(const std::string& origin, ftalloc_plugin_register_fn register_allocators,
                              Registry& registry, std::string* error);

// Every path of FTALLOC_PLUGINS (':'-separated; empty entries skipped), in order.
bool LoadPluginsFromEnvironment(Registry& registry, std::string* error);

// The test kit's selection (docs/testing-kit.md): the allocators FTALLOC_TEST_ALLOCATORS names
// (comma-separated), in that order, or every one of `registry` when it is unset or empty.
// False naming an unknown one.
bool SelectAllocatorsUnderTest(const Registry& registry, std::vector<const RegisteredAllocator*>* out,
                               std::string* error);

}  // namespace ftalloc::plugins
