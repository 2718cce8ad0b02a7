// B u = τ whenever τ is attainable: MIN-NORM, SLS and the paper's two-stage method, whose
// correction problem (eqs. 39–42) is feasible exactly then.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "counterexample.h"
#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/all_allocators.h"
#include "generators.h"
#include "random_problems.h"
#include "small_problems.h"
#include "under_test.h"

namespace ftalloc::proptest {
namespace {

void PaperTwoStageMeetsTheDemand(bool families) {
  if (!IsUnderTest("pseudo-inverse-qp")) return;
  oracle::OracleProblem p = GenerateSmallProblem(families);
  SetDemand(p, true);  // attainable ⇔ the correction problem of eqs. 39–42 is feasible
  Keep(ToProblem(p));
  auto allocator = reference::AllAllocators().Create("pseudo-inverse-qp");
  Solution s;
  RC_ASSERT(allocator->allocate(ToProblem(p), &s) == Status::kExact);
  // The allocators' force scale: ‖τ‖∞ + Σ_j ‖b_j‖∞ max(|u̲_j|, |ū_j|), what the box can reach.
  double scale = p.tau.lpNorm<Eigen::Infinity>();
  for (int j = 0; j < s.u.size(); ++j) {
    scale += p.B.col(j).lpNorm<Eigen::Infinity>() * std::max(std::abs(p.lower[j]), std::abs(p.upper[j]));
  }
  RC_ASSERT((p.B * s.u - p.tau).lpNorm<Eigen::Infinity>() <= 1e-9 * scale);  // B(T + M) = τ
  for (int j = 0; j < s.u.size(); ++j) RC_ASSERT(s.u[j] >= p.lower[j] && s.u[j] <= p.upper[j]);
  RC_CLASSIFY(s.iterations > 0, "correction needed");
}
FTALLOC_PROPERTY(ExactAllocators, PaperTwoStageMeetsEveryAttainableDemand) { PaperTwoStageMeetsTheDemand(false); }
// Rank-deficient and ill-conditioned B (cond up to 1e8).
FTALLOC_PROPERTY(ExactAllocators, PaperTwoStageMeetsEveryAttainableDemandOnRankDeficientAndIllConditionedB) { PaperTwoStageMeetsTheDemand(true); }

// On every generated family, faults included: MIN-NORM (cold and warm), SLS and the paper's
// two-stage method meet an attainable demand — inside the box or on the boundary of the
// attainable set — exactly (the two-stage method's correction problem, eqs. 39–42, is
// feasible exactly when τ is attainable). Exact means ‖W_v(B_model u − τ)‖∞ within the
// allocator's declared tolerance of the force scale.
void MeetEveryAttainableDemand(const AllocatorList& allocators) {
  GeneratedProblem g = GenerateProblem();
  RC_PRE(g.demand != DemandKind::kUnattainable && !AllFailed(g.problem));
  const Problem& p = g.problem;
  Keep(p);
  RC_LOG() << g.origin << ", " << ToString(g.demand) << " demand\n";
  RC_TAG(ToString(g.family), ToString(g.demand));
  EffectiveProblemBuilder builder;
  builder.Build(p);
  const Eigen::VectorXd weight = p.demand_weight.size() == 0 ? Eigen::VectorXd::Ones(p.axes()) : p.demand_weight;
  for (const RegisteredAllocator& allocator : allocators) {
    const RegisteredAllocator* entry = &allocator;
    const std::string& name = entry->name;
    Solution s;
    const Status status = entry->create()->allocate(p, &s);
    const double miss = weight.cwiseProduct(test::ModelB(p) * s.u - p.tau).lpNorm<Eigen::Infinity>();
    RC_LOG() << name << ": " << ToString(status) << ", miss " << miss << ", force scale "
             << builder.effective().force_scale << ", " << s.message() << "\n";
    RC_ASSERT(status == Status::kExact);
    RC_ASSERT(miss <= entry->traits.demand_tolerance * builder.effective().force_scale * weight.maxCoeff());
  }
}
FTALLOC_PROPERTY(ExactAllocators, PaperTwoStageMeetsEveryAttainableDemandOnEveryFamily) {
  if (IsUnderTest("pseudo-inverse-qp")) MeetEveryAttainableDemand({*reference::AllAllocators().Find("pseudo-inverse-qp")});
}
// Every double allocator under test that claims MIN-NORM or SLS. Where stage 2 still cycles,
// the penalty stage answers and meets the demand too
// (data/regressions/sls_stage_two_cycles_beside_tiny_inverse_weights.json, open_exactness_defect).
FTALLOC_PROPERTY(ExactAllocators, MinNormAndSlsMeetEveryAttainableDemandOnEveryFamily) {
  MeetEveryAttainableDemand(ClaimingAllocators({ProblemClass::kMinNorm, ProblemClass::kSls}, Precision::kDouble));
}

}  // namespace
}  // namespace ftalloc::proptest
