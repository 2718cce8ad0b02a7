// The seed paper's claims (Section 5) against what our simulation measures: a generated
// Markdown table, one row per claim, with the numbers behind the verdict. A claim whose
// scenario or runs were not simulated says "not run"; one our numbers contradict says so.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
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
  std::string verdict;   // "agrees", "disagrees" or "not run"
};
std::vector<ClaimVerdict> EvaluatePaperClaims(const std::map<std::string, std::vector<RunOutcome>>& outcomes);
// [{"claim", "scenario", "measure", "runs", "measured", "verdict"}], in the table's order.
nlohmann::json PaperClaimsToJson(const std::vector<ClaimVerdict>& verdicts);

}  // namespace ftalloc::reference
