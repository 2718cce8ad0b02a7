#include "ftalloc/reference/recommendation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>

#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/demand_sets.h"
#include "ftalloc/reference/least_miss.h"
#include "ftalloc/reference/pinned_latency.h"
#include "ftalloc/reference/solve_metrics.h"
#include "recommendation_parts.h"

namespace ftalloc::reference {
namespace {

using detail::DemandSet;
using detail::Tally;

constexpr DemandKind kKinds[] = {DemandKind::kAttainable, DemandKind::kBoundary, DemandKind::kUnattainable};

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

// One fault case's three demand sets, with the least attainable miss of each demand.
std::vector<DemandSet> MakeCaseSets(const Vehicle& vehicle, const FaultCase* fault, const std::string& fault_name,
                                    const RecommendOptions& options, const RegisteredAllocator& sls,
                                    Recommendation* out) {
  std::vector<DemandSet> sets;
  LeastMissSolver solver;
  EffectiveProblemBuilder faulted;
  for (DemandKind kind : kKinds) {
    DemandSet set{fault == nullptr, fault_name, &vehicle.axis_priority,
                  VehicleProblem(vehicle, fault, options.fault_model), {}, {}, kind};
    const std::uint64_t seed =
        options.seed ^ std::hash<std::string>{}(vehicle.name + "/" + fault_name + "/" + DemandKindName(kind));
    set.demands = MakeDemands(set.problem, kind, options.demands_per_set, seed);
    faulted.Build(set.problem);
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t d = 0; d < set.demands.size(); ++d) {
      set.problem.tau = set.demands[d];
      faulted.UpdateDemand(set.problem);
      const ExcessDefect where{"", "", fault_name, DemandKindName(kind), static_cast<int>(d), 0.0};
      set.least_error.push_back(detail::LeastError(set.problem, faulted.effective(), where, solver, sls, out));
    }
    out->reference_us_per_demand +=
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    sets.push_back(std::move(set));
  }
  return sets;
}

// One untimed pass judging every answer, then latency_repeats timed passes (pass 0 is the judged
// one), each after an untimed warm-up solve and a reset(), on a fresh allocator.
void AssessOnSet(const Registry& registry, const RecommendOptions& options, DemandSet& set, Tally* tally,
                 Recommendation* out) {
  AllocatorAssessment& a = tally->assessment;
  auto allocator = registry.Create(a.allocator, {*set.axis_priority});
  EffectiveProblemBuilder faulted;
  faulted.Build(set.problem);
  Solution solution;
  tally->latency_us.resize(static_cast<std::size_t>(std::max(1, options.latency_repeats)));
  for (std::size_t pass = 0; pass < tally->latency_us.size(); ++pass) {
    set.problem.tau = set.demands.front();
    allocator->allocate(set.problem, &solution);  // warm-up: sizes the workspace
    allocator->reset();
    for (std::size_t d = 0; d < set.demands.size(); ++d) {
      set.problem.tau = set.demands[d];
      const auto start = std::chrono::steady_clock::now();
      const Status status = allocator->allocate(set.problem, &solution);
      const auto stop = std::chrono::steady_clock::now();
      tally->latency_us[pass].push_back(std::chrono::duration<double, std::micro>(stop - start).count());
      if (pass > 0) continue;
      ++a.solves;
      double excess = 1.0;  // an unusable solve counts as a total miss
      if (set.kind != DemandKind::kUnattainable) {
        ++a.attainable_solves;
        a.attainable_exact += status == Status::kExact ? 1 : 0;
      }
      if (solution.IsUsable()) {
        faulted.UpdateDemand(set.problem);
        excess = detail::JudgedExcess(set.problem, faulted.effective(), solution, set.least_error[d],
                                      {"", "", set.fault_case, DemandKindName(set.kind), static_cast<int>(d), 0.0},
                                      tally, out);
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
    *error = "the fallback allocator 'active-set-sls' is not registered";
    return false;
  }
  std::vector<const FaultCase*> cases;
  if (!SelectFaultCases(vehicle, options.fault_cases, &cases, error)) return false;
  *out = Recommendation{};
  out->vehicle = vehicle.name;
  const PinnedThread pinned;
  out->pinned_cpu = pinned.cpu();

  std::vector<Tally> tallies(names.size());
  for (std::size_t k = 0; k < names.size(); ++k) {
    tallies[k].assessment.allocator = names[k];
    tallies[k].assessment.warm_start = registry.Find(names[k])->traits.warm_start;
  }
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const std::string fault_name = cases[c] ? cases[c]->name : "healthy";
    out->fault_cases.push_back(fault_name);
    std::vector<DemandSet> sets = MakeCaseSets(vehicle, cases[c], fault_name, options, *sls, out);
    detail::Trajectory trajectory = detail::MakeTrajectory(vehicle, cases[c], fault_name, options, *sls, out);
    for (Tally& tally : tallies) {
      for (DemandSet& set : sets) AssessOnSet(registry, options, set, &tally, out);
      detail::AssessOnTrajectory(registry, options, trajectory, &tally, out);
    }
    if (options.on_fault_case) options.on_fault_case(static_cast<int>(c) + 1, static_cast<int>(cases.size()), fault_name);
  }
  out->reference_us_per_demand /= std::max(1, out->reference_demands);
  if (!tallies.empty() && !tallies[0].latency_us.empty()) {
    out->samples_per_pass = static_cast<int>(tallies[0].latency_us[0].size());
    out->trajectory_samples_per_pass = static_cast<int>(tallies[0].trajectory.latency_us[0].size());
  }
  for (Tally& tally : tallies) out->ranking.push_back(detail::Conclude(tally, options));
  detail::Rank(&out->ranking);
  return true;
}

}  // namespace ftalloc::reference
