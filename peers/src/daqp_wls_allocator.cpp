// DAQP (Arnström, Bemporad, Axehill: a dual active-set solver on the LDP form of the QP) on the
// WLS box QP. Set up once per size k (it factors H into R⁻¹); then each call updates what changed:
// R⁻¹ when H changed, v and d (from f and the bounds) always. The warm variant keeps DAQP's
// working set (its `sense` array) between calls; the cold one empties it.
#include <algorithm>
#include <cstring>
#include <memory>
#include <vector>

extern "C" {
#include "api.h"
#include "utils.h"  // daqp_update_ldp
}

#include "peer_wls.h"
#include "peer_factories.h"

namespace ftalloc::peers {
namespace {

class DaqpWlsAllocator final : public PeerWlsAllocator {
 public:
  explicit DaqpWlsAllocator(bool warm) : PeerWlsAllocator(Traits(warm)), warm_(warm) {
    daqp_default_settings(&settings_);
    std::memset(&work_, 0, sizeof work_);
  }
  ~DaqpWlsAllocator() override { Free(); }
  std::string_view name() const noexcept override { return warm_ ? "warm-daqp-wls" : "daqp-wls"; }
  std::string_view summary() const noexcept override {
    return warm_ ? "peer: DAQP 0.9.1 (dual active set) on the WLS box QP, working set kept between calls"
                 : "peer: DAQP 0.9.1 (dual active set) on the WLS box QP, cold, R^-1 kept while B is unchanged";
  }

 private:
  static AllocatorTraits Traits(bool warm) {
    AllocatorTraits traits{ProblemClass::kWls, warm, /*allocation_free=*/false, /*demand_tolerance=*/1e-5};
    return traits;  // DAQP factors H = normal equations: condition_power 2, double epsilon
  }

  void Free() noexcept {
    if (size_ == 0) return;
    work_.settings = nullptr;  // ours: DAQP must not free it
    free_daqp_workspace(&work_);
    free_daqp_ldp(&work_);
    std::memset(&work_, 0, sizeof work_);
    size_ = 0;
  }

  PeerOutcome SolveBox(BoxQp& qp, Solution* solution) noexcept override {
    try {
      sense_.resize(static_cast<std::size_t>(qp.size));
      lambda_.resize(static_cast<std::size_t>(qp.size));
    } catch (...) {
      solution->SetMessage("daqp: out of memory");
      return PeerOutcome::kFailed;
    }
    std::memset(&problem_, 0, sizeof problem_);
    problem_.n = problem_.m = problem_.ms = qp.size;
    problem_.H = qp.H.data();
    problem_.f = qp.f.data();
    problem_.bupper = qp.upper.data();
    problem_.blower = qp.lower.data();
    problem_.sense = sense_.data();
    const bool resume = warm_ && has_start() && qp.same_free_set && qp.size == size_;
    if (!resume) std::fill(sense_.begin(), sense_.end(), 0);  // all constraints inactive: cold
    int flag;
    if (qp.size != size_) {
      Free();
      work_.settings = &settings_;
      flag = setup_daqp(&problem_, &work_, nullptr);
      if (flag >= 0) size_ = qp.size;
    } else {
      int mask = DAQP_UPDATE_v | DAQP_UPDATE_d;
      if (!qp.same_hessian) mask |= DAQP_UPDATE_Rinv | DAQP_UPDATE_M;
      // A new H invalidates the factor of the kept working set: hand it back so DAQP re-forms it.
      if (resume && !qp.same_hessian) std::copy(work_.sense, work_.sense + qp.size, sense_.begin());
      if (!resume || !qp.same_hessian) mask |= DAQP_UPDATE_sense;
      flag = daqp_update_ldp(mask, &work_, &problem_);
    }
    if (flag < 0) {
      Free();
      solution->SetMessage("daqp: setup failed (flag %d)", flag);
      return PeerOutcome::kFailed;
    }
    DAQPResult result;
    std::memset(&result, 0, sizeof result);
    result.x = qp.x.data();
    result.lam = lambda_.data();
    daqp_solve(&result, &work_);
    solution->iterations = result.iter;
    if (result.exitflag == DAQP_EXIT_OPTIMAL || result.exitflag == DAQP_EXIT_SOFT_OPTIMAL) {
      // x is formed from the LDP's factor, a rounding off an active bound: DAQP's working set
      // says which bound u_j is at, and the command is written as that bound.
      for (int i = 0; i < qp.size; ++i) {
        if (work_.sense[i] & DAQP_ACTIVE) qp.at_bound[i] = (work_.sense[i] & DAQP_LOWER) ? -1 : 1;
      }
      return PeerOutcome::kSolved;
    }
    if (result.exitflag == DAQP_EXIT_ITERLIMIT) {
      solution->SetMessage("daqp: iteration limit (%d)", result.iter);
      return PeerOutcome::kIterationLimit;
    }
    Free();  // start again from a fresh setup
    solution->SetMessage("daqp: exit flag %d", result.exitflag);
    return PeerOutcome::kFailed;
  }

  bool warm_;
  DAQPSettings settings_;
  DAQPWorkspace work_;
  DAQPProblem problem_;
  int size_ = 0;  // k of the workspace, 0 if none
  std::vector<int> sense_;
  std::vector<double> lambda_;
};

}  // namespace

std::unique_ptr<Allocator> MakeDaqpWls(bool warm) { return std::make_unique<DaqpWlsAllocator>(warm); }

}  // namespace ftalloc::peers
