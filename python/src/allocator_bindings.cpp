// ftalloc.Allocator over Allocator: allocate(B, tau, lower, upper, ...) per problem, and the
// per-cycle calls (set_vehicle, set_effectiveness, set_health, cycle). Inputs are read from
// float64 arrays in place when they are Fortran-ordered (Eigen::Ref) and copied into the
// allocator's staged problem, whose storage is kept between calls; results are new arrays.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "allocator_bindings.h"
#include "ftalloc/registry.h"

namespace py = pybind11;

namespace ftalloc::python {
namespace {

using Matrix = Eigen::Ref<const Eigen::MatrixXd>;
using Vector = Eigen::Ref<const Eigen::VectorXd>;
using OptionalVector = std::optional<Vector>;

// A Solution's fields as Python values.
struct PySolution {
  std::string status;
  Eigen::VectorXd u, tau_achieved, demand_multiplier, bound_multiplier;
  int iterations = 0;
  int rank = -1;
  std::string message;
  bool usable = false;
};

PySolution ToPython(const Solution& s) {
  return PySolution{std::string(ToString(s.status)), s.u, s.tau_achieved, s.demand_multiplier,
                    s.bound_multiplier, s.iterations, s.rank, std::string(s.message()), s.IsUsable()};
}

void CopyInto(const OptionalVector& from, Eigen::VectorXd* to) {
  if (from) {
    *to = *from;
  } else {
    to->resize(0);
  }
}

class PyAllocator {
 public:
  PyAllocator(const std::string& name, const std::vector<int>& axis_priority) {
    const RegisteredAllocator* entry = Registry::Global().Find(name);
    if (entry == nullptr) throw py::value_error("name: unknown allocator '" + name + "'; ftalloc.allocators() lists them");
    if (!axis_priority.empty() && !entry->takes_axis_priority())
      throw py::value_error("axis_priority: '" + name + "' takes no axis priorities");
    allocator_ = entry->Create({axis_priority});
    if (!allocator_) throw py::value_error("name: '" + name + "' could not be created");
  }

  std::string name() const { return std::string(allocator_->name()); }

  // The problem's fields, keyword for keyword as ftalloc.Allocator.allocate documents them.
  void Stage(const Matrix& B, const OptionalVector& tau, const Vector& lower, const Vector& upper,
             const OptionalVector& preferred, const OptionalVector& actuator_weight,
             const OptionalVector& demand_weight, double gamma, const std::vector<ActuatorHealth>& health,
             const std::string& fault_model, const OptionalVector& previous_command,
             const OptionalVector& rate_limit, double cycle_time) {
    const std::optional<FaultModel> model = ParseFaultModel(fault_model);
    if (!model) throw py::value_error("fault_model: '" + fault_model + "' is not weight-only or effectiveness-aware");
    problem_.B = B;
    CopyInto(tau, &problem_.tau);
    problem_.lower = lower;
    problem_.upper = upper;
    CopyInto(preferred, &problem_.preferred);
    CopyInto(actuator_weight, &problem_.actuator_weight);
    CopyInto(demand_weight, &problem_.demand_weight);
    problem_.gamma = gamma;
    problem_.health = health;
    problem_.fault_model = *model;
    CopyInto(previous_command, &problem_.previous_command);
    CopyInto(rate_limit, &problem_.rate_limit);
    problem_.cycle_time = cycle_time;
  }

  PySolution Allocate() {
    allocator_->allocate(problem_, &solution_);
    return ToPython(solution_);
  }

  // The setters raise ValueError with the field named when refused; nothing changes then.
  void SetVehicle() { Check(allocator_->set_vehicle(problem_, &solution_)); }
  void SetEffectiveness(const Matrix& B) {
    B_ = B;
    Check(allocator_->set_effectiveness(B_, &solution_));
  }
  void SetHealth(const std::vector<ActuatorHealth>& health) { Check(allocator_->set_health(health, &solution_)); }
  PySolution Cycle(const Vector& tau, const OptionalVector& previous_command) {
    tau_ = tau;
    if (previous_command) {
      previous_ = *previous_command;
      allocator_->allocate(tau_, previous_, &solution_);
    } else {
      allocator_->allocate(tau_, &solution_);
    }
    return ToPython(solution_);
  }
  void Reset() { allocator_->reset(); }
  py::dict Traits() const;

 private:
  void Check(bool accepted) const {
    if (!accepted) throw py::value_error(std::string(solution_.message()));
  }

  std::unique_ptr<Allocator> allocator_;
  Problem problem_;
  Eigen::MatrixXd B_;
  Eigen::VectorXd tau_, previous_;
  Solution solution_;
};

py::dict TraitsDict(const AllocatorTraits& t) {
  py::dict d;
  d["solves"] = std::string(ToString(t.solves));
  d["warm_start"] = t.warm_start;
  d["allocation_free"] = t.allocation_free;
  d["demand_tolerance"] = t.demand_tolerance;
  d["epsilon"] = t.epsilon;
  return d;
}

py::dict PyAllocator::Traits() const { return TraitsDict(allocator_->traits()); }

py::list Allocators() {
  py::list list;
  for (const RegisteredAllocator& entry : Registry::Global().entries()) {
    py::dict d = TraitsDict(entry.traits);
    d["name"] = entry.name;
    d["summary"] = entry.summary;
    d["axis_priorities"] = entry.takes_axis_priority();
    list.append(d);
  }
  return list;
}

}  // namespace

void AddAllocatorBindings(py::module_& m) {
  m.def("allocators", &Allocators, "The registered allocators: name, summary, solves, warm_start, allocation_free, ...");

  py::class_<ActuatorHealth>(m, "Health", "One actuator's health: effectiveness f ∈ [0, 1], range ∈ (0, 1], stuck")
      .def(py::init([](double effectiveness, double range, std::optional<double> stuck) {
             return ActuatorHealth{effectiveness, range, stuck};
           }),
           py::arg("effectiveness") = 1.0, py::arg("range") = 1.0, py::arg("stuck") = std::nullopt)
      .def_readwrite("effectiveness", &ActuatorHealth::effectiveness)
      .def_readwrite("range", &ActuatorHealth::range)
      .def_readwrite("stuck", &ActuatorHealth::stuck)
      .def("__repr__", [](const ActuatorHealth& h) {
        return "Health(effectiveness=" + std::to_string(h.effectiveness) + ", range=" + std::to_string(h.range) +
               (h.stuck ? ", stuck=" + std::to_string(*h.stuck) : std::string()) + ")";
      });

  py::class_<PySolution>(m, "Solution", "One allocation's answer")
      .def_readonly("status", &PySolution::status)
      .def_readonly("u", &PySolution::u)
      .def_readonly("tau_achieved", &PySolution::tau_achieved)
      .def_readonly("demand_multiplier", &PySolution::demand_multiplier)
      .def_readonly("bound_multiplier", &PySolution::bound_multiplier)
      .def_readonly("iterations", &PySolution::iterations)
      .def_readonly("rank", &PySolution::rank)
      .def_readonly("message", &PySolution::message)
      .def_readonly("usable", &PySolution::usable)
      .def("__repr__", [](const PySolution& s) { return "Solution(status='" + s.status + "', message='" + s.message + "')"; });

  const auto vehicle_args = [](PyAllocator& a, const Matrix& B, const Vector& lower, const Vector& upper,
                               const OptionalVector& tau, const OptionalVector& preferred,
                               const OptionalVector& actuator_weight, const OptionalVector& demand_weight, double gamma,
                               const std::vector<ActuatorHealth>& health, const std::string& fault_model,
                               const OptionalVector& previous_command, const OptionalVector& rate_limit,
                               double cycle_time) {
    a.Stage(B, tau, lower, upper, preferred, actuator_weight, demand_weight, gamma, health, fault_model,
            previous_command, rate_limit, cycle_time);
  };
  py::class_<PyAllocator>(m, "Allocator", "An allocator of the registry, by name")
      .def(py::init<const std::string&, const std::vector<int>&>(), py::arg("name"),
           py::arg("axis_priority") = std::vector<int>{})
      .def_property_readonly("name", &PyAllocator::name)
      .def_property_readonly("traits", &PyAllocator::Traits)
      .def(
          "allocate",
          [vehicle_args](PyAllocator& a, const Matrix& B, const Vector& tau, const Vector& lower, const Vector& upper,
                         const OptionalVector& preferred, const OptionalVector& actuator_weight,
                         const OptionalVector& demand_weight, double gamma, const std::vector<ActuatorHealth>& health,
                         const std::string& fault_model, const OptionalVector& previous_command,
                         const OptionalVector& rate_limit, double cycle_time) {
            vehicle_args(a, B, lower, upper, Vector(tau), preferred, actuator_weight, demand_weight, gamma, health,
                         fault_model, previous_command, rate_limit, cycle_time);
            return a.Allocate();
          },
          "One problem: B (m×n), tau (m), lower, upper (n); the optional fields of ftalloc solve's JSON",
          py::arg("B"), py::arg("tau"), py::arg("lower"), py::arg("upper"), py::kw_only(),
          py::arg("preferred") = py::none(), py::arg("actuator_weight") = py::none(),
          py::arg("demand_weight") = py::none(), py::arg("gamma") = 1e6,
          py::arg("health") = std::vector<ActuatorHealth>{}, py::arg("fault_model") = "effectiveness-aware",
          py::arg("previous_command") = py::none(), py::arg("rate_limit") = py::none(), py::arg("cycle_time") = 0.0)
      .def(
          "set_vehicle",
          [vehicle_args](PyAllocator& a, const Matrix& B, const Vector& lower, const Vector& upper,
                         const OptionalVector& preferred, const OptionalVector& actuator_weight,
                         const OptionalVector& demand_weight, double gamma, const std::vector<ActuatorHealth>& health,
                         const std::string& fault_model, const OptionalVector& previous_command,
                         const OptionalVector& rate_limit, double cycle_time) {
            vehicle_args(a, B, lower, upper, std::nullopt, preferred, actuator_weight, demand_weight, gamma, health,
                         fault_model, previous_command, rate_limit, cycle_time);
            a.SetVehicle();
          },
          "The vehicle for cycle(): everything allocate() takes but tau. Raises ValueError naming a refused field",
          py::arg("B"), py::arg("lower"), py::arg("upper"), py::kw_only(), py::arg("preferred") = py::none(),
          py::arg("actuator_weight") = py::none(), py::arg("demand_weight") = py::none(), py::arg("gamma") = 1e6,
          py::arg("health") = std::vector<ActuatorHealth>{}, py::arg("fault_model") = "effectiveness-aware",
          py::arg("previous_command") = py::none(), py::arg("rate_limit") = py::none(), py::arg("cycle_time") = 0.0)
      .def("set_effectiveness", &PyAllocator::SetEffectiveness, "A new B (m×n), announced", py::arg("B"))
      .def("set_health", &PyAllocator::SetHealth, "A new health (n Health), announced", py::arg("health"))
      .def("cycle", &PyAllocator::Cycle, "One demand on the vehicle set; previous_command with rate limits",
           py::arg("tau"), py::arg("previous_command") = py::none())
      .def("reset", &PyAllocator::Reset, "Forgets warm-start state");
}

}  // namespace ftalloc::python
