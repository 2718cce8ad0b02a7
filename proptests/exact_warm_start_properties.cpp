// Every warm allocator under test that claims WLS or MIN-NORM against the cold built-in of its
// class (under_test.h): along DESIGN.md's sinusoidal trajectory and along generated sequences of demands with B, bounds and faults fixed.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>
#include <utility>

#include "counterexample.h"
#include "ftalloc/reference/all_allocators.h"
#include "generators.h"
#include "random_problems.h"
#include "small_problems.h"
#include "under_test.h"

namespace ftalloc::proptest {
namespace {

// The double allocators under test that claim a warm start of WLS or MIN-NORM, each compared
// with the cold built-in solver of its class.
AllocatorList WarmClaimers() {
  return ClaimingAllocators({ProblemClass::kWls, ProblemClass::kMinNorm}, Precision::kDouble, /*warm_start=*/true);
}

// DESIGN.md's warm-start family: fixed B, u*_j(k) = 1.3 sin(0.01k + φ_j), τ(k) = B u*(k).
FTALLOC_PROPERTY(ExactAllocators, WarmStartEqualsColdStartAlongATrajectory) {
  oracle::OracleProblem p = GenerateSmallProblem(true);
  const int n = static_cast<int>(p.B.cols());
  Eigen::VectorXd phase(n);
  for (int j = 0; j < n; ++j) phase[j] = Number(0.0, 6.283);
  const double step = *rc::gen::element(0.01, 0.1);
  for (const RegisteredAllocator& entry : WarmClaimers()) {
    const std::string& warm_name = entry.name;
    auto warm = entry.create();
    auto cold = ColdReference(entry.traits.solves).create();
    Solution w, c;
    int warm_iterations = 0;
    const int steps = 60;
    for (int k = 0; k < steps; ++k) {
      Eigen::VectorXd u_star(n);
      for (int j = 0; j < n; ++j) u_star[j] = 1.3 * std::sin(step * k + phase[j]);
      p.tau = p.B * u_star;  // often outside the box: saturation comes and goes
      Problem problem = ToProblem(p);
      Keep(problem);
      const Status warm_status = warm->allocate(problem, &w);
      const Status cold_status = cold->allocate(problem, &c);
      RC_LOG() << warm_name << " step " << k << ": warm " << ToString(warm_status) << " (" << w.iterations
               << " it, " << w.message() << "), cold " << ToString(cold_status) << " (" << c.iterations << " it)\n";
      RC_ASSERT(warm_status == cold_status);
      const double width = (p.upper - p.lower).maxCoeff();
      RC_ASSERT((w.u - c.u).lpNorm<Eigen::Infinity>() <= 1e-7 * LoosenessOverDouble(entry.traits) * width);
      if (k > 0) warm_iterations += w.iterations;
    }
    // Re-solving the last problem from its own solution changes nothing: no working-set change,
    // for the built-in active sets, whose iterations count those (a plugin's count its own work).
    warm->allocate(ToProblem(p), &w);
    RC_LOG() << warm_name << " re-solved: " << w.iterations << " it, " << w.message() << "\n";
    if (Registry::Global().Find(warm_name) != nullptr) RC_ASSERT(w.iterations == 0);
    RC_CLASSIFY(warm_iterations <= steps, std::string(warm_name) + ": ≤ 1 iteration per cycle on average");
  }
}

// Warm = cold along a sequence of generated demands (attainable, boundary, unattainable, in
// random order) with B, bounds and faults fixed: the same status and, since the solutions are
// compared where they are unique, the same objective — WLS's (strictly convex), and for
// MIN-NORM the demand miss ‖W_v(Bu − τ)‖ and the effort ½Σ W_j (u_j − u_p,j)² with
// W_j = w_u,j² exp(1/f_j − 1) — to 1e-9 of their scale. (Commands themselves are compared on
// the well-conditioned trajectory above; here ill-conditioning can make them differ.)
FTALLOC_PROPERTY(ExactAllocators, WarmStartEqualsColdStartOnGeneratedSequences) {
  GeneratedProblem g = GenerateProblem();
  RC_PRE(!AllFailed(g.problem));
  Problem p = g.problem;
  RC_LOG() << g.origin << "\n";
  const int steps = Pick(2, 9);
  for (const RegisteredAllocator& entry : WarmClaimers()) {
    const std::string& warm_name = entry.name;
    auto warm = entry.create();
    auto cold = ColdReference(entry.traits.solves).create();
    const bool wls = entry.traits.solves == ProblemClass::kWls;
    const double loose = LoosenessOverDouble(entry.traits);
    for (int k = 0; k < steps; ++k) {
      const DemandKind kind = *rc::gen::element(DemandKind::kAttainable, DemandKind::kBoundary, DemandKind::kUnattainable);
      GenerateDemand(p, kind);
      Keep(p);
      Solution w, c;
      const Status warm_status = warm->allocate(p, &w);
      const Status cold_status = cold->allocate(p, &c);
      RC_LOG() << warm_name << " step " << k << " (" << ToString(kind) << "): warm " << ToString(warm_status) << " ("
               << w.message() << "), cold " << ToString(cold_status) << " (" << c.message() << ")\n";
      RC_ASSERT(warm_status == cold_status);
      const Eigen::MatrixXd model = test::ModelB(p);
      const Eigen::VectorXd weight_v = p.demand_weight.size() == 0 ? Eigen::VectorXd::Ones(p.axes()) : p.demand_weight;
      auto miss = [&](const Eigen::VectorXd& u) { return weight_v.cwiseProduct(model * u - p.tau).squaredNorm(); };
      auto effort = [&](const Eigen::VectorXd& u, bool squared) {
        long double sum = 0.0L;
        for (int j = 0; j < p.actuators(); ++j) {
          if (!Mobile(p, j)) continue;
          const long double user = p.actuator_weight.size() == 0 ? 1.0L : p.actuator_weight[j];
          const long double w = user * user * std::exp(1.0L / test::HealthOf(p, j).effectiveness - 1.0L);
          const long double offset = u[j] - (p.preferred.size() == 0 ? 0.0 : p.preferred[j]);
          sum += (squared ? w : 0.5L * w) * offset * offset;
        }
        return static_cast<double>(sum);
      };
      // Scales: the largest miss (‖W_v‖ times the force the box can reach plus ‖τ‖, squared)
      // and the largest effort (every mobile actuator at its farthest bound).
      Eigen::VectorXd lower, upper;
      test::AdjustedBounds(p, &lower, &upper);
      double reach = p.tau.lpNorm<Eigen::Infinity>();
      Eigen::VectorXd far(p.actuators());
      for (int j = 0; j < p.actuators(); ++j) {
        reach += model.col(j).lpNorm<Eigen::Infinity>() * std::max(std::abs(lower[j]), std::abs(upper[j]));
        const double pref = p.preferred.size() == 0 ? 0.0 : p.preferred[j];
        far[j] = std::abs(lower[j] - pref) > std::abs(upper[j] - pref) ? lower[j] : upper[j];
      }
      const double miss_scale = weight_v.squaredNorm() * reach * reach * p.axes() + 1e-300;
      if (wls) {
        const double scale = effort(far, true) + p.gamma * miss_scale;
        RC_ASSERT(std::abs(effort(w.u, true) + p.gamma * miss(w.u) - effort(c.u, true) - p.gamma * miss(c.u)) <=
                  1e-9 * loose * scale);
      } else {
        RC_ASSERT(std::abs(miss(w.u) - miss(c.u)) <= 1e-9 * loose * miss_scale);
        if (warm_status == Status::kExact) {
          // Each exact answer meets τ to rounding, not to the same bits: their τ_achieved differ
          // by Δτ = B(w − c), which moves the least effort by λᵀΔτ (∂effort*/∂τ = λ, the reported
          // multiplier) — above the fixed 1e-9 of the scale at cond 1e7–1e8.
          const Eigen::VectorXd apart = (model * (w.u - c.u)).cwiseAbs();
          double demand_floor = 0.0;
          for (const Solution* s : {&w, &c}) {
            if (s->demand_multiplier.size() == p.axes()) {
              demand_floor = std::max(demand_floor, s->demand_multiplier.cwiseAbs().dot(apart));
            }
          }
          RC_LOG() << "effort " << effort(w.u, false) << " / " << effort(c.u, false) << ", λᵀΔτ floor " << demand_floor
                   << "\n";
          RC_ASSERT(std::abs(effort(w.u, false) - effort(c.u, false)) <=
                    loose * (1e-9 * (effort(far, false) + 1e-300) + demand_floor));
        }
      }
    }
  }
}

}  // namespace
}  // namespace ftalloc::proptest
