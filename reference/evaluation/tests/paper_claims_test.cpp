// The claims table reports what the metrics say, including disagreement and absence.
#include <gtest/gtest.h>

#include <algorithm>

#include "ftalloc/reference/paper_claims.h"

namespace ftalloc::reference {
namespace {

RunOutcome Outcome(const std::string& name, double error_after) {
  RunOutcome o;
  o.run.name = name;
  o.metrics.allocation_error_rms_after_fault = error_after;
  return o;
}

TEST(PaperClaims, VerdictFollowsTheNumbersAndMissingRunsSayNotRun) {
  std::map<std::string, std::vector<RunOutcome>> outcomes;
  outcomes["thruster_abrupt"] = {Outcome("no-ft", 5.0), Outcome("pi-qp", 0.3), Outcome("pi-constrained", 0.3)};
  const std::string table = PaperClaimsTable(outcomes);
  // no-ft 5.0 vs pi-qp 0.3: agrees; pi-constrained 0.3 vs pi-qp 0.3: disagrees.
  EXPECT_NE(table.find("| thruster_abrupt | RMS ‖B_true u − τ_d‖ after t_f: no-ft vs pi-qp (no-ft vs pi-qp) | 5 vs 0.3 | agrees |"),
            std::string::npos) << table;
  EXPECT_NE(table.find("(pi-constrained vs pi-qp) | 0.3 vs 0.3 | **disagrees** |"), std::string::npos) << table;
  EXPECT_NE(table.find("| robustness_plus20 |"), std::string::npos);
  EXPECT_NE(table.find("not run"), std::string::npos);
}

TEST(PaperClaims, JsonHasTheTablesRowsAndVerdicts) {
  std::map<std::string, std::vector<RunOutcome>> outcomes;
  outcomes["thruster_abrupt"] = {Outcome("no-ft", 5.0), Outcome("pi-qp", 0.3)};
  const std::vector<ClaimVerdict> verdicts = EvaluatePaperClaims(outcomes);
  const nlohmann::json json = PaperClaimsToJson(verdicts);
  ASSERT_EQ(json.size(), verdicts.size());
  int agrees = 0, not_run = 0;
  for (const auto& row : json) {
    agrees += row["verdict"] == "agrees";
    not_run += row["verdict"] == "not run";
    if (row["verdict"] == "not run") EXPECT_EQ(row["measured"], "—");
  }
  EXPECT_GE(agrees, 1);
  EXPECT_EQ(agrees + not_run + 0, static_cast<int>(json.size()) -
                                       static_cast<int>(std::count_if(json.begin(), json.end(), [](const auto& r) {
                                         return r["verdict"] == "disagrees";
                                       })));
  EXPECT_EQ(json[0]["scenario"], "nominal");
  EXPECT_EQ(json[0]["verdict"], "not run");
}

}  // namespace
}  // namespace ftalloc::reference
