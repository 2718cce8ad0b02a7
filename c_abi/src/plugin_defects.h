// A plugin's wrong answers and crashes, reported as the plugin's, with the problem it was given.
#pragma once

#include <cstdio>
#include <string>

#include "ftalloc/plugin.h"

namespace ftalloc::plugins {

// Marks a plugin call in progress on this thread for the crash report: a SIGSEGV, SIGBUS,
// SIGFPE, SIGILL or SIGABRT inside it prints the library, the allocator and the problem to
// standard error before the process dies of the signal.
class PluginCallScope {
 public:
  PluginCallScope(const char* library, const char* allocator, const ftalloc_plugin_problem* problem) noexcept;
  ~PluginCallScope();
  PluginCallScope(const PluginCallScope&) = delete;
  PluginCallScope& operator=(const PluginCallScope&) = delete;
};

// Installs the crash report's signal handlers (idempotent).
void InstallPluginCrashReport() noexcept;

// Records a defective answer. Keeps the count per allocator and the first defect's
// description and problem; never throws.
void RecordPluginDefect(const char* library, const char* allocator, const char* what,
                        const ftalloc_plugin_problem& problem) noexcept;

// Defective answers recorded in this process.
long PluginDefectCount() noexcept;

// For each allocator with defects: its count, the first one's description and its problem as
// JSON (`ftalloc solve --problem` reads it). Nothing when there are none.
void PrintPluginDefects(std::FILE* out);

}  // namespace ftalloc::plugins
