// ftalloc/ftalloc.h over the C++ per-cycle interface. Every buffer a call copies into is sized
// at creation, so the copies reuse their storage; optional arrays are staged with their defaults
// (0 or 1) instead of emptied, and the rate-limit vectors are swapped in and out, never resized.
#include "ftalloc/ftalloc.h"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <memory>
#include <new>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "c_allocator_sizing.h"
#include "plugin_host.h"
#include "ftalloc/registry.h"

using ftalloc::ActuatorHealth;
using ftalloc::Status;

static_assert(FTALLOC_EXACT == static_cast<int>(Status::kExact) &&
              FTALLOC_NUMERICAL_FAILURE == static_cast<int>(Status::kNumericalFailure));
static_assert(FTALLOC_WLS == static_cast<int>(ftalloc::ProblemClass::kWls) &&
              FTALLOC_HEURISTIC == static_cast<int>(ftalloc::ProblemClass::kHeuristic));

struct ftalloc_allocator {
  std::unique_ptr<ftalloc::Allocator> allocator;
  int axes = 0;
  int actuators = 0;
  ftalloc::Problem vehicle;           // the staged vehicle, sized m×n once
  Eigen::MatrixXd B;                  // the staged B of set_effectiveness
  std::vector<ActuatorHealth> health;  // the staged health, n
  Eigen::VectorXd tau;                // m
  Eigen::VectorXd previous_command;   // n
  Eigen::VectorXd spare_rate_limit;   // n: vehicle.rate_limit's storage while it has none
  Eigen::VectorXd spare_previous;     // n: the same for vehicle.previous_command
  bool has_vehicle = false;  // set by the caller: the sizing's probe vehicle does not count
  ftalloc::Solution solution;
};

namespace {

constexpr const char* kNoVehicle = "no vehicle (call ftalloc_set_vehicle first)";

void WriteError(char* error, size_t error_size, const char* text) {
  if (error != nullptr && error_size > 0) std::snprintf(error, error_size, "%s", text);
}

bool Refuse(ftalloc_allocator* a, const char* field, const char* why) {
  a->solution.status = Status::kInvalidInput;
  a->solution.SetMessage("%s: %s", field, why);
  return false;
}

void CopyOrFill(const double* values, double fill, Eigen::VectorXd* into) {
  if (values == nullptr) {
    into->setConstant(fill);
  } else {
    std::copy(values, values + into->size(), into->data());
  }
}

void CopyHealth(const ftalloc_health* health, std::vector<ActuatorHealth>* into) {
  for (std::size_t j = 0; j < into->size(); ++j) {
    ActuatorHealth& h = (*into)[j];
    if (health == nullptr) {
      h = ActuatorHealth{};
      continue;
    }
    h.effectiveness = health[j].effectiveness;
    h.range = health[j].range;
    h.stuck.reset();
    if (health[j].stuck != 0) h.stuck = health[j].stuck_value;
  }
}

// Moves the rate-limit vectors into or out of the staged vehicle without reallocating.
void StageRateLimits(ftalloc_allocator* a, bool wanted) {
  if (wanted == (a->vehicle.rate_limit.size() != 0)) return;
  a->vehicle.rate_limit.swap(a->spare_rate_limit);
  a->vehicle.previous_command.swap(a->spare_previous);
}

// The C vehicle's fields into a->vehicle; false (refused) for a missing array or other sizes.
bool StageVehicle(ftalloc_allocator* a, const ftalloc_vehicle& v) {
  if (v.axes != a->axes || v.actuators != a->actuators) {
    a->solution.status = Status::kInvalidInput;
    a->solution.SetMessage("vehicle: %d axes × %d actuators, this allocator was created for %d × %d", v.axes,
                           v.actuators, a->axes, a->actuators);
    return false;
  }
  if (v.B == nullptr) return Refuse(a, "B", "missing (NULL)");
  if (v.lower == nullptr) return Refuse(a, "lower", "missing (NULL)");
  if (v.upper == nullptr) return Refuse(a, "upper", "missing (NULL)");
  if (v.fault_model != FTALLOC_EFFECTIVENESS_AWARE && v.fault_model != FTALLOC_WEIGHT_ONLY)
    return Refuse(a, "fault_model", "neither FTALLOC_EFFECTIVENESS_AWARE nor FTALLOC_WEIGHT_ONLY");
  ftalloc::Problem& p = a->vehicle;
  std::copy(v.B, v.B + p.B.size(), p.B.data());
  std::copy(v.lower, v.lower + a->actuators, p.lower.data());
  std::copy(v.upper, v.upper + a->actuators, p.upper.data());
  CopyOrFill(v.preferred, 0.0, &p.preferred);
  CopyOrFill(v.actuator_weight, 1.0, &p.actuator_weight);
  CopyOrFill(v.demand_weight, 1.0, &p.demand_weight);
  p.gamma = v.gamma;
  CopyHealth(v.health, &p.health);
  p.fault_model = v.fault_model == FTALLOC_WEIGHT_ONLY ? ftalloc::FaultModel::kWeightOnly
                                                       : ftalloc::FaultModel::kEffectivenessAware;
  StageRateLimits(a, v.rate_limit != nullptr);
  if (v.rate_limit != nullptr) {
    std::copy(v.rate_limit, v.rate_limit + a->actuators, p.rate_limit.data());
    p.previous_command.setZero();  // any finite u(k−1): every cycle brings its own
  }
  p.cycle_time = v.cycle_time;
  return true;
}

std::unique_ptr<ftalloc_allocator> Make(const ftalloc::RegisteredAllocator& entry, int m, int n,
                                        const ftalloc_options* options) {
  auto a = std::make_unique<ftalloc_allocator>();
  ftalloc::AllocatorConfig config;
  if (options != nullptr && options->axis_priority_count > 0)
    config.axis_priority.assign(options->axis_priority, options->axis_priority + options->axis_priority_count);
  a->allocator = entry.Create(config);
  if (!a->allocator) return nullptr;
  a->axes = m;
  a->actuators = n;
  ftalloc::Problem& p = a->vehicle;
  p.B.setZero(m, n);
  p.lower.setZero(n);
  p.upper.setZero(n);
  p.preferred.setZero(n);
  p.actuator_weight.setOnes(n);
  p.demand_weight.setOnes(m);
  p.health.assign(n, ActuatorHealth{});
  a->B.setZero(m, n);
  a->health.assign(n, ActuatorHealth{});
  a->tau.setZero(m);
  a->previous_command.setZero(n);
  a->spare_rate_limit.setZero(n);
  a->spare_previous.setZero(n);
  ftalloc::c_abi::SizeForCycles(*a->allocator, m, n, &a->solution);
  a->solution.u.setZero(n);
  a->solution.tau_achieved.setZero(m);
  a->solution.status = Status::kNotRun;
  a->solution.iterations = 0;
  a->solution.ClearMessage();
  return a;
}

const ftalloc::RegisteredAllocator* Entry(int index) {
  const auto& entries = ftalloc::Registry::Global().entries();
  if (index < 0 || index >= static_cast<int>(entries.size())) return nullptr;
  return &entries[static_cast<std::size_t>(index)];
}

}  // namespace

extern "C" {

int ftalloc_allocator_count(void) { return static_cast<int>(ftalloc::Registry::Global().entries().size()); }

const char* ftalloc_allocator_name(int index) {
  const ftalloc::RegisteredAllocator* entry = Entry(index);
  return entry == nullptr ? nullptr : entry->name.c_str();
}

const char* ftalloc_allocator_summary(int index) {
  const ftalloc::RegisteredAllocator* entry = Entry(index);
  return entry == nullptr ? nullptr : entry->summary.c_str();
}

int ftalloc_allocator_traits(const char* name, ftalloc_traits* traits) {
  if (name == nullptr || traits == nullptr) return 0;
  const ftalloc::RegisteredAllocator* entry = ftalloc::Registry::Global().Find(name);
  if (entry == nullptr) return 0;
  traits->solves = static_cast<ftalloc_problem_class>(entry->traits.solves);
  traits->warm_start = entry->traits.warm_start ? 1 : 0;
  traits->allocation_free = entry->traits.allocation_free ? 1 : 0;
  traits->demand_tolerance = entry->traits.demand_tolerance;
  traits->epsilon = entry->traits.epsilon;
  return 1;
}

int ftalloc_load_plugin(const char* path, char* error, size_t error_size) {
  if (path == nullptr) return WriteError(error, error_size, "path: missing (NULL)"), 0;
  try {
    std::string why;
    if (!ftalloc::plugins::LoadPlugin(path, ftalloc::Registry::Global(), &why))
      return WriteError(error, error_size, why.c_str()), 0;
  } catch (const std::exception& e) {
    return WriteError(error, error_size, e.what()), 0;
  }
  WriteError(error, error_size, "");
  return 1;
}

const char* ftalloc_status_name(ftalloc_status status) {
  if (status < FTALLOC_NOT_RUN || status > FTALLOC_NUMERICAL_FAILURE) return "unknown";
  return ftalloc::ToString(static_cast<Status>(status)).data();  // the names are literals
}

ftalloc_health ftalloc_healthy(void) { return ftalloc_health{1.0, 1.0, 0, 0.0}; }

void ftalloc_vehicle_init(ftalloc_vehicle* vehicle, int axes, int actuators) {
  if (vehicle == nullptr) return;
  *vehicle = ftalloc_vehicle{};
  vehicle->axes = axes;
  vehicle->actuators = actuators;
  vehicle->gamma = ftalloc::Problem{}.gamma;
  vehicle->fault_model = FTALLOC_EFFECTIVENESS_AWARE;
}

ftalloc_allocator* ftalloc_create(const char* name, int axes, int actuators, const ftalloc_options* options,
                                  char* error, size_t error_size) {
  char text[160];
  if (name == nullptr) return WriteError(error, error_size, "name: missing (NULL)"), nullptr;
  const ftalloc::RegisteredAllocator* entry = ftalloc::Registry::Global().Find(name);
  if (entry == nullptr) {
    std::snprintf(text, sizeof text, "name: unknown allocator '%s'", name);
    return WriteError(error, error_size, text), nullptr;
  }
  if (axes < 1 || axes > FTALLOC_MAX_AXES || actuators < 1) {
    std::snprintf(text, sizeof text, "sizes: %d axes × %d actuators; 1 … %d axes and at least one actuator", axes,
                  actuators, FTALLOC_MAX_AXES);
    return WriteError(error, error_size, text), nullptr;
  }
  if (options != nullptr && options->axis_priority_count != 0) {
    if (options->axis_priority_count != axes || options->axis_priority == nullptr) {
      std::snprintf(text, sizeof text, "options.axis_priority: %d entries, want one per axis (%d)",
                    options->axis_priority_count, axes);
      return WriteError(error, error_size, text), nullptr;
    }
    if (!entry->takes_axis_priority()) {
      std::snprintf(text, sizeof text, "options.axis_priority: '%s' takes no axis priorities", name);
      return WriteError(error, error_size, text), nullptr;
    }
  }
  try {
    std::unique_ptr<ftalloc_allocator> a = Make(*entry, axes, actuators, options);
    if (!a) return WriteError(error, error_size, "name: the allocator's factory returned nothing"), nullptr;
    WriteError(error, error_size, "");
    return a.release();
  } catch (const std::bad_alloc&) {
    return WriteError(error, error_size, "out of memory"), nullptr;
  } catch (const std::exception& e) {
    return WriteError(error, error_size, e.what()), nullptr;
  }
}

void ftalloc_destroy(ftalloc_allocator* allocator) { delete allocator; }

int ftalloc_set_vehicle(ftalloc_allocator* a, const ftalloc_vehicle* vehicle) {
  if (a == nullptr) return 0;
  if (vehicle == nullptr) return Refuse(a, "vehicle", "missing (NULL)");
  if (!StageVehicle(a, *vehicle)) return 0;
  if (!a->allocator->set_vehicle(a->vehicle, &a->solution)) return 0;  // the last vehicle stays
  a->has_vehicle = true;
  return 1;
}

int ftalloc_set_effectiveness(ftalloc_allocator* a, const double* B) {
  if (a == nullptr) return 0;
  if (!a->has_vehicle) return Refuse(a, "B", kNoVehicle);
  if (B == nullptr) return Refuse(a, "B", "missing (NULL)");
  std::copy(B, B + a->B.size(), a->B.data());
  return a->allocator->set_effectiveness(a->B, &a->solution);
}

int ftalloc_set_health(ftalloc_allocator* a, const ftalloc_health* health) {
  if (a == nullptr) return 0;
  if (!a->has_vehicle) return Refuse(a, "health", kNoVehicle);
  if (health == nullptr) return Refuse(a, "health", "missing (NULL)");
  CopyHealth(health, &a->health);
  return a->allocator->set_health(a->health, &a->solution);
}

ftalloc_status ftalloc_allocate(ftalloc_allocator* a, const double* tau, const double* previous_command) {
  if (a == nullptr) return FTALLOC_INVALID_INPUT;
  if (!a->has_vehicle) return Refuse(a, "tau", kNoVehicle), FTALLOC_INVALID_INPUT;
  if (tau == nullptr) return Refuse(a, "tau", "missing (NULL)"), FTALLOC_INVALID_INPUT;
  std::copy(tau, tau + a->axes, a->tau.data());
  Status status;
  if (previous_command != nullptr) {
    std::copy(previous_command, previous_command + a->actuators, a->previous_command.data());
    status = a->allocator->allocate(a->tau, a->previous_command, &a->solution);
  } else {
    status = a->allocator->allocate(a->tau, &a->solution);
  }
  return static_cast<ftalloc_status>(status);
}

ftalloc_status ftalloc_status_of(const ftalloc_allocator* a) {
  return a == nullptr ? FTALLOC_INVALID_INPUT : static_cast<ftalloc_status>(a->solution.status);
}
const double* ftalloc_command(const ftalloc_allocator* a) { return a == nullptr ? nullptr : a->solution.u.data(); }
const double* ftalloc_tau_achieved(const ftalloc_allocator* a) {
  return a == nullptr ? nullptr : a->solution.tau_achieved.data();
}
int ftalloc_iterations(const ftalloc_allocator* a) { return a == nullptr ? 0 : a->solution.iterations; }
const char* ftalloc_message(const ftalloc_allocator* a) {
  return a == nullptr ? "allocator: NULL" : a->solution.message().data();
}
int ftalloc_axes(const ftalloc_allocator* a) { return a == nullptr ? 0 : a->axes; }
int ftalloc_actuators(const ftalloc_allocator* a) { return a == nullptr ? 0 : a->actuators; }

void ftalloc_reset(ftalloc_allocator* a) {
  if (a != nullptr) a->allocator->reset();
}

}  // extern "C"
