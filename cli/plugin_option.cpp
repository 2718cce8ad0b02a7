#include "plugin_option.h"

#include <cstdio>
#include <cstring>

#include "commands.h"
#include "ftalloc/registry.h"
#include "plugin_defects.h"
#include "plugin_host.h"

namespace ftalloc::cli {

bool LoadPlugins(int argc, char** argv, std::string* error) {
  Registry& registry = Registry::Global();
  if (!plugins::LoadPluginsFromEnvironment(registry, error)) return false;
  constexpr const char* kOption = "--plugin";
  const std::size_t option_length = std::strlen(kOption);
  for (int k = 1; k < argc; ++k) {
    const char* argument = argv[k];
    if (std::strcmp(argument, "--") == 0) break;
    std::string path;
    if (std::strcmp(argument, kOption) == 0) {
      if (k + 1 >= argc) {
        *error = "--plugin: needs the path of a plugin library";
        return false;
      }
      path = argv[++k];
    } else if (std::strncmp(argument, kOption, option_length) == 0 && argument[option_length] == '=') {
      path = argument + option_length + 1;
    } else {
      continue;
    }
    if (!plugins::LoadPlugin(path, registry, error)) {
      *error = "--plugin: " + *error;
      return false;
    }
  }
  return true;
}

void AddPluginOption(CLI::App& app, std::vector<std::string>* paths) {
  app.add_option("--plugin", *paths,
                 "a shared library of allocators (ftalloc/plugin.h; repeatable; also FTALLOC_PLUGINS, "
                 "':'-separated): they join every command like the built-in ones")
      ->type_name("LIB");
}

int ReportPluginDefects(int exit_code) {
  if (plugins::PluginDefectCount() == 0) return exit_code;
  plugins::PrintPluginDefects(stderr);
  // The numerical failures a defect became (exit 1 in solve) are the plugin's: 3 says so.
  return exit_code == kExitInvalidInput ? exit_code : kExitPluginDefect;
}

}  // namespace ftalloc::cli
