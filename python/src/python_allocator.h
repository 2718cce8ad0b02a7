// Python classes as allocators: each is described through the plugin ABI (ftalloc/plugin.h), so
// the host's checks, defect reports and crash report apply to them as to a plugin library.
#pragma once

#include <pybind11/pybind11.h>

#include <string>

#include "ftalloc/plugin.h"

namespace ftalloc::python {

struct PythonAllocatorSpec {
  std::string name, summary;
  std::string solves = "heuristic";  // "min-norm", "wls", "sls" or "heuristic"
  bool warm_start = false;
  double demand_tolerance = 1e-9;
};

// Registers `factory` (a callable returning an object with allocate(problem) and, optionally,
// reset()) in the global registry. Raises ValueError when refused (name taken, bad spec).
void RegisterPythonAllocator(const PythonAllocatorSpec& spec, pybind11::object factory);

// The plugin description a registered Python allocator was added with; nullptr for other names.
const ftalloc_plugin_allocator* PythonAllocatorDescription(const std::string& name);

}  // namespace ftalloc::python
