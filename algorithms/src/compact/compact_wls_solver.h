// BasicCompactWlsSolver: Härkegård's WLS by a plain primal active set, written for small code.
// Each working set is solved from scratch by two Householder QRs; nothing is kept between
// working sets or calls. The method and its numerics: docs/compact-wls.md.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "box_active_set.h"
#include "ftalloc/status.h"
#include "scalar_types.h"

namespace ftalloc {

// min ½(u − u_p)ᵀD⁻¹(u − u_p) + ½(Bu − τ)ᵀC⁻¹(Bu − τ) over u̲ ≤ u ≤ ū, D = diag(d) the inverse
// effort weights, C = diag(c) the inverse demand weights (c = 1/(γ W_v²)). An actuator with
// u̲ = ū, or d below the smallest normal Scalar, is pinned at clamp(u_p).
template <typename Scalar>
class BasicCompactWlsSolver {
 public:
  using Matrix = typename ScalarTypes<Scalar>::Matrix;
  using Vector = typename ScalarTypes<Scalar>::Vector;
  using AxisVector = typename ScalarTypes<Scalar>::AxisVector;

  struct Problem {
    const Matrix& B;
    const Vector& tau;
    const Vector& lower;
    const Vector& upper;
    const Vector& preferred;
    const Vector& d;
    const Vector& c;
  };

  struct Options {
    int max_iterations = 0;             // working-set changes before kMaxIterations; 0: 4n + 20
    Scalar multiplier_tolerance = 0;    // g_j counts as negative below −this × (|effort| + |pull|)
    Scalar bound_tolerance = 0;         // a minimiser beyond a bound by ≤ this × range is clamped
    Scalar zero_step_tolerance = 0;     // the same, once a working set has come back (cycling)
    Scalar rank_tolerance = 0;          // |R_kk| ≤ this × row k's size in Ã's QR: rank below k
  };

  explicit BasicCompactWlsSolver(Options options) : options_(options) {}

  // Sizes the workspace for m axes and n actuators; allocates only when they change.
  void Resize(int axes, int actuators) {
    if (gradient_.size() != actuators || lambda_.size() != axes) SizeWorkspace(axes, actuators);
  }

  // From clamp(u_p), an actuator whose u_p lies beyond a bound held there; after the first
  // working set, every actuator its minimiser puts beyond a bound is held there at once (the
  // cold-start guess). u: the answer, always within the box. kExact at a KKT point;
  // kMaxIterations at the cap (u is the last iterate, the multipliers 0); kNumericalFailure when
  // a working set's solution is not finite (u is the last feasible iterate). iterations:
  // working-set changes.
  Status Solve(const Problem& p, Vector& u, int* iterations);

  const AxisVector& demand_multiplier() const { return lambda_; }  // λ = C⁻¹(τ − Bu)
  const Vector& bound_multiplier() const { return gradient_; }     // g = D⁻¹(u − u_p) − Bᵀλ, 0 if free

 private:
  void SizeWorkspace(int axes, int actuators);
  int* free_list() { return indices_.data(); }
  int* pivots() { return indices_.data() + gradient_.size(); }  // Ã's column k is free_list()[pivots()[k]]
  Scalar* root_d() { return by_actuator_.data(); }
  Scalar* target() { return by_actuator_.data() + gradient_.size(); }  // free actuators only
  void Start(const Problem& p, Vector& u);
  void OrderRows(const Problem& p, Eigen::Index free_count);
  bool SolveWorkingSet(const Problem& p, const Vector& u);
  BoundState Beyond(const Problem& p, Eigen::Index j);
  int Step(const Problem& p, Vector& u, Scalar& length);
  int HoldViolators(const Problem& p, Vector& u);
  Scalar Pull(const Problem& p, Eigen::Index j);
  int Release(const Problem& p, const Vector& u);
  bool SeenBefore();

  Options options_;
  Eigen::Matrix<BoundState, Eigen::Dynamic, 1> state_;  // n
  Eigen::Matrix<bool, Eigen::Dynamic, 1> bounced_;      // n: released, then blocked at once where it was
  Eigen::VectorXi indices_;  // 2n: the free actuators of the working set in order, then Ã's pivots
  Matrix by_actuator_;       // n×2: √d_j (0 where pinned), the working set's minimiser
  Vector gradient_;          // n: g
  Vector work_;              // Ã (m×n, then its QR), [R₁ᵀ; I] (then its QR), w = [z; y]
  AxisVector root_c_inverse_, residual_, lambda_, scaled_h_, stacked_h_;
  AxisVector row_size_;  // m: max_k |Ã_ik| of each axis
  AxisVector rotated_;   // m: [y; r̂₂] of the last working set
  AxisVector column_;    // m: Qᵀã_j (Pull)
  Eigen::Index free_count_ = 0, rank_ = 0;  // of the last working set
  static constexpr int kRemembered = 16;     // working sets SeenBefore() compares with
  std::uint64_t seen_[kRemembered] = {};
  unsigned seen_count_ = 0;
  bool cycling_ = false;
  Eigen::Matrix<int, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxAxes, 1> rows_;  // m: Ã's row i is axis rows_[i]
};

extern template class BasicCompactWlsSolver<double>;
extern template class BasicCompactWlsSolver<float>;

}  // namespace ftalloc
