#include "ftalloc/reference/problem_json.h"

#include <cmath>
#include <limits>
#include <set>

#include "ftalloc/reference/axis_priorities.h"
#include "ftalloc/reference/json_reader.h"

namespace ftalloc::reference {
namespace {

using nlohmann::json;

bool ParseHealth(const json& value, const std::string& path, ActuatorHealth* out, std::string* error) {
  if (!value.is_object()) {
    *error = path + ": expected an object {\"effectiveness\", \"range\", \"stuck\"}, got " +
             std::string(value.type_name());
    return false;
  }
  for (const auto& [key, field] : value.items()) {
    const std::string field_path = path + "." + key;
    if (key == "effectiveness") {
      if (!ReadNumber(field, field_path, &out->effectiveness, error)) return false;
    } else if (key == "range") {
      if (!ReadNumber(field, field_path, &out->range, error)) return false;
    } else if (key == "stuck") {
      if (field.is_null()) continue;
      double stuck = 0.0;
      if (!ReadNumber(field, field_path, &stuck, error)) return false;
      out->stuck = stuck;
    } else {
      *error = field_path + ": unknown field (expected effectiveness, range, stuck)";
      return false;
    }
  }
  return true;
}

// Rate limits: numbers ≥ 0, or null / "inf" for an actuator without one (+∞; JSON has no ∞).
bool ReadRateLimits(const json& value, const std::string& path, Eigen::VectorXd* out, std::string* error) {
  if (!value.is_array()) {
    *error = path + ": expected an array with one rate (units/s) per actuator";
    return false;
  }
  out->resize(static_cast<Eigen::Index>(value.size()));
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string entry_path = path + "[" + std::to_string(i) + "]";
    if (value[i].is_null() || (value[i].is_string() && value[i].get<std::string>() == "inf")) {
      (*out)[static_cast<Eigen::Index>(i)] = std::numeric_limits<double>::infinity();
    } else if (!ReadNumber(value[i], entry_path, &(*out)[static_cast<Eigen::Index>(i)], error)) {
      return false;
    }
  }
  return true;
}

}  // namespace

bool ParseProblem(const json& value, const std::string& path, Problem* out, std::string* error,
                  std::vector<int>* axis_priority) {
  if (!value.is_object()) {
    *error = path + ": expected a problem object, got " + std::string(value.type_name());
    return false;
  }
  static const std::set<std::string> kRequired = {"B", "tau", "lower", "upper"};
  for (const std::string& key : kRequired) {
    if (!value.contains(key)) {
      *error = path + "." + key + ": missing (required: B, tau, lower, upper)";
      return false;
    }
  }
  Problem p;
  for (const auto& [key, field] : value.items()) {
    const std::string field_path = path + "." + key;
    bool ok = true;
    if (key == "B") {
      ok = ReadMatrix(field, field_path, &p.B, error);
    } else if (key == "tau") {
      ok = ReadVector(field, field_path, &p.tau, error);
    } else if (key == "lower") {
      ok = ReadVector(field, field_path, &p.lower, error);
    } else if (key == "upper") {
      ok = ReadVector(field, field_path, &p.upper, error);
    } else if (key == "preferred") {
      ok = ReadVector(field, field_path, &p.preferred, error);
    } else if (key == "actuator_weights") {
      ok = ReadVector(field, field_path, &p.actuator_weight, error);
    } else if (key == "demand_weights") {
      ok = ReadVector(field, field_path, &p.demand_weight, error);
    } else if (key == "gamma") {
      ok = ReadNumber(field, field_path, &p.gamma, error);
    } else if (key == "previous_command") {
      ok = ReadVector(field, field_path, &p.previous_command, error);
    } else if (key == "rate_limit") {
      ok = ReadRateLimits(field, field_path, &p.rate_limit, error);
    } else if (key == "cycle_time") {
      ok = ReadNumber(field, field_path, &p.cycle_time, error);
    } else if (key == "health") {
      if (!field.is_array()) {
        *error = field_path + ": expected an array with one object per actuator";
        return false;
      }
      p.health.resize(field.size());
      for (std::size_t i = 0; i < field.size() && ok; ++i) {
        ok = ParseHealth(field[i], field_path + "[" + std::to_string(i) + "]", &p.health[i], error);
      }
    } else if (key == "fault_model") {
      std::string name;
      ok = ReadString(field, field_path, &name, error);
      if (ok) {
        const auto model = ParseFaultModel(name);
        if (!model) {
          *error = field_path + ": \"" + name + "\" is not weight-only or effectiveness-aware";
          return false;
        }
        p.fault_model = *model;
      }
    } else if (key == "priorities") {
      // read below, once B gives the number of rows
    } else if (key == "name" || key == "comment" || key == "notes" || key == "seed" || key == "source" ||
               key == "open_defect" || key == "open_exactness_defect") {
      // Descriptive fields kept by regression files; not part of the problem.
    } else {
      *error = field_path + ": unknown field";
      return false;
    }
    if (!ok) return false;
  }
  std::vector<int> levels;
  if (value.contains("priorities") &&
      !ParseAxisPriorities(value["priorities"], path + ".priorities", ProblemPriorityRows(static_cast<int>(p.B.rows())),
                           &levels, error)) {
    return false;
  }
  if (axis_priority != nullptr) *axis_priority = std::move(levels);
  *out = std::move(p);
  return true;
}

bool ParseProblems(const json& value, std::vector<Problem>* out, bool* was_array, std::string* error,
                   std::vector<std::vector<int>>* axis_priorities) {
  out->clear();
  *was_array = value.is_array();
  const std::size_t count = value.is_array() ? value.size() : 1;
  out->resize(count);
  std::vector<std::vector<int>> levels(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::string path = *was_array ? "problems[" + std::to_string(i) + "]" : "problem";
    if (!ParseProblem(*was_array ? value[i] : value, path, &(*out)[i], error, &levels[i])) return false;
  }
  if (axis_priorities != nullptr) *axis_priorities = std::move(levels);
  return true;
}

json ProblemToJson(const Problem& p) {
  json j = {{"B", ToJson(p.B)}, {"tau", ToJson(p.tau)}, {"lower", ToJson(p.lower)},
            {"upper", ToJson(p.upper)}, {"gamma", p.gamma},
            {"fault_model", std::string(ToString(p.fault_model))}};
  if (p.preferred.size() > 0) j["preferred"] = ToJson(p.preferred);
  if (p.actuator_weight.size() > 0) j["actuator_weights"] = ToJson(p.actuator_weight);
  if (p.demand_weight.size() > 0) j["demand_weights"] = ToJson(p.demand_weight);
  if (p.has_rate_limits()) {
    json rates = json::array();
    for (Eigen::Index j = 0; j < p.rate_limit.size(); ++j) {
      rates.push_back(std::isinf(p.rate_limit[j]) ? json("inf") : json(p.rate_limit[j]));
    }
    j["rate_limit"] = rates;
  }
  if (p.previous_command.size() > 0) j["previous_command"] = ToJson(p.previous_command);
  if (p.cycle_time != 0.0) j["cycle_time"] = p.cycle_time;
  if (!p.health.empty()) {
    json health = json::array();
    for (const ActuatorHealth& h : p.health) {
      json entry = {{"effectiveness", h.effectiveness}, {"range", h.range}};
      if (h.stuck) entry["stuck"] = *h.stuck;
      health.push_back(entry);
    }
    j["health"] = health;
  }
  return j;
}

json SolutionToJson(std::string_view allocator, const Solution& s) {
  const bool has_command = s.IsUsable() || s.status == Status::kNumericalFailure;
  json unreachable = json::array();
  for (int i = 0; i < 64; ++i) {
    if ((s.unreachable_axes >> i) & 1u) unreachable.push_back(i);
  }
  return {{"allocator", std::string(allocator)},
          {"status", std::string(ToString(s.status))},
          {"u", has_command && s.u.allFinite() ? ToJson(s.u) : json(nullptr)},
          {"tau_achieved", has_command && s.tau_achieved.allFinite() ? ToJson(s.tau_achieved) : json(nullptr)},
          {"iterations", s.iterations},
          {"message", std::string(s.message())},
          {"rank", s.rank},
          {"unreachable_axes", unreachable}};
}

}  // namespace ftalloc::reference
