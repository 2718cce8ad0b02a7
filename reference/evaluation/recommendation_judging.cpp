#include <algorithm>
#include <cmath>

#include "ftalloc/reference/solve_metrics.h"
#include "recommendation_parts.h"

namespace ftalloc::reference::detail {

void AddDefect(ExcessDefect defect, Recommendation* out) {
  if (static_cast<int>(out->defects.size()) < kMaxListedDefects) out->defects.push_back(std::move(defect));
  ++out->defect_total;
}

double LeastError(const Problem& problem, const EffectiveProblem& faulted, const ExcessDefect& where,
                  LeastMissSolver& solver, const RegisteredAllocator& sls, Recommendation* out) {
  const LeastMiss least = solver.Solve(faulted);
  ++out->reference_demands;
  out->reference_worst_kkt = std::max(out->reference_worst_kkt, least.kkt_violation);
  if (least.kkt_holds) return least.miss;
  ++out->reference_kkt_failures;
  ExcessDefect defect = where;
  defect.kind = "reference-kkt";
  defect.allocator = "least-miss reference";
  defect.excess = least.kkt_violation;
  AddDefect(std::move(defect), out);
  Solution solution;
  sls.create()->allocate(problem, &solution);
  return solution.IsUsable() ? std::min(least.miss, AllocationError(problem, solution.tau_achieved)) : least.miss;
}

double JudgedExcess(const Problem& problem, const EffectiveProblem& faulted, const Solution& solution,
                    double least, ExcessDefect where, Tally* tally, Recommendation* out) {
  const double excess = RelativeExcess(problem, faulted, solution.tau_achieved, least);
  const double below = (least - AllocationError(problem, solution.tau_achieved)) / MissScale(faulted);
  const char* kind = !std::isfinite(excess) ? "non-finite" : excess > 1.0 ? "above-1"
                     : below > kTieExcess   ? "below-reference" : nullptr;
  if (kind != nullptr) {
    where.kind = kind;
    where.allocator = tally->assessment.allocator;
    where.excess = kind[0] == 'b' ? -below : excess;
    AddDefect(std::move(where), out);
    ++tally->assessment.defect_count;
  }
  return std::isfinite(excess) ? excess : 1.0;
}

}  // namespace ftalloc::reference::detail
