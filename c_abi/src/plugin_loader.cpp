#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <string>

#include "plugin_allocator.h"
#include "plugin_defects.h"
#include "plugin_host.h"

namespace ftalloc::plugins {
namespace {

// What ftalloc_plugin_host::state points to while a library registers.
struct Registration {
  std::string library;
  Registry* registry;
  std::string error;  // the first refusal
  int added = 0;
};

bool NameIsWellFormed(const char* name) {
  if (name == nullptr || *name == '\0') return false;
  for (const char* c = name; *c != '\0'; ++c) {
    const bool ok = (*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9') || *c == '-' || *c == '_' || *c == '.';
    if (!ok) return false;
  }
  return true;
}

// Why the plugin's description cannot be registered; empty when it can.
std::string CheckDescription(const ftalloc_plugin_allocator& a) {
  if (!NameIsWellFormed(a.name)) return "an allocator's name is missing or not lower-case letters, digits, '-', '_', '.'";
  const std::string name = a.name;
  if (a.create == nullptr || a.allocate == nullptr || a.destroy == nullptr)
    return "'" + name + "': create, allocate and destroy are required";
  if (a.traits.solves < FTALLOC_MIN_NORM || a.traits.solves > FTALLOC_HEURISTIC)
    return "'" + name + "': traits.solves is not an ftalloc_problem_class";
  if (!(a.traits.demand_tolerance > 0.0) || !std::isfinite(a.traits.demand_tolerance))
    return "'" + name + "': traits.demand_tolerance must be finite and > 0";
  if (!(a.traits.epsilon > 0.0) || !(a.traits.epsilon < 1.0))
    return "'" + name + "': traits.epsilon must be in (0, 1)";
  return {};
}

int AddAllocator(ftalloc_plugin_host* host, const ftalloc_plugin_allocator* description) {
  auto* registration = static_cast<Registration*>(host->state);
  std::string why = "a NULL allocator description";
  if (description == nullptr ||
      !AddPluginAllocator(registration->library, *description, *registration->registry, &why)) {
    if (registration->error.empty()) registration->error = why;
    return 0;
  }
  ++registration->added;
  return 1;
}

}  // namespace

bool AddPluginAllocator(const std::string& origin, const ftalloc_plugin_allocator& description, Registry& registry,
                        std::string* error) {
  *error = CheckDescription(description);
  if (!error->empty()) return false;
  auto type = std::make_shared<PluginAllocatorType>();
  type->library = origin;
  type->name = description.name;
  type->summary = description.summary != nullptr ? description.summary : "";
  type->api = description;
  type->api.name = type->name.c_str();
  type->api.summary = type->summary.c_str();
  std::shared_ptr<const PluginAllocatorType> shared = type;
  if (registry.Find(shared->name) != nullptr) {
    *error = "'" + shared->name + "': the name is taken";
    return false;
  }
  auto factory = [shared]() -> std::unique_ptr<Allocator> {
    void* instance = shared->api.create(shared->api.context);
    if (instance == nullptr) return nullptr;
    return std::make_unique<PluginAllocator>(shared, instance);
  };
  if (!registry.Add(factory)) {
    *error = "'" + shared->name + "': create returned NULL";
    return false;
  }
  return true;
}

bool LoadPlugin(const std::string& path, Registry& registry, std::string* error) {
  InstallPluginCrashReport();
  // Kept loaded for the process's life: the registry holds its functions.
  void* library = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (library == nullptr) {
    *error = "plugin " + path + ": " + dlerror();
    return false;
  }
  static std::mutex loaded_mutex;
  static std::set<std::pair<void*, Registry*>> loaded;  // a library registers once per registry
  const std::lock_guard<std::mutex> lock(loaded_mutex);
  if (loaded.count({library, &registry}) != 0) return true;
  auto* register_plugin = reinterpret_cast<ftalloc_plugin_register_fn>(dlsym(library, "ftalloc_plugin_register"));
  if (register_plugin == nullptr) {
    *error = "plugin " + path + ": exports no ftalloc_plugin_register";
    return false;
  }
  if (!RegisterPluginAllocators(path, register_plugin, registry, error)) {
    *error = "plugin " + path + ": " + *error;
    return false;
  }
  loaded.insert({library, &registry});
  return true;
}

bool RegisterPluginAllocators(const std::string& origin, ftalloc_plugin_register_fn register_allocators,
                              Registry& registry, std::string* error) {
  Registration registration{origin, &registry, {}, 0};
  ftalloc_plugin_host host{AddAllocator, &registration};
  const int version = register_allocators(FTALLOC_PLUGIN_ABI_VERSION, &host);
  if (version != FTALLOC_PLUGIN_ABI_VERSION) {
    *error = "speaks plugin ABI " + std::to_string(version) + ", this ftalloc " +
             std::to_string(FTALLOC_PLUGIN_ABI_VERSION);
    return false;
  }
  if (!registration.error.empty()) {
    *error = registration.error;
    return false;
  }
  if (registration.added == 0) {
    *error = "registered no allocator";
    return false;
  }
  return true;
}

bool LoadPluginsFromEnvironment(Registry& registry, std::string* error) {
  const char* list = std::getenv("FTALLOC_PLUGINS");
  if (list == nullptr) return true;
  const std::string paths = list;
  std::size_t start = 0;
  while (start <= paths.size()) {
    const std::size_t end = std::min(paths.find(':', start), paths.size());
    const std::string path = paths.substr(start, end - start);
    if (!path.empty() && !LoadPlugin(path, registry, error)) {
      *error = "FTALLOC_PLUGINS: " + *error;
      return false;
    }
    start = end + 1;
  }
  return true;
}

}  // namespace ftalloc::plugins

namespace ftalloc::plugins {

bool SelectAllocatorsUnderTest(const Registry& registry, std::vector<const RegisteredAllocator*>* out,
                               std::string* error) {
  out->clear();
  const char* names = std::getenv("FTALLOC_TEST_ALLOCATORS");
  if (names == nullptr || *names == '\0') {
    for (const RegisteredAllocator& entry : registry.entries()) out->push_back(&entry);
    return true;
  }
  std::istringstream in(names);
  for (std::string name; std::getline(in, name, ',');) {
    if (name.empty()) continue;
    const RegisteredAllocator* entry = registry.Find(name);
    if (entry == nullptr) {
      *error = "FTALLOC_TEST_ALLOCATORS: unknown allocator '" + name + "' (FTALLOC_PLUGINS loads a plugin's)";
      return false;
    }
    out->push_back(entry);
  }
  return true;
}

}  // namespace ftalloc::plugins
