#include "ftalloc/float_boundary.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ftalloc {
namespace {

double LargestMagnitude(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& c) {
  double largest = 0.0;
  for (Eigen::Index j = 0; j < a.size(); ++j) {
    largest = std::max({largest, std::abs(a[j]), std::abs(b[j]), std::abs(c[j])});
  }
  return largest;
}

// 1 where the scale is 0 (an all-zero B, box or weight): nothing to normalise.
double UnitOrOne(double scale) { return scale > 0.0 ? scale : 1.0; }

// Demand weights below this fraction of the largest are refused: SLS's stage 1 divides its ε
// (64 ε_f of the normalised problem) by w_v'², which must stay below FLT_MAX (1e-18² · 1e38 > 1).
constexpr double kSmallestDemandWeight = 1e-18;

}  // namespace

bool FloatBoundary::Load(const Eigen::MatrixXd& B, const Eigen::VectorXd& tau, const Eigen::VectorXd& lower,
                         const Eigen::VectorXd& upper, const Eigen::VectorXd& preferred, const Eigen::VectorXd& d,
                         const Eigen::VectorXd* c, const Eigen::VectorXd& demand_weight, Solution* solution) {
  const Eigen::Index m = B.rows(), n = B.cols();
  force_unit_ = UnitOrOne(B.cwiseAbs().maxCoeff());
  command_unit_ = UnitOrOne(LargestMagnitude(lower, upper, preferred));
  weight_unit_ = UnitOrOne(d.maxCoeff());
  const double largest_demand_weight = demand_weight.maxCoeff();
  for (Eigen::Index i = 0; i < m; ++i) {
    if (!(demand_weight[i] >= kSmallestDemandWeight * largest_demand_weight)) {
      solution->SetMessage("demand_weight[%d] = %g is below 1e-18 of the largest: beyond float32", static_cast<int>(i),
                           demand_weight[i]);
      return false;
    }
  }
  if (c != nullptr) {
    // c' = c/(s_B² d_max) = 1/(γ w_v² s_B² d_max) must be a normal float.
    for (Eigen::Index i = 0; i < m; ++i) {
      const double scaled = (*c)[i] / (force_unit_ * force_unit_) / weight_unit_;
      if (!(scaled >= std::numeric_limits<float>::min() && scaled <= std::numeric_limits<float>::max())) {
        solution->SetMessage(
            "gamma * demand_weight[%d]^2 = %g: 1/(gamma w_v^2) is %g after normalisation, beyond float32's range",
            static_cast<int>(i), 1.0 / (*c)[i], scaled);
        return false;
      }
    }
  }
  B_ = (B / force_unit_).cast<float>();
  lower_ = (lower / command_unit_).cast<float>();
  upper_ = (upper / command_unit_).cast<float>();
  preferred_ = (preferred / command_unit_).cast<float>();
  d_ = (d / weight_unit_).cast<float>();
  if (c != nullptr) c_ = (*c / (force_unit_ * force_unit_ * weight_unit_)).cast<float>();
  demand_weight_ = (demand_weight / largest_demand_weight).cast<float>();
  // Reach of the normalised box, in double: Σ_j ‖B'_j‖∞ max(|u̲'_j|, |ū'_j|) ≤ n.
  double reach = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    reach += (B.col(j).cwiseAbs().maxCoeff() / force_unit_) *
             (std::max(std::abs(lower[j]), std::abs(upper[j])) / command_unit_);
  }
  tau_double_ = tau / (force_unit_ * command_unit_);
  const double demand_size = tau_double_.lpNorm<Eigen::Infinity>();
  const double far = kFarDemand * (reach > 0.0 ? reach : 1.0);
  demand_scaled_ = demand_size > far;
  if (demand_scaled_) tau_double_ *= far / demand_size;
  tau_ = tau_double_.cast<float>();
  force_scale_ = static_cast<float>(tau_double_.lpNorm<Eigen::Infinity>() + reach);
  return true;
}

void FloatBoundary::ToScaled(const Eigen::VectorXd& u, Vector& scaled) const {
  scaled = (u / command_unit_).cast<float>();
}

void FloatBoundary::FromScaled(const Vector& scaled, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                               Eigen::VectorXd& u) const {
  u.resize(scaled.size());
  for (Eigen::Index j = 0; j < scaled.size(); ++j) {
    u[j] = std::clamp(command_unit_ * static_cast<double>(scaled[j]), lower[j], upper[j]);
  }
}

void FloatBoundary::Multipliers(const AxisVector& lambda, const Vector& g, double extra, ftalloc::AxisVector& lambda_out,
                                Eigen::VectorXd& g_out) const {
  // λ = λ'·s_u/(s_B d_max), g = g'·s_u/d_max (see the class comment).
  lambda_out = lambda.cast<double>() * (command_unit_ / (force_unit_ * weight_unit_ * extra));
  g_out = g.cast<double>() * (command_unit_ / (weight_unit_ * extra));
}

}  // namespace ftalloc
