#include "python_allocator.h"

#include <pybind11/numpy.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "ftalloc/plugin.h"
#include "ftalloc/registry.h"
#include "plugin_host.h"

namespace py = pybind11;

namespace ftalloc::python {
namespace {

// What ftalloc_plugin_allocator::context points to: the factory and the spec, for the process.
struct PythonType {
  py::object factory;
  PythonAllocatorSpec spec;
};

// What create returns: the Python object and its type's spec.
struct PythonInstance {
  py::object object;
  const PythonAllocatorSpec* spec;
};

py::array_t<double> Vector(const double* values, int size) { return py::array_t<double>(size, values); }

// The plugin problem as a Python object of new numpy arrays (the plugin's arrays live only
// during the call; copies of a few dozen numbers cost nothing beside Python's call).
py::object ProblemObject(const ftalloc_plugin_problem& p) {
  py::module_ types = py::module_::import("types");
  py::array_t<double> B({p.axes, p.actuators}, {sizeof(double), sizeof(double) * p.axes}, p.B);
  py::array_t<bool> free(p.actuators);
  for (int j = 0; j < p.actuators; ++j) free.mutable_at(j) = p.free[j] != 0;
  return types.attr("SimpleNamespace")(
      py::arg("B") = B.attr("copy")(py::arg("order") = "C"), py::arg("tau") = Vector(p.tau, p.axes),
      py::arg("lower") = Vector(p.lower, p.actuators), py::arg("upper") = Vector(p.upper, p.actuators),
      py::arg("preferred") = Vector(p.preferred, p.actuators),
      py::arg("inverse_weight") = Vector(p.inverse_weight, p.actuators),
      py::arg("demand_weight") = Vector(p.demand_weight, p.axes), py::arg("gamma") = p.gamma,
      py::arg("free") = free, py::arg("axis_force_scale") = Vector(p.axis_force_scale, p.axes));
}

std::optional<int> StatusFromName(const std::string& name) {
  if (name == "exact") return FTALLOC_EXACT;
  if (name == "best-effort") return FTALLOC_BEST_EFFORT;
  if (name == "max-iterations") return FTALLOC_MAX_ITERATIONS;
  if (name == "numerical-failure") return FTALLOC_NUMERICAL_FAILURE;
  return std::nullopt;
}

// For an answer returned without a status: exact when every axis i has
// w_v,i·|(Bu − τ)_i| ≤ tolerance · axis_force_scale_i · max w_v, the host's own test.
int StatusOfAnswer(const ftalloc_plugin_problem& p, const double* u, double tolerance) {
  const double largest_weight = *std::max_element(p.demand_weight, p.demand_weight + p.axes);
  for (int i = 0; i < p.axes; ++i) {
    double achieved = 0.0;
    for (int j = 0; j < p.actuators; ++j) achieved += p.B[i + p.axes * j] * u[j];
    if (!(p.demand_weight[i] * std::abs(achieved - p.tau[i]) <= tolerance * p.axis_force_scale[i] * largest_weight))
      return FTALLOC_BEST_EFFORT;
  }
  return FTALLOC_EXACT;
}

void* Create(void* context) {
  py::gil_scoped_acquire gil;
  auto* type = static_cast<PythonType*>(context);
  try {
    return new PythonInstance{type->factory(), &type->spec};
  } catch (const py::error_already_set& e) {
    std::fprintf(stderr, "ftalloc: Python allocator '%s': its factory raised: %s\n",
                 static_cast<PythonType*>(context)->spec.name.c_str(), e.what());
    return nullptr;
  }
}

void Destroy(void* instance) {
  py::gil_scoped_acquire gil;
  delete static_cast<PythonInstance*>(instance);
}

void Reset(void* instance) {
  py::gil_scoped_acquire gil;
  py::object& object = static_cast<PythonInstance*>(instance)->object;
  try {
    if (py::hasattr(object, "reset")) object.attr("reset")();
  } catch (const py::error_already_set&) {
    // reset() is noexcept in the interface: a raising reset leaves the state as it is.
  }
}

// u: the returned array, or the first of (u, status); writes NaN where it cannot be read, so
// the host reports the defect.
int Allocate(void* instance, const ftalloc_plugin_problem* p, double* u, ftalloc_plugin_result* result) {
  py::gil_scoped_acquire gil;
  const PythonInstance& self = *static_cast<PythonInstance*>(instance);
  try {
    py::object answer = self.object.attr("allocate")(ProblemObject(*p));
    std::optional<int> status;
    if (py::isinstance<py::tuple>(answer)) {
      py::tuple pair = answer.cast<py::tuple>();
      if (pair.size() != 2) throw py::value_error("allocate returned a tuple of " + std::to_string(pair.size()));
      status = StatusFromName(py::str(pair[1]));
      if (!status) throw py::value_error("allocate returned the status '" + std::string(py::str(pair[1])) + "'");
      answer = pair[0];
    }
    const auto command = answer.cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
    if (command.ndim() != 1 || command.shape(0) != p->actuators)
      throw py::value_error("allocate returned " + std::to_string(command.size()) + " commands for " +
                            std::to_string(p->actuators) + " actuators");
    std::copy(command.data(), command.data() + p->actuators, u);
    if (!status) status = StatusOfAnswer(*p, u, self.spec->demand_tolerance);
    return *status;
  } catch (const std::exception& e) {
    std::snprintf(result->message, sizeof result->message, "raised: %s", e.what());
    return FTALLOC_NUMERICAL_FAILURE;
  }
}

std::optional<ftalloc_problem_class> ClassFromName(const std::string& name) {
  if (name == "min-norm") return FTALLOC_MIN_NORM;
  if (name == "wls") return FTALLOC_WLS;
  if (name == "sls") return FTALLOC_SLS;
  if (name == "heuristic") return FTALLOC_HEURISTIC;
  return std::nullopt;
}

// Every registered Python allocator's description, by name, for the process.
std::map<std::string, ftalloc_plugin_allocator>& Descriptions() {
  static std::map<std::string, ftalloc_plugin_allocator> descriptions;
  return descriptions;
}

}  // namespace

const ftalloc_plugin_allocator* PythonAllocatorDescription(const std::string& name) {
  const auto found = Descriptions().find(name);
  return found == Descriptions().end() ? nullptr : &found->second;
}

void RegisterPythonAllocator(const PythonAllocatorSpec& spec, py::object factory) {
  const std::optional<ftalloc_problem_class> solves = ClassFromName(spec.solves);
  if (!solves) throw py::value_error("solves: '" + spec.solves + "' is not min-norm, wls, sls or heuristic");
  if (!py::isinstance<py::function>(factory) && !py::hasattr(factory, "__call__"))
    throw py::value_error("factory: not callable");
  auto* type = new PythonType{std::move(factory), spec};  // lives as long as the registry's entry
  ftalloc_plugin_allocator description{};
  description.name = type->spec.name.c_str();
  description.summary = type->spec.summary.c_str();
  description.traits = ftalloc_traits{*solves, spec.warm_start ? 1 : 0, 0, spec.demand_tolerance,
                                      2.220446049250313e-16};
  description.context = type;
  description.create = Create;
  description.destroy = Destroy;
  description.allocate = Allocate;
  description.reset = Reset;
  std::string error;
  bool added;
  {
    py::gil_scoped_release release;  // Registry::Add creates one instance: Create takes the GIL
    added = plugins::AddPluginAllocator("python", description, Registry::Global(), &error);
  }
  if (!added) {
    delete type;
    throw py::value_error(error);
  }
  Descriptions().emplace(type->spec.name, description);
}

}  // namespace ftalloc::python
