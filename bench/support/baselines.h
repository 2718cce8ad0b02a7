// The in-run speed baselines every allocator is compared with (DESIGN.md, "Measuring speed"),
// for the WLS Hessian of a problem set with W_u = W_v = I: H = 2(γBᵀB + I), g = 2γBᵀτ.
//   kLltFactorSolve: Eigen LLT of H, then u = H⁻¹g          (a cold solve of a fixed B)
//   kLltSolveOnly:   g formed, u = H⁻¹g by two triangular solves with the factor of H kept
//                    (what a solve of a fixed B must beat: the peers' harness's fixed-B baseline)
//   kPinvMatvec:     u = B⁺τ with B⁺ precomputed             (the floor of the pseudo-inverses)
//   kLltFormFactorSolve: H = 2(γBᵀW_v²B + W_u²) and g = 2γBᵀW_v²τ formed from this solve's B
//                    and weights, factored and solved (what a solve must beat when B is new
//                    every solve: the peers' harness's new-B baseline)
// Faults are ignored: the baselines are the cost of the linear algebra, not an allocator.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>
#include <string_view>

#include "ftalloc/problem.h"

namespace ftalloc::bench {

enum class BaselineKind { kLltFactorSolve = 0, kLltSolveOnly, kPinvMatvec, kLltFormFactorSolve };
inline constexpr int kBaselineCount = 4;
inline constexpr std::array<BaselineKind, kBaselineCount> kBaselineKinds = {
    BaselineKind::kLltFactorSolve, BaselineKind::kLltSolveOnly, BaselineKind::kPinvMatvec,
    BaselineKind::kLltFormFactorSolve};
// The kinds that mean something for a set: all of them for a fixed B, only the new-B one when
// the set changes B between solves.
inline constexpr std::array<BaselineKind, 3> kFixedEffectivenessBaselines = {
    BaselineKind::kLltFactorSolve, BaselineKind::kLltSolveOnly, BaselineKind::kPinvMatvec};
// "llt-factor-solve", "llt-solve-only", "pinv-matvec", "llt-form-factor-solve" (benchmark names
// and counter suffixes).
std::string_view BaselineName(BaselineKind kind);

// Sized once for a problem's B and γ; Solve() does not allocate.
class Baselines {
 public:
  explicit Baselines(const Problem& problem);

  // One solve of `kind` for `problem`'s τ (kLltFormFactorSolve: and its B and weights, of the
  // sizes given to the constructor); returns a pointer to u (valid until the next call).
  const double* Solve(BaselineKind kind, const Problem& problem) noexcept;

 private:
  const double* SolveFixed(BaselineKind kind, const Eigen::VectorXd& tau) noexcept;
  const double* FormFactorSolve(const Problem& problem) noexcept;
  Eigen::MatrixXd B_;
  double gamma_;
  Eigen::MatrixXd hessian_;  // H = 2(γBᵀB + I), n×n
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::MatrixXd pseudo_inverse_;  // B⁺, n×m
  Eigen::VectorXd gradient_, u_;
  Eigen::MatrixXd weighted_, formed_;  // W_v B (m×n), the formed H (n×n)
  Eigen::VectorXd weighted_tau_;       // W_v² τ
  Eigen::LLT<Eigen::MatrixXd> formed_llt_;
};

}  // namespace ftalloc::bench
