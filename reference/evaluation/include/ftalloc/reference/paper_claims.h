// The seed paper's claims (Section 5) against what our simulation measures: a generated
// Markdown table, one row per claim, with the numbers behind the verdict. A claim whose
// scenario or runs were not simulated says "not run"; one our numbers contradict says so; one
// about the fault whose runs failed before it says "inconclusive".
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ftalloc/reference/scenario_runner.h"

namespace ftalloc::reference {

// `outcomes` by scenario name (the shipped scenarios: thruster_abrupt, thruster_slow,
// rudder_abrupt, robustness_plus20, robustness_minus20, with runs named as in data/scenarios).
std::string PaperClaimsTable(const std::map<std::string, std::vector<RunOutcome>>& outcomes);

// One row of that table.
struct ClaimVerdict {
  std::string claim, scenario, measure;
  std::string runs;      // "a vs b", or one run
  std::string measured;  // the numbers behind the verdict, as text ("—" when not run)
  // "agrees", "disagrees", "not run", or "inconclusive": a claim about the fault's effect whose
  // runs already failed while healthy (HealthyPhaseFailure), so the fault cannot be blamed.
  std::string verdict;
};

// Before-fault tracking RMS beyond which a run has failed while healthy: five times the
// recovery bands of the shipped scenarios (0.05 m/s, 0.2 m, 0.035 rad).
inline constexpr double kHealthySurgeLimit = 0.25;  // m/s
inline constexpr double kHealthyDepthLimit = 1.0;   // m
inline constexpr double kHealthyYawLimit = 0.175;   // rad
// Which limit the run's before-fault tracking passes, as text ("depth RMS 43.7 m"); nullopt if none.
std::optional<std::string> HealthyPhaseFailure(const SimulationMetrics& metrics);

std::vector<ClaimVerdict> EvaluatePaperClaims(const std::map<std::string, std::vector<RunOutcome>>& outcomes);
// [{"claim", "scenario", "measure", "runs", "measured", "verdict"}], in the table's order.
nlohmann::json PaperClaimsToJson(const std::vector<ClaimVerdict>& verdicts);

}  // namespace ftalloc::reference
