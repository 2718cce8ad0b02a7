// OSQP (Stellato et al.: ADMM with a factored KKT system, then solution polishing) on the WLS
// box QP with A = I, in u_F itself (FormUnscaled). Approximate: it stops at ‖residuals‖ ≤
// kOsqpTolerance (absolute and relative, after its own scaling), then polishes on the active set
// it guessed; the traits' epsilon says so. Set up once per size k; P is updated (and KKT
// refactored) when H changes. The warm variant starts ADMM from the previous x, y; the cold one
// from 0.
#include <algorithm>
#include <limits>
#include <memory>
#include <vector>

#include "osqp.h"
#include "peer_factories.h"
#include "peer_wls.h"

namespace ftalloc::peers {
namespace {

constexpr double kOsqpTolerance = 1e-6;  // eps_abs = eps_rel

class OsqpWlsAllocator final : public PeerWlsAllocator {
 public:
  explicit OsqpWlsAllocator(bool warm) : PeerWlsAllocator(Traits(warm)), warm_(warm) {
    osqp_set_default_settings(&settings_);
    settings_.verbose = 0;
    settings_.eps_abs = kOsqpTolerance;
    settings_.eps_rel = kOsqpTolerance;
    settings_.polishing = 1;
    settings_.warm_starting = warm ? 1 : 0;
  }
  ~OsqpWlsAllocator() override {
    if (solver_ != nullptr) osqp_cleanup(solver_);
  }
  std::string_view name() const noexcept override { return warm_ ? "warm-osqp-wls" : "osqp-wls"; }
  std::string_view summary() const noexcept override {
    return warm_ ? "peer: OSQP 1.0 (ADMM + polish, eps 1e-6, approximate) on the WLS box QP, warm-started"
                 : "peer: OSQP 1.0 (ADMM + polish, eps 1e-6, approximate) on the WLS box QP, cold";
  }

 private:
  static AllocatorTraits Traits(bool warm) {
    AllocatorTraits traits{ProblemClass::kWls, warm, /*allocation_free=*/false, /*demand_tolerance=*/1e-5};
    traits.epsilon = kOsqpTolerance;  // its answers are accurate to its stopping tolerance
    return traits;
  }

  // OSQP takes the QP in u_F itself, K/s with s = max K_jj (its own Ruiz scaling does the rest;
  // on the Jacobi-scaled y it stopped at its iteration cap on the vehicles' boundary demands):
  // P = S H S / s, q = S f / s, bounds S⁻¹(S u̲) — the answer goes back as y = S x.
  void FormUnscaled(const BoxQp& qp) {
    const Eigen::VectorXd& S = qp.scale;
    const double s = std::max(S.cwiseAbs2().maxCoeff(), std::numeric_limits<double>::min());
    if (!qp.same_hessian || upper_values_.empty()) {
      upper_values_.clear();
      for (int j = 0; j < qp.size; ++j) {
        for (int i = 0; i <= j; ++i) upper_values_.push_back(qp.H(i, j) * (S[i] / s) * S[j]);
      }
    }
    q_ = qp.f.cwiseProduct(S) / s;
    lower_ = qp.lower.cwiseQuotient(S);
    upper_ = qp.upper.cwiseQuotient(S);
  }

  bool Setup(const BoxQp& qp) {
    const int k = qp.size;
    column_starts_.assign(static_cast<std::size_t>(k) + 1, 0);
    row_indices_.clear();
    for (int j = 0; j < k; ++j) {
      column_starts_[static_cast<std::size_t>(j)] = static_cast<OSQPInt>(row_indices_.size());
      for (int i = 0; i <= j; ++i) row_indices_.push_back(i);
    }
    column_starts_[static_cast<std::size_t>(k)] = static_cast<OSQPInt>(row_indices_.size());
    identity_starts_.resize(static_cast<std::size_t>(k) + 1);
    identity_rows_.resize(static_cast<std::size_t>(k));
    identity_values_.assign(static_cast<std::size_t>(k), 1.0);
    for (int j = 0; j <= k; ++j) identity_starts_[static_cast<std::size_t>(j)] = j;
    for (int j = 0; j < k; ++j) identity_rows_[static_cast<std::size_t>(j)] = j;
    OSQPCscMatrix P{}, A{};
    P.m = P.n = k;
    P.p = column_starts_.data();
    P.i = row_indices_.data();
    P.x = upper_values_.data();
    P.nzmax = static_cast<OSQPInt>(upper_values_.size());
    P.nz = -1;
    A.m = A.n = k;
    A.p = identity_starts_.data();
    A.i = identity_rows_.data();
    A.x = identity_values_.data();
    A.nzmax = k;
    A.nz = -1;
    if (solver_ != nullptr) osqp_cleanup(solver_);
    solver_ = nullptr;
    const OSQPInt flag = osqp_setup(&solver_, &P, q_.data(), &A, lower_.data(), upper_.data(), k, k, &settings_);
    size_ = flag == 0 ? k : 0;
    return flag == 0;
  }

  PeerOutcome SolveBox(BoxQp& qp, Solution* solution) noexcept override {
    try {
      FormUnscaled(qp);
      if (solver_ == nullptr || size_ != qp.size) {
        if (!Setup(qp)) {
          solution->SetMessage("osqp: setup failed");
          return PeerOutcome::kFailed;
        }
      } else {
        if (!qp.same_hessian) {
          osqp_update_data_mat(solver_, upper_values_.data(), nullptr, static_cast<OSQPInt>(upper_values_.size()),
                               nullptr, nullptr, 0);
        }
        osqp_update_data_vec(solver_, q_.data(), lower_.data(), upper_.data());
        if (!warm_ || !has_start() || !qp.same_free_set) osqp_cold_start(solver_);
      }
      osqp_solve(solver_);
    } catch (...) {
      solution->SetMessage("osqp: out of memory");
      return PeerOutcome::kFailed;
    }
    const OSQPInfo& info = *solver_->info;
    solution->iterations = static_cast<int>(info.iter);
    for (int a = 0; a < qp.size; ++a) qp.x[a] = solver_->solution->x[a] * qp.scale[a];
    if (info.status_val == OSQP_SOLVED) {
      if (info.status_polish != 1) {
        solution->SetMessage("osqp: solved to eps %g, polish not kept", kOsqpTolerance);
        return PeerOutcome::kSolved;
      }
      // Polished: y_j ≠ 0 exactly on the bounds of the active set it solved on (y > 0 at ū).
      for (int a = 0; a < qp.size; ++a) {
        const OSQPFloat y = solver_->solution->y[a];
        if (y > 0.0) qp.at_bound[a] = 1;
        if (y < 0.0) qp.at_bound[a] = -1;
      }
      return PeerOutcome::kSolved;
    }
    if (info.status_val == OSQP_SOLVED_INACCURATE || info.status_val == OSQP_MAX_ITER_REACHED) {
      solution->SetMessage("osqp: %s after %d iterations", info.status, solution->iterations);
      return PeerOutcome::kIterationLimit;
    }
    solution->SetMessage("osqp: %s", info.status);
    osqp_cleanup(solver_);
    solver_ = nullptr;
    return PeerOutcome::kFailed;
  }

  bool warm_;
  OSQPSettings settings_;
  OSQPSolver* solver_ = nullptr;
  int size_ = 0;
  std::vector<OSQPInt> column_starts_, row_indices_, identity_starts_, identity_rows_;
  std::vector<OSQPFloat> upper_values_, identity_values_;
  Eigen::VectorXd q_, lower_, upper_;  // k, of the QP in u_F
};

}  // namespace

std::unique_ptr<Allocator> MakeOsqpWls(bool warm) { return std::make_unique<OsqpWlsAllocator>(warm); }

}  // namespace ftalloc::peers
