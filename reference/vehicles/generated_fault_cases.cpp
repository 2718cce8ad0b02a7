#include "ftalloc/reference/generated_fault_cases.h"

namespace ftalloc::reference {
namespace {

FaultCase FailedCase(const Vehicle& vehicle, const std::vector<const PhysicalActuator*>& failed) {
  FaultCase fault;
  fault.health.resize(static_cast<std::size_t>(vehicle.actuator_count()));
  for (std::size_t i = 0; i < failed.size(); ++i) {
    fault.name += (i == 0 ? "" : "-and-") + failed[i]->name;
    for (int column : failed[i]->columns) fault.health[static_cast<std::size_t>(column)].effectiveness = 0.0;
  }
  fault.name += "-failed";
  return fault;
}

}  // namespace

bool ParseGeneratedFaults(const std::string& name, GeneratedFaults* out) {
  if (name == "all-single") {
    *out = GeneratedFaults::kAllSingle;
  } else if (name == "all-pairs") {
    *out = GeneratedFaults::kAllPairs;
  } else {
    return false;
  }
  return true;
}

std::vector<PhysicalActuator> PhysicalActuators(const Vehicle& vehicle) {
  std::vector<PhysicalActuator> out;
  for (int j = 0; j < vehicle.actuator_count(); ++j) {
    const Actuator& a = vehicle.actuators[static_cast<std::size_t>(j)];
    if (!a.physical_actuator.empty() && !out.empty() && out.back().name == a.physical_actuator) {
      out.back().columns.push_back(j);
    } else {
      out.push_back({a.physical_actuator.empty() ? a.name : a.physical_actuator, {j}});
    }
  }
  return out;
}

bool GenerateFaultCases(const Vehicle& vehicle, GeneratedFaults kind, int max_cases, std::vector<FaultCase>* out,
                        std::string* error) {
  const std::vector<PhysicalActuator> actuators = PhysicalActuators(vehicle);
  const long long n = static_cast<long long>(actuators.size());
  const long long count = kind == GeneratedFaults::kAllSingle ? n : n + n * (n - 1) / 2;
  if (count > max_cases) {
    *error = vehicle.name + ": " + (kind == GeneratedFaults::kAllSingle ? "all-single" : "all-pairs") + " gives " +
             std::to_string(count) + " fault cases, more than --max-fault-cases " + std::to_string(max_cases);
    return false;
  }
  out->clear();
  for (const PhysicalActuator& a : actuators) out->push_back(FailedCase(vehicle, {&a}));
  if (kind == GeneratedFaults::kAllPairs) {
    for (std::size_t a = 0; a < actuators.size(); ++a) {
      for (std::size_t b = a + 1; b < actuators.size(); ++b) {
        out->push_back(FailedCase(vehicle, {&actuators[a], &actuators[b]}));
      }
    }
  }
  return true;
}

}  // namespace ftalloc::reference
