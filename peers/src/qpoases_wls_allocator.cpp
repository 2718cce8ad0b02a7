// qpOASES (Ferreau et al.: the online active-set strategy) on the WLS box QP, as QProblemB with
// its default options. The cold variant calls init() each cycle; the warm one hotstart()s along
// the homotopy from the previous QP while H is unchanged, init() otherwise.
#include <memory>

#include <qpOASES.hpp>

#include "peer_factories.h"
#include "peer_wls.h"

namespace ftalloc::peers {
namespace {

constexpr int kWorkingSetRecalculations = 1000;  // nWSR: qpOASES's iteration cap per solve

class QpoasesWlsAllocator final : public PeerWlsAllocator {
 public:
  explicit QpoasesWlsAllocator(bool warm)
      : PeerWlsAllocator(AllocatorTraits{ProblemClass::kWls, warm, /*allocation_free=*/false,
                                         /*demand_tolerance=*/1e-5}),
        warm_(warm) {
    options_.setToDefault();
    options_.printLevel = qpOASES::PL_NONE;
  }
  std::string_view name() const noexcept override { return warm_ ? "warm-qpoases-wls" : "qpoases-wls"; }
  std::string_view summary() const noexcept override {
    return warm_ ? "peer: qpOASES 3.2 QProblemB (online active set), hotstart while B is unchanged"
                 : "peer: qpOASES 3.2 QProblemB (online active set), init() every call";
  }

 private:
  PeerOutcome SolveBox(BoxQp& qp, Solution* solution) noexcept override {
    try {
      if (!problem_ || size_ != qp.size) {
        problem_ = std::make_unique<qpOASES::QProblemB>(qp.size, qpOASES::HST_POSDEF);
        problem_->setOptions(options_);
        size_ = qp.size;
        initialised_ = false;
      }
      qpOASES::int_t recalculations = kWorkingSetRecalculations;
      qpOASES::returnValue result;
      if (warm_ && has_start() && initialised_ && qp.same_hessian) {
        result = problem_->hotstart(qp.f.data(), qp.lower.data(), qp.upper.data(), recalculations, nullptr);
      } else {
        result = problem_->init(qp.H.data(), qp.f.data(), qp.lower.data(), qp.upper.data(), recalculations, nullptr);
      }
      initialised_ = result == qpOASES::SUCCESSFUL_RETURN;
      solution->iterations = static_cast<int>(recalculations);
      problem_->getPrimalSolution(qp.x.data());
      if (result == qpOASES::SUCCESSFUL_RETURN) {
        // x may sit a rounding off a bound in its working set: that bound is written exactly.
        problem_->getBounds(bounds_);
        for (int i = 0; i < qp.size; ++i) {
          if (bounds_.getStatus(i) == qpOASES::ST_LOWER) qp.at_bound[i] = -1;
          if (bounds_.getStatus(i) == qpOASES::ST_UPPER) qp.at_bound[i] = 1;
        }
        return PeerOutcome::kSolved;
      }
      if (result == qpOASES::RET_MAX_NWSR_REACHED) {
        solution->SetMessage("qpoases: %d working-set recalculations", kWorkingSetRecalculations);
        return PeerOutcome::kIterationLimit;
      }
      solution->SetMessage("qpoases: returned %d", static_cast<int>(result));
    } catch (...) {
      solution->SetMessage("qpoases: failed with an exception");
    }
    problem_.reset();
    return PeerOutcome::kFailed;
  }

  bool warm_;
  qpOASES::Options options_;
  std::unique_ptr<qpOASES::QProblemB> problem_;
  qpOASES::Bounds bounds_;  // the working set of the last solve
  int size_ = 0;
  bool initialised_ = false;
};

}  // namespace

std::unique_ptr<Allocator> MakeQpoasesWls(bool warm) { return std::make_unique<QpoasesWlsAllocator>(warm); }

}  // namespace ftalloc::peers
