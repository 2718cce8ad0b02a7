// `--plugin LIB` (repeatable, anywhere before `--`) and FTALLOC_PLUGINS (':'-separated): plugin
// allocators (ftalloc/plugin.h), loaded before the subcommands parse so that every command
// knows them, and their defects reported when the command ends.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace ftalloc::cli {

// Loads FTALLOC_PLUGINS, then every --plugin of argv, into the global registry. False with the
// reason in *error.
bool LoadPlugins(int argc, char** argv, std::string* error);

// Declares --plugin on the app (its help; the values were loaded by LoadPlugins).
void AddPluginOption(CLI::App& app, std::vector<std::string>* paths);

// When a plugin gave defective answers during the command: prints them to standard error
// (each allocator's count, the first defect and its problem) and returns kExitPluginDefect
// unless the command refused its input (kExitInvalidInput stays); else exit_code.
int ReportPluginDefects(int exit_code);

}  // namespace ftalloc::cli
