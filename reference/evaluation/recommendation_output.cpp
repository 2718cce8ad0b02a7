#include <cmath>
#include <cstdio>
#include <sstream>

#include "ftalloc/reference/build_info.h"
#include "ftalloc/reference/least_miss.h"
#include "ftalloc/reference/recommendation.h"

namespace ftalloc::reference {
namespace {

// JSON has no NaN or ∞: those are written as the strings "nan", "inf", "-inf".
nlohmann::json Number(double value) {
  if (std::isfinite(value)) return value;
  return std::isnan(value) ? "nan" : value > 0 ? "inf" : "-inf";
}

nlohmann::json DefectsToJson(const Recommendation& r) {
  nlohmann::json defects = nlohmann::json::array();
  for (const ExcessDefect& d : r.defects) {
    defects.push_back({{"kind", d.kind}, {"allocator", d.allocator}, {"fault_case", d.fault_case},
                       {"demand_kind", d.demand_kind}, {"demand", d.demand}, {"value", Number(d.excess)}});
  }
  return defects;
}

nlohmann::json MethodToJson(const Recommendation& r, const RecommendOptions& options) {
  return {{"tiers", {{"tie_excess", kTieExcess},
                     {"bounds", std::vector<double>(std::begin(kTierBounds), std::end(kTierBounds))},
                     {"names", {"exact", "near-exact", "close", "approximate", "poor", "defect"}}}},
          {"demands", {{"independent", "per fault case: attainable, boundary and unattainable sets of "
                                       "demands_per_set independent draws (cold allocators are judged on them)"},
                       {"trajectories", "per fault case: 2 x demands_per_set smooth steps through waypoints cycling "
                                        "attainable, boundary and unattainable demands, healthy until the middle "
                                        "step, then faulted, without reset (warm-started allocators are judged "
                                        "on them)"}}},
          {"reference", {{"solver", "bounded-variable least squares (Stark-Parker), long double"},
                         {"kkt_tolerance", kLeastMissKktTolerance}, {"demands", r.reference_demands},
                         {"kkt_failures", r.reference_kkt_failures}, {"worst_kkt_violation", r.reference_worst_kkt},
                         {"us_per_demand", r.reference_us_per_demand}}},
          {"latency", {{"pinned", r.pinned_cpu >= 0}, {"cpu", r.pinned_cpu}, {"repeats", options.latency_repeats},
                       {"samples_per_pass", r.samples_per_pass},
                       {"trajectory_samples_per_pass", r.trajectory_samples_per_pass},
                       {"p50", "median of every sample of every pass"},
                       {"p99", "median over passes of each pass's p99 (ranks and excludes)"}}}};
}

}  // namespace

nlohmann::json RecommendationToJson(const Recommendation& r, const RecommendOptions& options) {
  nlohmann::json ranking = nlohmann::json::array();
  for (const AllocatorAssessment& a : r.ranking) {
    ranking.push_back({{"rank", a.rank}, {"allocator", a.allocator}, {"excluded", a.excluded},
                       {"exclusion", a.exclusion}, {"solves", a.solves},
                       {"attainable_solves", a.attainable_solves}, {"attainable_exact", a.attainable_exact},
                       {"unusable", a.unusable}, {"bound_violations", a.bound_violations},
                       {"healthy_excess_max", a.healthy_excess_max}, {"healthy_excess_mean", a.healthy_excess_mean},
                       {"fault_excess_max", a.fault_excess_max}, {"fault_excess_mean", a.fault_excess_mean},
                       {"healthy_tier", ExcessTierName(a.healthy_tier)}, {"fault_tier", ExcessTierName(a.fault_tier)},
                       {"defect_count", a.defect_count},
                       {"latency_p50_us", a.latency_p50_us}, {"latency_p99_us", a.latency_p99_us},
                       {"latency_pass_p99_us", a.latency_pass_p99_us},
                       {"trajectory", {{"excess_max", a.trajectory_excess_max},
                                       {"excess_mean", a.trajectory_excess_mean},
                                       {"tier", ExcessTierName(a.trajectory_tier)},
                                       {"latency_p50_us", a.trajectory_latency_p50_us},
                                       {"latency_p99_us", a.trajectory_latency_p99_us},
                                       {"latency_pass_p99_us", a.trajectory_latency_pass_p99_us}}},
                       {"warm_start", a.warm_start},
                       {"judged_on", a.warm_start ? "trajectories" : "independent demands"},
                       {"ranking_fault_tier", ExcessTierName(a.ranking_fault_tier)},
                       {"ranking_latency_p99_us", a.ranking_latency_p99_us},
                       {"reasons", a.reasons}});
  }
  nlohmann::json out = {{"provenance", Provenance()},
                        {"options", {{"demands_per_set", options.demands_per_set}, {"seed", options.seed},
                                     {"latency_budget_us", options.latency_budget_us},
                                     {"latency_repeats", options.latency_repeats},
                                     {"fault_model", std::string(ToString(options.fault_model))}}},
                        {"vehicle", r.vehicle},
                        {"fault_cases", r.fault_cases},
                        {"ranking", ranking},
                        {"defects", DefectsToJson(r)},
                        {"defect_total", r.defect_total}};
  out["method"] = MethodToJson(r, options);
  return out;
}

std::string RecommendationTable(const Recommendation& r, const RecommendOptions& options) {
  std::ostringstream out;
  out << "vehicle " << r.vehicle << ", " << r.fault_cases.size() << " fault case(s), latency budget "
      << options.latency_budget_us << " µs (p99)\n";
  char line[320];
  std::snprintf(line, sizeof line, "%4s %-31s %-11s %-11s %-11s %9s %9s %9s %9s %9s %7s\n", "rank", "allocator",
                "healthy", "faults", "trajectory", "h_excess", "f_excess", "t_excess", "p99_us", "t_p99_us",
                "defects");
  out << line;
  auto excess = [](double e) {
    char text[32];
    std::snprintf(text, sizeof text, e <= kTieExcess ? "%9.0f" : "%9.1e", e <= kTieExcess ? 0.0 : e);
    return std::string(text);
  };
  for (const AllocatorAssessment& a : r.ranking) {
    std::snprintf(line, sizeof line, "%4d %-31s %-11s %-11s %-11s %s %s %s %9.2f %9.2f %7d\n", a.rank,
                  (a.allocator + (a.warm_start ? " *" : "")).c_str(), ExcessTierName(a.healthy_tier),
                  ExcessTierName(a.fault_tier), ExcessTierName(a.trajectory_tier),
                  excess(a.healthy_excess_max).c_str(), excess(a.fault_excess_max).c_str(),
                  excess(a.trajectory_excess_max).c_str(), a.latency_p99_us, a.trajectory_latency_p99_us,
                  a.defect_count);
    out << line;
  }
  out << "\nreasons:\n";
  for (const AllocatorAssessment& a : r.ranking) {
    out << "  " << a.rank << ". " << a.allocator << (a.excluded ? "  EXCLUDED: " + a.exclusion : "") << '\n';
    for (const std::string& reason : a.reasons) out << "       - " << reason << '\n';
  }
  if (r.defect_total > 0) {
    out << "\nDEFECTS (" << r.defect_total << "; numbers the ranking cannot take as fact):\n";
    for (const ExcessDefect& d : r.defects) {
      std::snprintf(line, sizeof line, "  %-16s %-31s %s / %s #%d: %g\n", d.kind.c_str(), d.allocator.c_str(),
                    d.fault_case.c_str(), d.demand_kind.c_str(), d.demand, d.excess);
      out << line;
    }
  }
  std::snprintf(line, sizeof line,
                "reference: least miss by bounded-variable least squares in long double, %.1f µs per demand, "
                "%d/%d KKT checks failed\n",
                r.reference_us_per_demand, r.reference_kkt_failures, r.reference_demands);
  out << "\nexcess: miss ‖W_v(Bu−τ)‖ beyond the least attainable, ÷ ‖W_v(|τ|+r)‖ (r: each axis' reach). Tiers of the\n"
         "worst excess: exact ≤ 1e-9 (ties with 0, printed 0), near-exact ≤ 1e-6, close ≤ 1e-3, approximate ≤ 0.1,\n"
         "poor ≤ 1, defect beyond. Ranked by: within budget and bounds, healthy tier, fault tier, then p99.\n"
         "trajectory: smooth demands through each fault case, switched on mid-way, no reset. * warm start: judged\n"
         "on the trajectories (fault tier the worse of both, t_p99_us ranks and excludes); the others on p99_us.\n"
      << line;
  std::snprintf(line, sizeof line,
                "latency: allocate() wall time, %s, %d pass(es) of %d samples; p99 = median of the passes' p99.\n",
                r.pinned_cpu >= 0 ? ("pinned to CPU " + std::to_string(r.pinned_cpu)).c_str() : "UNPINNED",
                options.latency_repeats, r.samples_per_pass);
  out << line;
  return out.str();
}

}  // namespace ftalloc::reference
