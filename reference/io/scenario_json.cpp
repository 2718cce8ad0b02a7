#include "ftalloc/reference/scenario_json.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "ftalloc/reference/json_reader.h"
#include "ftalloc/reference/vehicle_json.h"

namespace ftalloc::reference {
namespace {

using nlohmann::json;

// Rejects keys of `value` not in `allowed`.
bool OnlyKnownFields(const json& value, const std::string& path, std::initializer_list<const char*> allowed,
                     std::string* error) {
  if (!value.is_object()) {
    *error = path + ": expected an object, got " + std::string(value.type_name());
    return false;
  }
  for (const auto& item : value.items()) {
    const std::string& key = item.key();  // not a structured binding: clang 14 cannot capture one
    if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; })) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      *error = path + "." + key + ": unknown field (expected one of: " + list + ")";
      return false;
    }
  }
  return true;
}

bool OptionalNumber(const json& value, const char* key, const std::string& path, double* out, std::string* error) {
  return !value.contains(key) || ReadNumber(value[key], path + "." + key, out, error);
}

bool OptionalBool(const json& value, const char* key, const std::string& path, bool* out, std::string* error) {
  if (!value.contains(key)) return true;
  if (!value[key].is_boolean()) {
    *error = path + "." + key + ": expected true or false, got " + std::string(value[key].type_name());
    return false;
  }
  *out = value[key].get<bool>();
  return true;
}

bool Positive(double v, const std::string& path, std::string* error) {
  if (v > 0) return true;
  *error = path + ": must be > 0";
  return false;
}

bool ParseChannel(const json& value, const std::string& path, ReferenceChannel* out, std::string* error) {
  if (!OnlyKnownFields(value, path, {"initial", "changes"}, error)) return false;
  double initial = 0.0;
  if (!OptionalNumber(value, "initial", path, &initial, error)) return false;
  std::vector<ReferenceChange> changes;
  if (value.contains("changes")) {
    const json& list = value["changes"];
    if (!list.is_array()) return *error = path + ".changes: expected an array", false;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string p = path + ".changes[" + std::to_string(i) + "]";
      ReferenceChange c;
      if (!OnlyKnownFields(list[i], p, {"time", "value", "duration"}, error)) return false;
      if (!list[i].contains("time") || !list[i].contains("value")) {
        return *error = p + ": needs \"time\" and \"value\"", false;
      }
      if (!ReadNumber(list[i]["time"], p + ".time", &c.time, error) ||
          !ReadNumber(list[i]["value"], p + ".value", &c.value, error) ||
          !OptionalNumber(list[i], "duration", p, &c.duration, error)) {
        return false;
      }
      if (c.duration < 0) return *error = p + ".duration: must be ≥ 0", false;
      changes.push_back(c);
    }
  }
  *out = ReferenceChannel(initial, std::move(changes));
  return true;
}

bool ParseFault(const json& value, const std::string& path, const Vehicle& vehicle, FaultEvent* out,
                std::string* error) {
  if (!OnlyKnownFields(value, path, {"actuator", "profile", "start", "duration", "effectiveness", "bias"}, error)) {
    return false;
  }
  std::string actuator, profile = "abrupt";
  if (!value.contains("actuator")) return *error = path + ".actuator: missing", false;
  if (!ReadString(value["actuator"], path + ".actuator", &actuator, error)) return false;
  out->actuator = vehicle.ActuatorIndex(actuator);
  if (out->actuator < 0) {
    return *error = path + ".actuator: '" + actuator + "' is not an actuator of " + vehicle.name, false;
  }
  if (value.contains("profile") && !ReadString(value["profile"], path + ".profile", &profile, error)) return false;
  if (!ParseFaultProfile(profile, &out->profile)) {
    return *error = path + ".profile: '" + profile + "' is not abrupt, ramp or decay", false;
  }
  if (!OptionalNumber(value, "start", path, &out->start, error) ||
      !OptionalNumber(value, "duration", path, &out->duration, error) ||
      !OptionalNumber(value, "effectiveness", path, &out->final_effectiveness, error) ||
      !OptionalNumber(value, "bias", path, &out->bias, error)) {
    return false;
  }
  if (!(out->final_effectiveness >= 0.0 && out->final_effectiveness <= 1.0)) {
    return *error = path + ".effectiveness: must be in [0, 1]", false;
  }
  if (out->profile != FaultProfile::kAbrupt && !(out->duration > 0)) {
    return *error = path + ".duration: a " + profile + " fault needs a duration > 0 s", false;
  }
  return true;
}

bool ParseInitial(const json& value, const std::string& path, AuvState* out, std::string* error) {
  static const char* const kNames[] = {"u", "v", "w", "q", "r", "x", "y", "z", "theta", "psi"};
  if (!OnlyKnownFields(value, path, {"u", "v", "w", "q", "r", "x", "y", "z", "theta", "psi"}, error)) return false;
  out->setZero();
  for (int i = 0; i < kAuvStateSize; ++i) {
    if (!OptionalNumber(value, kNames[i], path, &(*out)[i], error)) return false;
  }
  return true;
}

bool ParsePlant(const json& value, const std::string& path, SimulationConfig* c, std::string* error) {
  if (!OnlyKnownFields(value, path, {"hydrodynamics_scale", "current", "measurement_noise"}, error) ||
      !OptionalNumber(value, "hydrodynamics_scale", path, &c->hydrodynamics_scale, error)) {
    return false;
  }
  if (!Positive(c->hydrodynamics_scale, path + ".hydrodynamics_scale", error)) return false;
  for (const auto& [key, size] : {std::pair{"current", 3}, std::pair{"measurement_noise", 5}}) {
    if (!value.contains(key)) continue;
    Eigen::VectorXd v;
    if (!ReadVector(value[key], path + "." + key, &v, error)) return false;
    if (v.size() != size) {
      return *error = path + "." + key + ": expected " + std::to_string(size) + " numbers", false;
    }
    if (std::string(key) == "current") {
      c->current = v;
    } else {
      if ((v.array() < 0).any()) return *error = path + ".measurement_noise: must be ≥ 0", false;
      c->measurement_noise = v;
    }
  }
  return true;
}

bool ParseDynamics(const json& value, const std::string& path, ActuatorDynamics* d, std::string* error) {
  if (!OnlyKnownFields(value, path, {"thrust_coefficient", "thruster_time_constant", "thruster_rate_limit",
                                     "fin_time_constant", "fin_rate_limit"}, error)) {
    return false;
  }
  for (const auto& [key, field] : {std::pair{"thrust_coefficient", &d->thrust_coefficient},
                                   std::pair{"thruster_time_constant", &d->thruster_time_constant},
                                   std::pair{"thruster_rate_limit", &d->thruster_rate_limit},
                                   std::pair{"fin_time_constant", &d->fin_time_constant},
                                   std::pair{"fin_rate_limit", &d->fin_rate_limit}}) {
    if (!OptionalNumber(value, key, path, field, error)) return false;
    if (!Positive(*field, path + "." + key, error)) return false;
  }
  return true;
}

// "unit" (empty: 1 each), "range-normalised" (1 / max(|u̲|, |ū|): commands compared as fractions of
// their range) or one positive number per actuator.
bool ParseActuatorWeights(const json& value, const std::string& path, const Vehicle& vehicle, Eigen::VectorXd* out,
                          std::string* error) {
  const int n = vehicle.actuator_count();
  if (value.is_string()) {
    const std::string text = value.get<std::string>();
    if (text == "unit") {
      out->resize(0);
      return true;
    }
    if (text == "range-normalised") {
      out->resize(n);
      for (int j = 0; j < n; ++j) {
        const Actuator& a = vehicle.actuators[static_cast<std::size_t>(j)];
        (*out)[j] = 1.0 / std::max(std::abs(a.lower), std::abs(a.upper));
      }
      return true;
    }
    return *error = path + ": '" + text + "' is not unit, range-normalised or an array of numbers", false;
  }
  if (!ReadVector(value, path, out, error)) return false;
  if (out->size() != n) return *error = path + ": expected " + std::to_string(n) + " numbers, one per actuator", false;
  if ((out->array() <= 0).any()) return *error = path + ": every weight must be > 0", false;
  return true;
}

bool ParseRun(const json& value, const std::string& path, const Registry& registry, const Vehicle& vehicle,
              std::vector<AllocationRun>* runs, std::string* error) {
  if (!OnlyKnownFields(value, path, {"name", "controller", "allocator", "constrained", "fault_informed",
                                     "rate_limited", "fault_model", "actuator_weights"}, error)) {
    return false;
  }
  AllocationRun run;
  if (value.contains("actuator_weights") &&
      !ParseActuatorWeights(value["actuator_weights"], path + ".actuator_weights", vehicle, &run.actuator_weight, error)) {
    return false;
  }
  if (!value.contains("allocator")) return *error = path + ".allocator: missing", false;
  if (!ReadString(value["allocator"], path + ".allocator", &run.allocator, error)) return false;
  if (value.contains("name") && !ReadString(value["name"], path + ".name", &run.name, error)) return false;
  if (value.contains("controller") && !ReadString(value["controller"], path + ".controller", &run.controller, error)) {
    return false;
  }
  if (std::none_of(std::begin(kControllerNames), std::end(kControllerNames),
                   [&](const char* c) { return run.controller == c; })) {
    return *error = path + ".controller: '" + run.controller + "' is not sliding-mode or ts-fuzzy", false;
  }
  if (!OptionalBool(value, "constrained", path, &run.constrained, error) ||
      !OptionalBool(value, "fault_informed", path, &run.fault_informed, error) ||
      !OptionalBool(value, "rate_limited", path, &run.rate_limited, error)) {
    return false;
  }
  if (value.contains("fault_model")) {
    std::string text;
    if (!ReadString(value["fault_model"], path + ".fault_model", &text, error)) return false;
    const auto model = ParseFaultModel(text);
    if (!model) return *error = path + ".fault_model: '" + text + "' is not weight-only or effectiveness-aware", false;
    run.fault_model = *model;
  }
  if (run.allocator == "*") {  // every registered allocator
    for (const std::string& name : registry.names()) {
      AllocationRun each = run;
      each.allocator = name;
      each.name = (run.name.empty() ? run.controller : run.name) + "/" + name;
      runs->push_back(each);
    }
    return true;
  }
  if (registry.Find(run.allocator) == nullptr) {
    std::string known;
    for (const std::string& n : registry.names()) known += (known.empty() ? "" : ", ") + n;
    return *error = path + ".allocator: '" + run.allocator + "' is not registered (known: " + known + ")", false;
  }
  if (run.name.empty()) run.name = run.controller + "/" + run.allocator;
  runs->push_back(run);
  return true;
}

}  // namespace

bool ParseScenario(const json& value, const std::string& directory, const Registry& registry, Scenario* out,
                   std::string* error) {
  const std::string path = "scenario";
  if (!OnlyKnownFields(value, path, {"name", "description", "notes", "vehicle", "duration", "integration_step",
                                     "control_period", "seed", "settle_time", "fault_time", "initial",
                                     "reference", "faults", "plant", "actuator_dynamics", "recovery_bands",
                                     "runs"}, error)) {
    return false;
  }
  Scenario s;
  s.input = value;
  for (const char* key : {"name", "vehicle", "runs"}) {
    if (!value.contains(key)) return *error = path + "." + key + ": missing", false;
  }
  if (!ReadString(value["name"], path + ".name", &s.name, error)) return false;
  if (value.contains("description") && !ReadString(value["description"], path + ".description", &s.description, error)) {
    return false;
  }
  std::string vehicle;
  if (!ReadString(value["vehicle"], path + ".vehicle", &vehicle, error)) return false;
  s.vehicle_file = std::filesystem::path(vehicle).is_absolute() ? vehicle
                                                                 : (std::filesystem::path(directory) / vehicle).string();
  if (!LoadVehicle(s.vehicle_file, &s.vehicle, error, &s.vehicle_warnings)) {
    *error = path + ".vehicle: " + *error;
    return false;
  }
  SimulationConfig& c = s.config;
  double seed = static_cast<double>(c.seed);
  if (!OptionalNumber(value, "duration", path, &c.duration, error) ||
      !OptionalNumber(value, "integration_step", path, &c.integration_step, error) ||
      !OptionalNumber(value, "control_period", path, &c.control_period, error) ||
      !OptionalNumber(value, "seed", path, &seed, error) ||
      !OptionalNumber(value, "settle_time", path, &c.settle_time, error) ||
      !OptionalNumber(value, "fault_time", path, &c.fault_time, error)) {
    return false;
  }
  if (int substeps = 0; !CheckTiming(c, &substeps, error)) return *error = path + "." + *error, false;
  if (seed < 0 || seed != static_cast<double>(static_cast<std::uint64_t>(seed))) {
    return *error = path + ".seed: must be a non-negative integer", false;
  }
  c.seed = static_cast<std::uint64_t>(seed);
  if (value.contains("initial") && !ParseInitial(value["initial"], path + ".initial", &c.initial, error)) return false;
  if (value.contains("reference")) {
    const json& r = value["reference"];
    if (!OnlyKnownFields(r, path + ".reference", {"surge", "depth", "yaw"}, error)) return false;
    for (const auto& [key, channel] : {std::pair{"surge", &c.reference.surge}, std::pair{"depth", &c.reference.depth},
                                       std::pair{"yaw", &c.reference.yaw}}) {
      if (r.contains(key) && !ParseChannel(r[key], path + ".reference." + key, channel, error)) return false;
    }
  }
  if (value.contains("faults")) {
    const json& list = value["faults"];
    if (!list.is_array()) return *error = path + ".faults: expected an array", false;
    std::vector<FaultEvent> events(list.size());
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (!ParseFault(list[i], path + ".faults[" + std::to_string(i) + "]", s.vehicle, &events[i], error)) return false;
    }
    c.faults = FaultTimeline(std::move(events));
  }
  if (value.contains("plant") && !ParsePlant(value["plant"], path + ".plant", &c, error)) return false;
  if (value.contains("actuator_dynamics") &&
      !ParseDynamics(value["actuator_dynamics"], path + ".actuator_dynamics", &c.actuator_dynamics, error)) {
    return false;
  }
  if (value.contains("recovery_bands")) {
    const json& b = value["recovery_bands"];
    const std::string p = path + ".recovery_bands";
    if (!OnlyKnownFields(b, p, {"surge", "depth", "yaw"}, error) ||
        !OptionalNumber(b, "surge", p, &c.recovery_surge_band, error) ||
        !OptionalNumber(b, "depth", p, &c.recovery_depth_band, error) ||
        !OptionalNumber(b, "yaw", p, &c.recovery_yaw_band, error)) {
      return false;
    }
  }
  const json& runs = value["runs"];
  if (!runs.is_array() || runs.empty()) return *error = path + ".runs: expected a non-empty array", false;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!ParseRun(runs[i], path + ".runs[" + std::to_string(i) + "]", registry, s.vehicle, &s.runs, error)) return false;
  }
  std::set<std::string> names;
  for (const AllocationRun& r : s.runs) {
    if (!names.insert(r.name).second) return *error = path + ".runs: two runs are named '" + r.name + "'", false;
  }
  std::string check;
  ActuatorBank bank;
  if (!ActuatorBank::Create(s.vehicle, c.actuator_dynamics, &bank, &check)) {
    return *error = path + ".vehicle: " + check, false;
  }
  *out = std::move(s);
  return true;
}

bool LoadScenario(const std::string& file, const Registry& registry, Scenario* out, std::string* error) {
  json value;
  if (!LoadJsonFile(file, &value, error)) return false;
  if (!ParseScenario(value, std::filesystem::path(file).parent_path().string(), registry, out, error)) {
    *error = file + ": " + *error;
    return false;
  }
  return true;
}

}  // namespace ftalloc::reference
