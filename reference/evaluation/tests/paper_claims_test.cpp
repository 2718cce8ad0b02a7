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

TEST(PaperClaims, AFaultClaimOnARunThatFailedWhileHealthyIsInconclusive) {
  RunOutcome lost = Outcome("pi-constrained", 84.7);  // as W_u = I's clipped pseudo-inverse does
  lost.metrics.before_fault = {0.0753, 43.7, 0.004, 2600};
  RunOutcome tracking = Outcome("pi-qp", 0.35);
  tracking.metrics.before_fault = {0.0249, 0.0084, 0.002, 2600};
  std::map<std::string, std::vector<RunOutcome>> outcomes;
  outcomes["thruster_abrupt"] = {lost, tracking};
  RunOutcome nominal_lost = lost;
  nominal_lost.metrics.allocation_error_rms = 82.6;
  RunOutcome nominal_tracking = tracking;
  nominal_tracking.metrics.allocation_error_rms = 0.0095;
  outcomes["nominal"] = {nominal_lost, nominal_tracking};
  int inconclusive = 0;
  for (const ClaimVerdict& v : EvaluatePaperClaims(outcomes)) {
    if (v.scenario == "thruster_abrupt" && v.runs == "pi-constrained vs pi-qp") {
      EXPECT_EQ(v.verdict, "inconclusive");  // 84.7 > 1.5 × 0.35 would have said "agrees"
      EXPECT_NE(v.measured.find("pi-constrained failed before the fault (depth RMS 43.7 m)"), std::string::npos)
          << v.measured;
      ++inconclusive;
    }
    // The baseline is about the healthy phase itself: its failure is the finding, not a caveat.
    if (v.scenario == "nominal" && v.runs == "pi-constrained vs pi-qp") EXPECT_EQ(v.verdict, "disagrees");
  }
  EXPECT_EQ(inconclusive, 1);
  EXPECT_FALSE(HealthyPhaseFailure(tracking.metrics).has_value());
  RunOutcome slow = tracking;
  slow.metrics.before_fault.surge = 1.01 * kHealthySurgeLimit;
  EXPECT_EQ(HealthyPhaseFailure(slow.metrics).value_or(""), "surge RMS 0.253 m/s");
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
