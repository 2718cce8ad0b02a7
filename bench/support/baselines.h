// The in-run speed baselines every allocator is compared with (DESIGN.md, "Measuring speed"),
// for the WLS Hessian of a problem set with W_u = W_v = I: H = 2(γBᵀB + I), g = 2γBᵀτ.
//   kLltFactorSolve: Eigen LLT of H, then u = H⁻¹g          (what a cold WLS solve must beat)
//   kLltSolveOnly:   u = H⁻¹g with the factor of H kept      (what a warm solve must beat)
//   kPinvMatvec:     u = B⁺τ with B⁺ precomputed             (the floor of the pseudo-inverses)
// Faults are ignored: the baselines are the cost of the linear algebra, not an allocator.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>
#include <string_view>

#include "ftalloc/problem.h"

namespace ftalloc::bench {

enum class BaselineKind { kLltFactorSolve = 0, kLltSolveOnly, kPinvMatvec };
inline constexpr int kBaselineCount = 3;
inline constexpr std::array<BaselineKind, kBaselineCount> kBaselineKinds = {
    BaselineKind::kLltFactorSolve, BaselineKind::kLltSolveOnly, BaselineKind::kPinvMatvec};
// "llt-factor-solve", "llt-solve-only", "pinv-matvec" (benchmark names and counter suffixes).
std::string_view BaselineName(BaselineKind kind);

// Sized once for a problem's B and γ; Solve() does not allocate.
class Baselines {
 public:
  explicit Baselines(const Problem& problem);

  // One solve of `kind` for demand τ; returns a pointer to u (valid until the next call).
  const double* Solve(BaselineKind kind, const Eigen::VectorXd& tau) noexcept;

 private:
  Eigen::MatrixXd B_;
  double gamma_;
  Eigen::MatrixXd hessian_;  // H = 2(γBᵀB + I), n×n
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::MatrixXd pseudo_inverse_;  // B⁺, n×m
  Eigen::VectorXd gradient_, u_;
};

}  // namespace ftalloc::bench
