#include "ftalloc/reference/recommendation.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <sstream>

#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/build_info.h"
#include "ftalloc/reference/percentile.h"
#include "ftalloc/reference/demand_sets.h"
#include "ftalloc/reference/solve_metrics.h"

namespace ftalloc::reference {
namespace {

constexpr DemandKind kKinds[] = {DemandKind::kAttainable, DemandKind::kBoundary, DemandKind::kUnattainable};

// 0: exact (excess ≤ 1e-6 of ‖W_v(|τ| + r)‖, MissScale), 1: near (≤ 1e-3), 2: approximate.
int Tier(double excess) { return excess <= 1e-6 ? 0 : excess <= 1e-3 ? 1 : 2; }
const char* TierName(int tier) { return tier == 0 ? "exact" : tier == 1 ? "near-exact" : "approximate"; }

std::string Format(const char* format, double a, double b = 0.0, double c = 0.0) {
  char text[256];
  std::snprintf(text, sizeof text, format, a, b, c);
  return text;
}

struct DemandSet {
  bool healthy;
  const std::vector<int>* axis_priority;  // the vehicle's (AllocatorConfig)
  Problem problem;
  std::vector<Eigen::VectorXd> demands;
  std::vector<double> least_error;  // active-set-sls' miss per demand
  DemandKind kind;
};

// One allocator's running totals over the demand sets assessed so far.
struct Tally {
  AllocatorAssessment assessment;
  std::vector<double> latency_us;
  double healthy_sum = 0.0, fault_sum = 0.0;
  int healthy_count = 0, fault_count = 0;
};

// The fault cases to assess, nullptr for healthy; false with *error for a name the vehicle lacks.
bool SelectFaultCases(const Vehicle& vehicle, const std::vector<std::string>& wanted_cases,
                      std::vector<const FaultCase*>* cases, std::string* error) {
  if (wanted_cases.empty()) {
    cases->push_back(nullptr);
    for (const FaultCase& f : vehicle.fault_cases) cases->push_back(&f);
    return true;
  }
  for (const std::string& wanted : wanted_cases) {
    if (wanted == "healthy") {
      cases->push_back(nullptr);
      continue;
    }
    const auto it = std::find_if(vehicle.fault_cases.begin(), vehicle.fault_cases.end(),
                                 [&](const FaultCase& f) { return f.name == wanted; });
    if (it == vehicle.fault_cases.end()) {
      std::string known = "healthy";
      for (const FaultCase& f : vehicle.fault_cases) known += ", '" + f.name + "'";
      *error = "--faults: vehicle '" + vehicle.name + "' has no fault case '" + wanted + "' (it has: " + known + ")";
      return false;
    }
    cases->push_back(&*it);
  }
  return true;
}

// One fault case's three demand sets, with the least miss active-set-sls achieves on each demand.
std::vector<DemandSet> MakeCaseSets(const Vehicle& vehicle, const FaultCase* fault, const std::string& fault_name,
                                    const RecommendOptions& options, const RegisteredAllocator& sls) {
  std::vector<DemandSet> sets;
  for (DemandKind kind : kKinds) {
    DemandSet set{fault == nullptr, &vehicle.axis_priority, VehicleProblem(vehicle, fault, options.fault_model), {}, {},
                  kind};
    const std::uint64_t seed =
        options.seed ^ std::hash<std::string>{}(vehicle.name + "/" + fault_name + "/" + DemandKindName(kind));
    set.demands = MakeDemands(set.problem, kind, options.demands_per_set, seed);
    auto reference = sls.create();
    Solution solution;
    for (const Eigen::VectorXd& tau : set.demands) {
      set.problem.tau = tau;
      reference->allocate(set.problem, &solution);
      set.least_error.push_back(solution.IsUsable() ? AllocationError(set.problem, solution.tau_achieved) : 0.0);
    }
    sets.push_back(std::move(set));
  }
  return sets;
}

// Runs a fresh allocator over one demand set (after one untimed warm-up solve) into *tally.
void AssessOnSet(const Registry& registry, DemandSet& set, Tally* tally) {
  AllocatorAssessment& a = tally->assessment;
  auto allocator = registry.Create(a.allocator, {*set.axis_priority});
  EffectiveProblemBuilder faulted;
  faulted.Build(set.problem);
  Solution solution;
  set.problem.tau = set.demands.front();
  allocator->allocate(set.problem, &solution);  // warm-up: sizes the workspace
  allocator->reset();
  for (std::size_t d = 0; d < set.demands.size(); ++d) {
    set.problem.tau = set.demands[d];
    const auto start = std::chrono::steady_clock::now();
    const Status status = allocator->allocate(set.problem, &solution);
    const auto stop = std::chrono::steady_clock::now();
    tally->latency_us.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
    ++a.solves;
    double excess = 1.0;  // an unusable solve counts as a total miss
    if (set.kind != DemandKind::kUnattainable) {
      ++a.attainable_solves;
      a.attainable_exact += status == Status::kExact ? 1 : 0;
    }
    if (solution.IsUsable()) {
      faulted.UpdateDemand(set.problem);
      excess = RelativeExcess(set.problem, faulted.effective(), solution.tau_achieved, set.least_error[d]);
      a.bound_violations += CountBoundViolations(faulted, solution.u);
    } else {
      ++a.unusable;
    }
    double& worst = set.healthy ? a.healthy_excess_max : a.fault_excess_max;
    worst = std::max(worst, excess);
    (set.healthy ? tally->healthy_sum : tally->fault_sum) += excess;
    ++(set.healthy ? tally->healthy_count : tally->fault_count);
  }
}

// Means, percentiles, the exclusion and the reasons, from the totals.
AllocatorAssessment Conclude(Tally& tally, const RecommendOptions& options) {
  AllocatorAssessment a = std::move(tally.assessment);
  a.healthy_excess_mean = tally.healthy_sum / std::max(1, tally.healthy_count);
  a.fault_excess_mean = tally.fault_sum / std::max(1, tally.fault_count);
  a.latency_p50_us = Percentile(tally.latency_us, 0.50);
  a.latency_p99_us = Percentile(tally.latency_us, 0.99);
  if (a.bound_violations > 0) {
    a.excluded = true;
    a.exclusion = std::to_string(a.bound_violations) + " command(s) outside their bounds";
  } else if (a.latency_p99_us > options.latency_budget_us) {
    a.excluded = true;
    a.exclusion =
        Format("p99 latency %.1f µs exceeds the budget of %.1f µs", a.latency_p99_us, options.latency_budget_us);
  }
  if (tally.healthy_count > 0) {
    a.reasons.push_back(std::string(TierName(Tier(a.healthy_excess_max))) + " when healthy: " +
                        Format("worst excess error %.1e, mean %.1e of ‖W_v(|τ| + r)‖", a.healthy_excess_max,
                               a.healthy_excess_mean));
  }
  if (tally.fault_count > 0) {
    a.reasons.push_back(std::string(TierName(Tier(a.fault_excess_max))) + " under faults: " +
                        Format("worst excess error %.1e, mean %.1e", a.fault_excess_max, a.fault_excess_mean));
  }
  a.reasons.push_back(std::to_string(a.attainable_exact) + "/" + std::to_string(a.attainable_solves) +
                      " attainable demands met exactly" +
                      (a.unusable > 0 ? ", " + std::to_string(a.unusable) + " unusable solve(s)" : ""));
  a.reasons.push_back(Format("latency p50 %.2f µs, p99 %.2f µs ", a.latency_p50_us, a.latency_p99_us) +
                      (a.latency_p99_us <= options.latency_budget_us ? "within" : "over") +
                      Format(" the budget of %.0f µs", options.latency_budget_us));
  return a;
}

// Excluded last; then exactness when healthy, robustness under faults (tiers); among the exact
// ones the faster first (their excess is rounding noise), among the others the smaller mean
// excess first, then the faster.
void Rank(std::vector<AllocatorAssessment>* ranking) {
  auto key = [](const AllocatorAssessment& a) {
    const int healthy = Tier(a.healthy_excess_max), faults = Tier(a.fault_excess_max);
    const double mean_excess = healthy == 0 && faults == 0 ? 0.0 : a.healthy_excess_mean + a.fault_excess_mean;
    return std::make_tuple(a.excluded, healthy, faults, mean_excess, a.latency_p50_us);
  };
  std::stable_sort(ranking->begin(), ranking->end(),
                   [&](const AllocatorAssessment& x, const AllocatorAssessment& y) { return key(x) < key(y); });
  for (std::size_t i = 0; i < ranking->size(); ++i) (*ranking)[i].rank = static_cast<int>(i) + 1;
}

}  // namespace

bool Recommend(const Vehicle& vehicle, const RecommendOptions& options, const Registry& registry,
               Recommendation* out, std::string* error) {
  const std::vector<std::string> names = options.allocators.empty() ? registry.names() : options.allocators;
  for (const std::string& name : names) {
    if (registry.Find(name) == nullptr) {
      *error = "--allocators: unknown allocator '" + name + "' (ftalloc list shows the registered ones)";
      return false;
    }
  }
  const RegisteredAllocator* sls = registry.Find("active-set-sls");
  if (sls == nullptr) {
    *error = "the reference allocator 'active-set-sls' is not registered";
    return false;
  }
  std::vector<const FaultCase*> cases;
  if (!SelectFaultCases(vehicle, options.fault_cases, &cases, error)) return false;
  out->vehicle = vehicle.name;
  out->fault_cases.clear();
  out->ranking.clear();

  std::vector<Tally> tallies(names.size());
  for (std::size_t k = 0; k < names.size(); ++k) tallies[k].assessment.allocator = names[k];
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const std::string fault_name = cases[c] ? cases[c]->name : "healthy";
    out->fault_cases.push_back(fault_name);
    std::vector<DemandSet> sets = MakeCaseSets(vehicle, cases[c], fault_name, options, *sls);
    for (Tally& tally : tallies) {
      for (DemandSet& set : sets) AssessOnSet(registry, set, &tally);
    }
    if (options.on_fault_case) options.on_fault_case(static_cast<int>(c) + 1, static_cast<int>(cases.size()), fault_name);
  }
  for (Tally& tally : tallies) out->ranking.push_back(Conclude(tally, options));
  Rank(&out->ranking);
  return true;
}

nlohmann::json RecommendationToJson(const Recommendation& r, const RecommendOptions& options) {
  nlohmann::json ranking = nlohmann::json::array();
  for (const AllocatorAssessment& a : r.ranking) {
    ranking.push_back({{"rank", a.rank}, {"allocator", a.allocator}, {"excluded", a.excluded},
                       {"exclusion", a.exclusion}, {"solves", a.solves},
                       {"attainable_solves", a.attainable_solves}, {"attainable_exact", a.attainable_exact},
                       {"unusable", a.unusable}, {"bound_violations", a.bound_violations},
                       {"healthy_excess_max", a.healthy_excess_max}, {"healthy_excess_mean", a.healthy_excess_mean},
                       {"fault_excess_max", a.fault_excess_max}, {"fault_excess_mean", a.fault_excess_mean},
                       {"latency_p50_us", a.latency_p50_us}, {"latency_p99_us", a.latency_p99_us},
                       {"reasons", a.reasons}});
  }
  return {{"provenance", Provenance()},
          {"options", {{"demands_per_set", options.demands_per_set}, {"seed", options.seed},
                       {"latency_budget_us", options.latency_budget_us},
                       {"fault_model", std::string(ToString(options.fault_model))}}},
          {"vehicle", r.vehicle},
          {"fault_cases", r.fault_cases},
          {"ranking", ranking}};
}

std::string RecommendationTable(const Recommendation& r, const RecommendOptions& options) {
  std::ostringstream out;
  out << "vehicle " << r.vehicle << ", " << r.fault_cases.size() << " fault case(s), latency budget "
      << options.latency_budget_us << " µs (p99)\n";
  char line[256];
  std::snprintf(line, sizeof line, "%4s %-29s %-11s %-11s %9s %9s %9s %9s\n", "rank", "allocator", "healthy",
                "faults", "h_excess", "f_excess", "p50_us", "p99_us");
  out << line;
  for (const AllocatorAssessment& a : r.ranking) {
    std::snprintf(line, sizeof line, "%4d %-29s %-11s %-11s %9.1e %9.1e %9.2f %9.2f\n", a.rank, a.allocator.c_str(),
                  TierName(Tier(a.healthy_excess_max)), TierName(Tier(a.fault_excess_max)), a.healthy_excess_max,
                  a.fault_excess_max, a.latency_p50_us, a.latency_p99_us);
    out << line;
  }
  out << "\nreasons:\n";
  for (const AllocatorAssessment& a : r.ranking) {
    out << "  " << a.rank << ". " << a.allocator << (a.excluded ? "  EXCLUDED: " + a.exclusion : "") << '\n';
    for (const std::string& reason : a.reasons) out << "       - " << reason << '\n';
  }
  out << "excess: worst miss ‖W_v(Bu−τ)‖ beyond the least attainable (active-set-sls), ÷ ‖W_v(|τ|+r)‖ (r: each axis' reach); exact ≤ 1e-6,\n"
         "near-exact ≤ 1e-3 (active-set-sls is the reference, 0 by construction; proptests check it against an\n"
         "independent oracle). Ranked by: within budget and bounds, healthy tier, fault tier, then p50 among the\n"
         "exact, mean excess then p50 among the others.\n"
         "Latency is unpinned wall time of allocate() in this process; bench/ measures it properly.\n";
  return out.str();
}

}  // namespace ftalloc::reference
