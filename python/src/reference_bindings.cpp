// Vehicles, compare and recommend from Python: the engines behind `ftalloc compare` and
// `ftalloc recommend`, their results as the dicts of the commands' --json output. The GIL is
// released while they run, so Python allocators can be called from their worker threads.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "allocator_bindings.h"
#include "ftalloc/reference/all_allocators.h"
#include "ftalloc/reference/comparison.h"
#include "ftalloc/reference/recommendation.h"
#include "ftalloc/reference/vehicle_json.h"

namespace py = pybind11;

namespace ftalloc::python {
namespace {

using reference::Vehicle;

py::object FromJson(const nlohmann::json& value) { return py::module_::import("json").attr("loads")(value.dump()); }

Vehicle Load(const std::string& path) {
  Vehicle vehicle;
  std::string error;
  if (!reference::LoadVehicle(path, &vehicle, &error)) throw py::value_error(error);
  return vehicle;
}

std::optional<FaultModel> Model(const std::string& name) {
  const std::optional<FaultModel> model = ParseFaultModel(name);
  if (!model) throw py::value_error("fault_model: '" + name + "' is not weight-only or effectiveness-aware");
  return model;
}

py::object Compare(const std::vector<Vehicle>& vehicles, const std::vector<std::string>& allocators, int demands,
                   std::uint64_t seed, const std::string& fault_model) {
  reference::ComparisonOptions options;
  options.allocators = allocators;
  options.demands_per_set = demands;
  options.seed = seed;
  options.fault_model = *Model(fault_model);
  if (demands < 1) throw py::value_error("demands: must be at least 1");
  std::vector<reference::ComparisonRow> rows;
  std::string error;
  bool ran;
  {
    py::gil_scoped_release release;
    ran = reference::RunComparison(vehicles, options, reference::AllAllocators(), &rows, &error);
  }
  if (!ran) throw py::value_error(error);
  return FromJson(reference::ComparisonToJson(rows, options, vehicles));
}

py::object Recommend(const Vehicle& vehicle, const std::vector<std::string>& allocators, int demands,
                     std::uint64_t seed, double latency_budget_us, int latency_repeats, const std::string& fault_model) {
  reference::RecommendOptions options;
  options.allocators = allocators;
  options.demands_per_set = demands;
  options.seed = seed;
  options.latency_budget_us = latency_budget_us;
  options.latency_repeats = latency_repeats;
  options.fault_model = *Model(fault_model);
  if (demands < 1 || latency_repeats < 1) throw py::value_error("demands and latency_repeats: must be at least 1");
  if (!(latency_budget_us > 0.0)) throw py::value_error("latency_budget_us: must be > 0");
  reference::Recommendation recommendation;
  std::string error;
  bool ran;
  {
    py::gil_scoped_release release;
    ran = reference::Recommend(vehicle, options, reference::AllAllocators(), &recommendation, &error);
  }
  if (!ran) throw py::value_error(error);
  return FromJson(reference::RecommendationToJson(recommendation, options));
}

}  // namespace

void AddReferenceBindings(py::module_& m) {
  py::class_<Vehicle>(m, "Vehicle", "A vehicle file's actuators, axes, B and fault cases (docs/vehicles.md)")
      .def_readonly("name", &Vehicle::name)
      .def_readonly("description", &Vehicle::description)
      .def_property_readonly("axes",
                             [](const Vehicle& v) {
                               std::vector<std::string> names;
                               for (reference::Axis axis : v.axes) names.push_back(reference::AxisName(axis));
                               return names;
                             })
      .def_property_readonly("actuators",
                             [](const Vehicle& v) {
                               std::vector<std::string> names;
                               for (const auto& a : v.actuators) names.push_back(a.name);
                               return names;
                             })
      .def_property_readonly("B", [](const Vehicle& v) { return v.Effectiveness(); },
                             "m×n effectiveness at the nominal speed")
      .def("effectiveness", [](const Vehicle& v, double speed) { return v.Effectiveness(speed); },
           "m×n effectiveness at `speed` (m/s): fins scale with speed²", py::arg("speed"))
      .def_property_readonly("lower", &Vehicle::Lower)
      .def_property_readonly("upper", &Vehicle::Upper)
      .def_property_readonly("fault_cases",
                             [](const Vehicle& v) {
                               py::dict cases;
                               for (const auto& c : v.fault_cases) cases[py::str(c.name)] = c.health;
                               return cases;
                             })
      .def("__repr__", [](const Vehicle& v) {
        return "Vehicle('" + v.name + "', " + std::to_string(v.axis_count()) + " axes, " +
               std::to_string(v.actuator_count()) + " actuators)";
      });
  m.def("load_vehicle", &Load, "A vehicle file (JSON); ValueError naming the field when it is refused",
        py::arg("path"));
  m.def("compare", &Compare,
        "Every allocator (or those named) on every vehicle, fault case and demand set: "
        "the dict of `ftalloc compare --json`",
        py::arg("vehicles"), py::kw_only(), py::arg("allocators") = std::vector<std::string>{},
        py::arg("demands") = 50, py::arg("seed") = 1, py::arg("fault_model") = "effectiveness-aware");
  m.def("recommend", &Recommend,
        "The allocators ranked for one vehicle: the dict of `ftalloc recommend --json`", py::arg("vehicle"),
        py::kw_only(), py::arg("allocators") = std::vector<std::string>{}, py::arg("demands") = 50,
        py::arg("seed") = 1, py::arg("latency_budget_us") = 1000.0, py::arg("latency_repeats") = 5,
        py::arg("fault_model") = "effectiveness-aware");
}

}  // namespace ftalloc::python
