// `import ftalloc`: the registry and its allocators over numpy arrays, vehicles, compare and
// recommend, plugins, and allocators written in Python (docs/python.md).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "allocator_bindings.h"
#include "ftalloc/reference/all_allocators.h"
#include "plugin_defects.h"
#include "plugin_host.h"
#include "python_allocator.h"
#ifdef FTALLOC_PYTHON_VERIFY
#include "python_verify.h"
#endif

namespace py = pybind11;

PYBIND11_MODULE(ftalloc, m) {
  m.doc() = "ftalloc: fault-tolerant control allocation";
  ftalloc::reference::AllAllocators();  // the built-ins and the Ceres reference, registered once
  ftalloc::python::AddAllocatorBindings(m);
  ftalloc::python::AddReferenceBindings(m);
  m.def(
      "register_allocator",
      [](const std::string& name, py::object factory, const std::string& summary, const std::string& solves,
         bool warm_start, double demand_tolerance) {
        ftalloc::python::RegisterPythonAllocator({name, summary, solves, warm_start, demand_tolerance},
                                                 std::move(factory));
      },
      "Registers factory() — an object with allocate(problem) returning u or (u, status), and optionally "
      "reset() — as allocator `name`, for Allocator, compare and recommend. `problem` has B, tau, lower, upper, "
      "preferred, inverse_weight, demand_weight, gamma and free: the faults applied. Answers outside the bounds "
      "or NaN are its defects (plugin_defects())",
      py::arg("name"), py::arg("factory"), py::kw_only(), py::arg("summary") = "", py::arg("solves") = "heuristic",
      py::arg("warm_start") = false, py::arg("demand_tolerance") = 1e-9);
  m.def(
      "load_plugin",
      [](const std::string& path) {
        std::string error;
        if (!ftalloc::plugins::LoadPlugin(path, ftalloc::reference::AllAllocators(), &error))
          throw py::value_error(error);
      },
      "Loads a plugin library's allocators (ftalloc/plugin.h)", py::arg("path"));
  m.def("plugin_defects", &ftalloc::plugins::PluginDefectCount,
        "How many answers of plugin and Python allocators broke the contract in this process");
#ifdef FTALLOC_PYTHON_VERIFY
  ftalloc::python::AddVerifyBinding(m);
#endif
}
