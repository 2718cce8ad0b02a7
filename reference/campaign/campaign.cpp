#include "ftalloc/reference/campaign.h"

#include <chrono>
#include <random>

#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/build_info.h"
#include "ftalloc/reference/demand_sets.h"
#include "ftalloc/reference/json_reader.h"
#include "ftalloc/reference/solve_metrics.h"

namespace ftalloc::reference {
namespace {

// SplitMix64 (Steele, Lea, Flood 2014): decorrelates neighbouring (seed, k).
std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

constexpr DemandKind kKinds[] = {DemandKind::kAttainable, DemandKind::kBoundary, DemandKind::kUnattainable};

nlohmann::json HealthToJson(const std::vector<ActuatorHealth>& health) {
  nlohmann::json out = nlohmann::json::array();
  for (const ActuatorHealth& h : health) {
    nlohmann::json entry = {{"effectiveness", h.effectiveness}, {"range", h.range}};
    if (h.stuck) entry["stuck"] = *h.stuck;
    out.push_back(entry);
  }
  return out;
}

}  // namespace

CampaignCase MakeCampaignCase(const std::vector<Vehicle>& vehicles, const CampaignOptions& options,
                              std::int64_t index) {
  CampaignCase c;
  c.index = index;
  std::mt19937_64 random(SplitMix64(options.seed ^ SplitMix64(static_cast<std::uint64_t>(index))));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  c.vehicle = static_cast<int>(std::uniform_int_distribution<std::size_t>(0, vehicles.size() - 1)(random));
  const Vehicle& vehicle = vehicles[static_cast<std::size_t>(c.vehicle)];
  c.health.resize(static_cast<std::size_t>(vehicle.actuator_count()));
  if (options.draw_fault_cases && !vehicle.fault_cases.empty()) {
    const FaultCase& fault = vehicle.fault_cases[std::uniform_int_distribution<std::size_t>(
        0, vehicle.fault_cases.size() - 1)(random)];
    c.fault_case = fault.name;
    c.health = fault.health;
  }
  for (int j = 0; !options.draw_fault_cases && j < vehicle.actuator_count(); ++j) {
    ActuatorHealth& h = c.health[static_cast<std::size_t>(j)];
    // Draw every number whether used or not, so that one actuator's fault leaves the others'.
    const double faulted = unit(random), kind = unit(random), value = unit(random);
    if (faulted >= options.fault_probability) continue;
    const Actuator& a = vehicle.actuators[static_cast<std::size_t>(j)];
    if (kind < 0.25) {
      h.effectiveness = 0.0;
    } else if (kind < 0.5) {
      h.effectiveness = 0.05 + 0.95 * value;
    } else if (kind < 0.75) {
      h.range = 0.2 + 0.8 * value;
    } else {
      h.stuck = a.lower + (a.upper - a.lower) * value;
    }
  }
  const DemandKind kind = kKinds[std::uniform_int_distribution<int>(0, 2)(random)];
  c.demand_kind = DemandKindName(kind);
  Problem problem = VehicleProblem(vehicle, nullptr, options.fault_model);
  problem.health = c.health;
  c.tau = MakeDemands(problem, kind, 1, random())[0];
  return c;
}

nlohmann::json CampaignIdentity(const std::vector<Vehicle>& vehicles, const CampaignOptions& options) {
  nlohmann::json vehicle_list = nlohmann::json::array();
  for (const Vehicle& v : vehicles) {
    vehicle_list.push_back({{"name", v.name}, {"B", ToJson(v.Effectiveness())}, {"lower", ToJson(v.Lower())},
                            {"upper", ToJson(v.Upper())}});
    if (!v.axis_priority.empty()) vehicle_list.back()["axis_priority"] = v.axis_priority;  // shards must agree
    if (!options.draw_fault_cases) continue;
    nlohmann::json& cases = vehicle_list.back()["fault_cases"] = nlohmann::json::array();
    for (const FaultCase& f : v.fault_cases) cases.push_back({{"name", f.name}, {"health", HealthToJson(f.health)}});
  }
  nlohmann::json identity = {{"seed", options.seed},
          {"cases", options.cases},
          {"allocators", options.allocators},
          {"fault_model", std::string(ToString(options.fault_model))},
          {"fault_probability", options.fault_probability},
          {"vehicles", vehicle_list}};
  if (options.draw_fault_cases) identity["draw_fault_cases"] = true;
  return identity;
}

nlohmann::json CampaignHeader(const nlohmann::json& identity, int shard_index, int shard_count) {
  return {{"type", "header"},
          {"format", "ftalloc-campaign/1"},
          {"campaign", identity},
          {"shard", {{"index", shard_index}, {"count", shard_count}}},
          {"latency_us", "steady_clock wall time of one allocate() of a fresh allocator (cold), on a worker thread "
                         "pinned to one CPU"},
          {"provenance", Provenance()}};
}

bool CampaignRunner::Init(std::vector<Vehicle> vehicles, CampaignOptions options, const Registry& registry,
                          std::string* error) {
  if (vehicles.empty()) {
    *error = "no vehicles";
    return false;
  }
  if (options.allocators.empty()) options.allocators = registry.names();
  entries_.clear();
  for (const std::string& name : options.allocators) {
    const RegisteredAllocator* entry = registry.Find(name);
    if (entry == nullptr) {
      *error = "unknown allocator '" + name + "' (ftalloc list shows the registered ones)";
      return false;
    }
    entries_.push_back(entry);
  }
  vehicles_ = std::move(vehicles);
  options_ = std::move(options);
  return true;
}

std::vector<nlohmann::json> CampaignRunner::Run(std::int64_t index, const std::vector<bool>& skip_allocator) const {
  const CampaignCase c = MakeCampaignCase(vehicles_, options_, index);
  const Vehicle& vehicle = vehicles_[static_cast<std::size_t>(c.vehicle)];
  Problem problem = VehicleProblem(vehicle, nullptr, options_.fault_model);
  problem.health = c.health;
  problem.tau = c.tau;
  EffectiveProblemBuilder faulted;
  std::vector<nlohmann::json> records;
  bool built = false;
  for (std::size_t a = 0; a < entries_.size(); ++a) {
    if (a < skip_allocator.size() && skip_allocator[a]) continue;
    std::unique_ptr<Allocator> allocator = entries_[a]->Create({vehicle.axis_priority});
    Solution solution;
    const auto start = std::chrono::steady_clock::now();
    const Status status = allocator->allocate(problem, &solution);
    const auto stop = std::chrono::steady_clock::now();
    nlohmann::json record = {{"type", "case"},
                             {"case", index},
                             {"vehicle", vehicle.name},
                             {"health", HealthToJson(c.health)},
                             {"demand_kind", c.demand_kind},
                             {"tau", ToJson(c.tau)},
                             {"allocator", entries_[a]->name},
                             {"status", std::string(ToString(status))}};
    if (!c.fault_case.empty()) record["fault_case"] = c.fault_case;
    if (solution.IsUsable()) {
      if (!built) {
        faulted.Build(problem);  // valid: the allocator accepted it
        built = true;
      }
      const double error = AllocationError(problem, solution.tau_achieved);
      record["error"] = error;
      record["relative_error"] = RelativeExcess(problem, faulted.effective(), solution.tau_achieved, 0.0);
      record["effort"] = solution.u.norm();
      record["bound_violations"] = CountBoundViolations(faulted, solution.u);
      record["u"] = ToJson(solution.u);
    } else {
      record["error"] = nullptr;
      record["relative_error"] = nullptr;
      record["effort"] = nullptr;
      record["bound_violations"] = nullptr;
      record["u"] = nullptr;
      record["message"] = std::string(solution.message());
    }
    record["iterations"] = solution.iterations;
    record["latency_us"] = std::chrono::duration<double, std::micro>(stop - start).count();
    records.push_back(std::move(record));
  }
  return records;
}

}  // namespace ftalloc::reference
