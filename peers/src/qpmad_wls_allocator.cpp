// qpmad (Sherikov: Goldfarb–Idnani dual active set, Eigen) on the WLS box QP. It has no
// working-set warm start; while H is unchanged (same vehicle and free set) its inverted
// Cholesky factor, returned by the first solve, is handed back instead of H.
#include <memory>

#include <qpmad/solver.h>

#include "peer_factories.h"
#include "peer_wls.h"

namespace ftalloc::peers {
namespace {

class QpmadWlsAllocator final : public PeerWlsAllocator {
 public:
  QpmadWlsAllocator()
      : PeerWlsAllocator(AllocatorTraits{ProblemClass::kWls, /*warm_start=*/false, /*allocation_free=*/false,
                                         /*demand_tolerance=*/1e-5}) {}
  std::string_view name() const noexcept override { return "qpmad-wls"; }
  std::string_view summary() const noexcept override {
    return "peer: qpmad 1.4 (Goldfarb-Idnani dual active set) on the WLS box QP, its factor kept while B is unchanged";
  }

 private:
  PeerOutcome SolveBox(BoxQp& qp, Solution* solution) noexcept override {
    try {
      if (!qp.same_hessian || !factored_ || factor_.rows() != qp.size) {
        factor_ = qp.H;  // qpmad overwrites it with its factor
        parameters_ = qpmad::SolverParameters();
        parameters_.return_inverted_cholesky_factor_ = true;
      }
      factored_ = false;  // until this solve returns
      x_.resize(qp.size);
      const qpmad::Solver::ReturnStatus status = solver_.solve(x_, factor_, qp.f, qp.lower, qp.upper, parameters_);
      parameters_.hessian_type_ = solver_.getHessianType();  // factor_ now holds that kind of factor
      factored_ = true;
      qp.x = x_;
      solution->iterations = static_cast<int>(solver_.getNumberOfInequalityIterations());
      if (status == qpmad::Solver::OK) {
        // x is formed from the factor, a rounding off an active bound: qpmad's active set says
        // which bound u_j is at, and the command is written as that bound.
        solver_.getInequalityDual(dual_, active_, at_lower_);
        for (Eigen::Index a = 0; a < active_.size(); ++a) {
          const Eigen::Index j = static_cast<Eigen::Index>(active_[a]);
          qp.at_bound[j] = at_lower_[a] ? -1 : 1;
        }
        return PeerOutcome::kSolved;
      }
      solution->SetMessage("qpmad: iteration limit");
      return PeerOutcome::kIterationLimit;
    } catch (const std::exception& error) {
      solution->SetMessage("qpmad: %s", error.what());
    } catch (...) {
      solution->SetMessage("qpmad: failed with an exception");
    }
    factored_ = false;
    return PeerOutcome::kFailed;
  }

  qpmad::Solver solver_;
  qpmad::SolverParameters parameters_;
  Eigen::MatrixXd factor_;
  Eigen::VectorXd x_;
  Eigen::VectorXd dual_;  // the active bounds: their multipliers, indices, sides
  Eigen::Matrix<qpmad::MatrixIndex, Eigen::Dynamic, 1> active_;
  Eigen::Matrix<bool, Eigen::Dynamic, 1> at_lower_;
  bool factored_ = false;
};

}  // namespace

std::unique_ptr<Allocator> MakeQpmadWls() { return std::make_unique<QpmadWlsAllocator>(); }

}  // namespace ftalloc::peers
