#include "ftalloc/reference/campaign.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <sstream>

#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/build_info.h"
#include "ftalloc/reference/demand_sets.h"
#include "ftalloc/reference/json_reader.h"
#include "ftalloc/reference/percentile.h"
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

std::vector<nlohmann::json> CampaignRunner::Run(std::int64_t index, const std::vector<bool>& skip_allocator) {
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

std::string CampaignSummary(const std::vector<nlohmann::json>& records, const std::vector<std::string>& allocators) {
  struct Total {
    std::map<std::string, int> status;
    std::vector<double> errors;
    int violations = 0;
    std::vector<double> latency;
  };
  // Per allocator and demand kind: the unattainable demands' errors would drown the others'.
  std::map<std::pair<std::string, std::string>, Total> totals;
  for (const nlohmann::json& r : records) {
    Total& t = totals[{r["allocator"].get<std::string>(), r.value("demand_kind", "")}];
    ++t.status[r["status"].get<std::string>()];
    if (r["relative_error"].is_number()) t.errors.push_back(r["relative_error"].get<double>());
    if (r["bound_violations"].is_number()) t.violations += r["bound_violations"].get<int>();
    if (r["latency_us"].is_number()) t.latency.push_back(r["latency_us"].get<double>());
  }
  std::ostringstream out;
  char line[320];
  std::snprintf(line, sizeof line, "%-29s %-12s %7s %7s %7s %7s %9s %9s %9s %9s %5s %8s\n", "allocator", "demands",
                "records", "exact", "best", "other", "err_p50", "err_p90", "err_p99", "err_max", "viol", "p99_us");
  out << line;
  for (const std::string& name : allocators) {
    for (const char* kind : {"attainable", "boundary", "unattainable"}) {
      const auto it = totals.find({name, kind});
      if (it == totals.end()) continue;
      const Total& t = it->second;
      int count = 0;
      for (const auto& [status, n] : t.status) count += n;
      const int exact = t.status.count("exact") ? t.status.at("exact") : 0;
      const int best = t.status.count("best-effort") ? t.status.at("best-effort") : 0;
      const double max_error = t.errors.empty() ? 0.0 : *std::max_element(t.errors.begin(), t.errors.end());
      std::snprintf(line, sizeof line, "%-29s %-12s %7d %7d %7d %7d %9.2e %9.2e %9.2e %9.2e %5d %8.2f\n",
                    name.c_str(), kind, count, exact, best, count - exact - best, Percentile(t.errors, 0.5),
                    Percentile(t.errors, 0.9), Percentile(t.errors, 0.99), max_error, t.violations,
                    Percentile(t.latency, 0.99));
      out << line;
    }
  }
  out << "err: ‖W_v(Bu−τ)‖/‖W_v(|τ|+r)‖ (r: each axis' reach) per record (usable statuses; unattainable demands are 3 × a boundary one,\n"
         "most of their miss is unavoidable: active-set-sls' is the least possible); other: max-iterations, invalid-input (e.g. every actuator\n"
         "failed) or numerical-failure; viol: commands outside the faulted bounds; p99_us: unpinned wall time\n"
         "of one allocate() on a fresh allocator (cold).\n";
  return out.str();
}

}  // namespace ftalloc::reference
