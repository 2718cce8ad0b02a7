// The one interface every allocator implements.
#pragma once

#include <string_view>
#include <vector>

#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/problem.h"
#include "ftalloc/status.h"

namespace ftalloc {

// What an allocator solves exactly (docs/faults.md, "Weights"). One effort weight for every
// class: W = W_u²·diag(w), W_u = diag(actuator_weight), w_i = exp(1/f_i − 1) the fault priority
// (eq. 32; 1 when healthy). The property suites check optimality only where it holds.
enum class ProblemClass {
  kMinNorm,    // min (u−u_p)ᵀW(u−u_p) s.t. Bu = τ, u̲ ≤ u ≤ ū
  kWls,        // min (u−u_p)ᵀW(u−u_p) + γ‖W_v(Bu−τ)‖² s.t. u̲ ≤ u ≤ ū
  kSls,        // min ‖W_v(Bu−τ)‖ over the box, then min (u−u_p)ᵀW(u−u_p) among the minimisers
  kHeuristic,  // no optimality claim: feasibility and documented behaviour only
};
std::string_view ToString(ProblemClass problem_class) noexcept;  // "min-norm", "wls", ...

struct AllocatorTraits {
  ProblemClass solves = ProblemClass::kHeuristic;
  bool warm_start = false;       // keeps state between calls (reset() forgets it)
  bool allocation_free = false;  // no heap allocation after the first call with given sizes
  // Status kExact means w_v,i·|(Bu − τ)_i| ≤ demand_tolerance · axis_force_scale_i · max w_v
  // on every axis i (EffectiveProblem::axis_force_scale). WLS, with a finite γ, cannot do
  // better than about 1/γ.
  double demand_tolerance = 1e-9;
  // Machine epsilon of the scalar type the allocator computes in (float for the "-f32"
  // variants): tests scale their rounding tolerances by it.
  double epsilon = 2.220446049250313e-16;  // std::numeric_limits<double>::epsilon()
  // How the allocator's rounding grows with the condition number κ of B W^-1/2: about
  // ε·κ^condition_power relative. 2 where some stage solves normal equations — B W⁻¹ Bᵀ (the
  // eigen- and Cholesky-based pseudo-inverses) or the active sets' Schur complement
  // Γ⁻¹ + B_F D⁻¹ B_Fᵀ — which square κ; 1 for the orthogonal factorizations alone (SVD, COD,
  // precomputed). Tests compare answers only where that bound is within their tolerance.
  int condition_power = 2;
};

class Allocator {
 public:
  virtual ~Allocator() = default;

  virtual std::string_view name() const noexcept = 0;
  virtual std::string_view summary() const noexcept = 0;  // one line for `ftalloc list`
  virtual AllocatorTraits traits() const noexcept = 0;

  // Validates `problem`, applies its faults, runs the allocator and fills `solution`:
  // u within bounds, τ_achieved, status, iterations, message. Never throws. A rejected
  // problem returns kInvalidInput, leaves solution->u and any warm-start state as they were.
  // A call whose problem equals the last one but for τ (and u(k−1)) validates only those; any
  // other field is compared with the last call's to find out (the per-cycle calls below do not).
  Status allocate(const Problem& problem, Solution* solution) noexcept;

  // The per-cycle interface, as autopilots call an allocator: the vehicle once (B, bounds,
  // weights, γ, health, rate limits; its τ may be empty), then one demand per cycle, with
  // changes of B or health announced by the caller. Each validates only what it is given
  // (naming the field in solution's message, status kInvalidInput) and keeps the vehicle and
  // any warm-start state as they were when it rejects it. Never throws; no heap allocation
  // after the first call of each with given sizes. The answers equal allocate(Problem)'s, bit
  // for bit, for the same sequence of problems. The setters return whether they accepted.
  bool set_vehicle(const Problem& vehicle, Solution* solution) noexcept;
  bool set_effectiveness(const Eigen::MatrixXd& B, Solution* solution) noexcept;            // m×n
  bool set_health(const std::vector<ActuatorHealth>& health, Solution* solution) noexcept;  // n
  // One cycle: τ (m); with rate limits also u(k−1) (n, Problem::previous_command).
  Status allocate(const Eigen::VectorXd& tau, Solution* solution) noexcept;
  Status allocate(const Eigen::VectorXd& tau, const Eigen::VectorXd& previous_command, Solution* solution) noexcept;

  // Forgets warm-start state.
  virtual void reset() noexcept {}

 protected:
  // Writes solution->u (size n, already sized) for the faulted problem: within
  // [problem.lower, problem.upper]; entries of removed actuators are overwritten afterwards.
  // May set iterations, rank and the message. Returns the status. It may throw std::bad_alloc
  // only while sizing its workspace on a first call; allocate() turns that into
  // kNumericalFailure.
  virtual Status DoAllocate(const EffectiveProblem& problem, Solution* solution) = 0;

 private:
  // Runs DoAllocate on the built problem and completes `solution` (removed actuators' commands,
  // the non-finite fallback, τ_achieved).
  Status Solve(Solution* solution) noexcept;
  // The per-cycle demand's checks: a vehicle, sizes, rate limits given iff the vehicle has them,
  // finite. Sets the message and status kInvalidInput when it refuses.
  bool AcceptsDemand(const Eigen::VectorXd& tau, const Eigen::VectorXd* previous_command,
                     Solution* solution) const noexcept;
  // One accepted demand: update the built problem's demand side and solve.
  Status Cycle(const Eigen::VectorXd& tau, const Eigen::VectorXd& previous_command, Solution* solution) noexcept;

  // The problem as built: the per-cycle interface's vehicle lives in its stored inputs.
  EffectiveProblemBuilder builder_;
  // Whether builder_ holds a vehicle the per-cycle calls may change and solve: false until
  // set_vehicle and after allocate(Problem) builds another problem.
  bool has_vehicle_ = false;
};

}  // namespace ftalloc
