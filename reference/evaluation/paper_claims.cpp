#include "ftalloc/reference/paper_claims.h"

#include <cstdio>
#include <functional>
#include <optional>
#include <sstream>

namespace ftalloc::reference {
namespace {

using Outcomes = std::map<std::string, std::vector<RunOutcome>>;

const SimulationMetrics* Find(const Outcomes& all, const std::string& scenario, const std::string& run) {
  const auto it = all.find(scenario);
  if (it == all.end()) return nullptr;
  for (const RunOutcome& o : it->second) {
    if (o.run.name == run) return &o.metrics;
  }
  return nullptr;
}

std::string Format(const char* format, double a, double b) {
  char text[256];
  std::snprintf(text, sizeof text, format, a, b);
  return text;
}

struct Claim {
  std::string claim;     // the paper's words (paraphrased)
  std::string scenario;
  std::string measure;   // what we compare
  std::string first, second;  // the two runs compared
  // From the two runs' metrics: the numbers as text and whether they support the claim.
  std::function<std::pair<std::string, bool>(const SimulationMetrics&, const SimulationMetrics&)> judge;
  // A claim about the fault's consequences needs runs that tracked while healthy.
  bool judged_after_fault = true;
};

std::string Recovery(const SimulationMetrics& m) {
  if (!m.recovery_time) return "not recovered";
  char text[64];
  std::snprintf(text, sizeof text, "%.1f s", *m.recovery_time);
  return text;
}

}  // namespace

std::optional<std::string> HealthyPhaseFailure(const SimulationMetrics& m) {
  const TrackingError& e = m.before_fault;
  if (e.samples == 0) return std::nullopt;
  char text[96];
  if (e.depth > kHealthyDepthLimit) return std::snprintf(text, sizeof text, "depth RMS %.3g m", e.depth), text;
  if (e.surge > kHealthySurgeLimit) return std::snprintf(text, sizeof text, "surge RMS %.3g m/s", e.surge), text;
  if (e.yaw > kHealthyYawLimit) return std::snprintf(text, sizeof text, "yaw RMS %.3g rad", e.yaw), text;
  return std::nullopt;
}

namespace {

// One claim's row: the judge's numbers and verdict, "inconclusive" when a run failed while healthy.
ClaimVerdict Judge(const Claim& c, const Outcomes& all) {
  const SimulationMetrics* a = Find(all, c.scenario, c.first);
  const SimulationMetrics* b = Find(all, c.scenario, c.second);
  ClaimVerdict v{c.claim, c.scenario, c.measure, c.first == c.second ? c.first : c.first + " vs " + c.second,
                 "—", "not run"};
  if (a == nullptr || b == nullptr) return v;
  const auto [numbers, holds] = c.judge(*a, *b);
  v.measured = numbers;
  v.verdict = holds ? "agrees" : "disagrees";
  for (const auto& [run, m] : {std::pair{c.first, a}, std::pair{c.second, b}}) {
    const std::optional<std::string> failure = c.judged_after_fault ? HealthyPhaseFailure(*m) : std::nullopt;
    if (!failure || v.verdict == "inconclusive") continue;
    v.measured += "; " + run + " failed before the fault (" + *failure + ")";
    v.verdict = "inconclusive";
  }
  return v;
}

}  // namespace

std::vector<ClaimVerdict> EvaluatePaperClaims(const Outcomes& all) {
  std::vector<Claim> claims;
  for (const char* suffix : {"", "-range-normalised"}) {
    claims.push_back({"(baseline) Before any fault the allocators start level: each meets the demand", "nominal",
                      "RMS allocation error, whole run: pi-constrained vs pi-qp", std::string("pi-constrained") + suffix,
                      std::string("pi-qp") + suffix, [](const SimulationMetrics& a, const SimulationMetrics& b) {
                        return std::pair{Format("%.4g vs %.4g", a.allocation_error_rms, b.allocation_error_rms),
                                         a.allocation_error_rms <= 1.5 * b.allocation_error_rms + 1e-3};
                      }, /*judged_after_fault=*/false});
  }
  for (const char* scenario : {"thruster_abrupt", "thruster_slow", "rudder_abrupt", "rudder_slow"}) {
    claims.push_back({"Without fault tolerance the actuator fault degrades the allocation and the tracking",
                      scenario, "RMS ‖B_true u − τ_d‖ after t_f: no-ft vs pi-qp", "no-ft", "pi-qp",
                      [](const SimulationMetrics& a, const SimulationMetrics& b) {
                        return std::pair{Format("%.4g vs %.4g", a.allocation_error_rms_after_fault,
                                                b.allocation_error_rms_after_fault),
                                         a.allocation_error_rms_after_fault > 2 * b.allocation_error_rms_after_fault};
                      }});
  }
  for (const char* suffix : {"", "-range-normalised"}) {
    for (const char* scenario : {"thruster_abrupt", "thruster_slow"}) {
      claims.push_back({"The pseudo-inverse under constraints (eq. 38) cannot compensate the lost thrust",
                        scenario, "RMS allocation error after t_f: pi-constrained vs pi-qp",
                        std::string("pi-constrained") + suffix, std::string("pi-qp") + suffix,
                        [](const SimulationMetrics& a, const SimulationMetrics& b) {
                          return std::pair{Format("%.4g vs %.4g", a.allocation_error_rms_after_fault,
                                                  b.allocation_error_rms_after_fault),
                                           a.allocation_error_rms_after_fault > 1.5 * b.allocation_error_rms_after_fault};
                        }});
      claims.push_back({"Pseudo-inverse + QP (eqs. 39–42) restores the demanded thrust after the fault", scenario,
                        "RMS surge-force error X after t_f (N) / surge tracking RMS after t_f (m/s)",
                        std::string("pi-qp") + suffix, std::string("pi-qp") + suffix,
                        [](const SimulationMetrics& a, const SimulationMetrics&) {
                          const double x = a.allocation_error_rms_per_axis_after_fault[0];
                          return std::pair{Format("%.3g N / %.3g m/s", x, a.after_fault.surge),
                                           x < 0.1 && a.after_fault.surge < 0.05};
                        }});
    }
  }
  for (const char* scenario : {"thruster_abrupt", "thruster_slow"}) {
    claims.push_back({"The fault-tolerant allocation recovers the tracking after the fault", scenario,
                      "recovery time into the bands (pi-qp / pi-qp-smc)", "pi-qp", "pi-qp-smc",
                      [](const SimulationMetrics& a, const SimulationMetrics& b) {
                        // The paper's method is the T-S controller with pi-qp; SMC shown beside it.
                        return std::pair{Recovery(a) + " / " + Recovery(b), a.recovery_time.has_value()};
                      }});
  }
  for (const char* scenario : {"robustness_plus20", "robustness_minus20"}) {
    claims.push_back({"SMC adds robustness to model uncertainty (±20 % hydrodynamics, current)", scenario,
                      "tracking RMS after t_f, surge (m/s) · depth (m) · yaw (rad): pi-qp-smc vs pi-qp",
                      "pi-qp-smc", "pi-qp",
                      [](const SimulationMetrics& a, const SimulationMetrics& b) {
                        const int better = (a.after_fault.surge < b.after_fault.surge) +
                                           (a.after_fault.depth < b.after_fault.depth) +
                                           (a.after_fault.yaw < b.after_fault.yaw);
                        char text[160];
                        std::snprintf(text, sizeof text, "%.3g · %.3g · %.3g vs %.3g · %.3g · %.3g", a.after_fault.surge,
                                      a.after_fault.depth, a.after_fault.yaw, b.after_fault.surge, b.after_fault.depth,
                                      b.after_fault.yaw);
                        return std::pair{std::string(text), better >= 2};
                      }});
  }
  std::vector<ClaimVerdict> verdicts;
  for (const Claim& c : claims) verdicts.push_back(Judge(c, all));
  return verdicts;
}

std::string PaperClaimsTable(const Outcomes& all) {
  std::ostringstream out;
  out << "| claim of the paper | scenario | measure | measured | verdict |\n|---|---|---|---|---|\n";
  for (const ClaimVerdict& v : EvaluatePaperClaims(all)) {
    out << "| " << v.claim << " | " << v.scenario << " | " << v.measure << " (" << v.runs << ") | " << v.measured
        << " | " << (v.verdict == "disagrees" ? "**disagrees**" : v.verdict) << " |\n";
  }
  return out.str();
}

nlohmann::json PaperClaimsToJson(const std::vector<ClaimVerdict>& verdicts) {
  nlohmann::json out = nlohmann::json::array();
  for (const ClaimVerdict& v : verdicts) {
    out.push_back({{"claim", v.claim}, {"scenario", v.scenario}, {"measure", v.measure}, {"runs", v.runs},
                   {"measured", v.measured}, {"verdict", v.verdict}});
  }
  return out;
}

}  // namespace ftalloc::reference
