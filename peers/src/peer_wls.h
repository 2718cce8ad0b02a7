// What every peer adapter shares: ftalloc's WLS problem, after validation and the fault model
// (Allocator::allocate), as the box-constrained QP the peers take, and the answer back.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "ftalloc/allocator.h"
#include "ftalloc/peers.h"
#include "wls_weights.h"

namespace ftalloc::peers {

// min ½yᵀHy + fᵀy s.t. lower ≤ y ≤ upper over the movable actuators F, which is
// ½(u−u_p)ᵀW(u−u_p) + ½γ‖W_v(Bu−τ)‖² with the other actuators held, in the Jacobi-scaled
// variable y = S u_F, S = diag(√K_jj), K = W_F + γB_FᵀW_v²B_F (so H = S⁻¹KS⁻¹ has a unit
// diagonal and the peers' absolute tolerances see entries of order 1):
//   H = S⁻¹KS⁻¹,  f = −S⁻¹(W_F u_p,F + γB_FᵀW_v²(τ − B_R u_R)),  bounds S u̲_F ≤ y ≤ S ū_F.
struct BoxQp {
  Eigen::MatrixXd H;                      // k×k, symmetric, column-major
  Eigen::VectorXd f, lower, upper;        // k
  Eigen::VectorXd x;                      // k: the peer's answer y
  Eigen::VectorXd scale;                  // k: S (u_F = S⁻¹y), for a peer that prefers u_F itself
  // k: the bound the peer's working set holds y_a at (−1 lower, +1 upper, 0 none), so that the
  // command is written as that bound exactly rather than as the peer's rounding of it.
  Eigen::Matrix<signed char, Eigen::Dynamic, 1> at_bound;
  int size = 0;                           // k
  bool same_free_set = false;             // F is that of the previous call (a warm start applies)
  bool same_hessian = false;              // H (and F) are those of the previous call
};

enum class PeerOutcome { kSolved, kIterationLimit, kFailed };

class PeerWlsAllocator : public Allocator, public PeerSolveTimer {
 public:
  AllocatorTraits traits() const noexcept override { return traits_; }
  void reset() noexcept override { has_start_ = false; }
  void TimeSolves(bool on) noexcept override { time_solves_ = on; }
  double last_solve_ns() const noexcept override { return last_solve_ns_; }

 protected:
  explicit PeerWlsAllocator(AllocatorTraits traits) : traits_(traits) {}
  // Solves `qp` into qp.x; may set solution->iterations and the message. Never throws.
  virtual PeerOutcome SolveBox(BoxQp& qp, Solution* solution) noexcept = 0;
  // A warm variant may resume from the previous call's answer (false after reset()).
  bool has_start() const { return has_start_; }

 private:
  Status DoAllocate(const EffectiveProblem& problem, Solution* solution) final;
  void FormBoxQp(const EffectiveProblem& problem);
  void BoundColumnForces(const EffectiveProblem& problem);
  void FormHessian(const EffectiveProblem& problem);
  void WriteMultipliers(const EffectiveProblem& problem, Solution* solution);
  PeerOutcome TimedSolveBox(Solution* solution) noexcept;

  AllocatorTraits traits_;
  WlsWeights weights_;             // d = W⁻¹, c = 1/(γW_v²), as active-set-wls forms them
  BoxQp qp_;
  std::vector<int> movable_;       // F, in actuator order
  std::vector<int> formed_movable_;  // F of qp_.H
  std::vector<int> previous_movable_;  // F of the previous call
  std::uint64_t formed_id_ = 0;    // actuators_id of qp_.H (0: none)
  Eigen::VectorXd u_;              // n, the answer
  Eigen::VectorXd residual_;       // m, τ − B u_R, then τ − B u
  Eigen::MatrixXd gradient_map_;   // m×k, Pᵀ, P = S⁻¹B_Fᵀγ W_v² (f = −(q + P r)), with qp_.H
  Eigen::VectorXd gradient_offset_;  // k, q = S⁻¹W_F u_p,F
  Eigen::VectorXd column_force_bound_;  // n, Σ_i |b_ij| axis_force_scale_i / c_i
  Eigen::VectorXd g_;              // n, W(u − u_p) − Bᵀλ
  int clamped_axis_ = -1;          // the first axis whose τ was clamped (γ(w_v τ)² overflows), −1 none
  double clamped_demand_ = 0.0;    // ... to this τ
  bool has_start_ = false;
  bool time_solves_ = false;
  double last_solve_ns_ = 0.0;
};

}  // namespace ftalloc::peers
