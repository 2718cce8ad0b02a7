#include "float_boundary.h"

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

// Normalised demand weights are raised to at least this: SLS's stage 1 divides its ε (64 ε_f) by
// w_v'², which must stay a normal float (1e-36 > FLT_MIN); an axis weighted below 1e-18 of the
// largest is under float's rounding of the others' terms w'²r² either way.
constexpr double kSmallestDemandWeight = 1e-18;
// c' = c/(s_B² d_max) is clamped into [1e-20, 1e30], beyond which float's answer does not change:
//  - above 1e30 the demand moves u' by ≤ √m‖τ'‖∞n/c' ≤ 2.5·1e12·32/1e30 = 8e-17, below rounding;
//  - below 1e-20 the residual changes by ≤ 1e-20 of itself, and λ' ≤ 1e20·1e12·32 ≪ FLT_MAX.
constexpr double kSmallestInverseDemandWeight = 1e-20;
constexpr double kLargestInverseDemandWeight = 1e30;

}  // namespace

bool FloatBoundary::Load(const Eigen::MatrixXd& B, const Eigen::VectorXd& tau, const Eigen::VectorXd& lower,
                         const Eigen::VectorXd& upper, const Eigen::VectorXd& preferred, const Eigen::VectorXd& d,
                         const Eigen::VectorXd* c, const Eigen::VectorXd& demand_weight, Solution* solution) {
  const Eigen::Index m = B.rows(), n = B.cols();
  force_unit_ = UnitOrOne(B.cwiseAbs().maxCoeff());
  command_unit_ = UnitOrOne(LargestMagnitude(lower, upper, preferred));
  weight_unit_ = UnitOrOne(d.maxCoeff());
  const double largest_demand_weight = demand_weight.maxCoeff();
  B_ = (B / force_unit_).cast<float>();
  lower_ = (lower / command_unit_).cast<float>();
  upper_ = (upper / command_unit_).cast<float>();
  preferred_ = (preferred / command_unit_).cast<float>();
  preferred_double_ = preferred;
  // d' = d/d_max, a positive d' below FLT_MIN raised to FLT_MIN rather than flushed to 0: 0 makes
  // the actuator immobile, which moves SLS's weight-free stage 1 τ* and can cost MIN-NORM Bu = τ
  // (data/regressions/sls_answer_depends_on_command_units.json). Elsewhere FLT_MIN changes nothing
  // float resolves: its share of a motion is ≤ 1.2e-38 (MIN-NORM), its WLS move ≤ 1e-17 of range.
  d_.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const float scaled = static_cast<float>(d[j] / weight_unit_);
    d_[j] = d[j] > 0.0 && !(scaled >= std::numeric_limits<float>::min()) ? std::numeric_limits<float>::min() : scaled;
  }
  if (c != nullptr) {
    c_.resize(m);
    for (Eigen::Index i = 0; i < m; ++i) {
      c_[i] = static_cast<float>(std::clamp((*c)[i] / (force_unit_ * force_unit_) / weight_unit_,
                                            kSmallestInverseDemandWeight, kLargestInverseDemandWeight));
    }
  }
  demand_weight_.resize(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    demand_weight_[i] = static_cast<float>(std::max(demand_weight[i] / largest_demand_weight, kSmallestDemandWeight));
  }
  // Reach of the normalised box, in double: Σ_j ‖B'_j‖∞ max(|u̲'_j|, |ū'_j|) ≤ n.
  double reach = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    reach += (B.col(j).cwiseAbs().maxCoeff() / force_unit_) *
             (std::max(std::abs(lower[j]), std::abs(upper[j])) / command_unit_);
  }
  // ‖τ'‖∞ = ‖τ‖∞/(s_B s_u) may overflow even double when s_B is subnormal (every actuator that
  // acts has f ≈ 1e-300): a far demand is then taken as its direction, τ·(far/‖τ‖∞), never as
  // ∞·0 (found by the allocate fuzzer).
  const double tau_size = tau.lpNorm<Eigen::Infinity>();
  const double demand_size = tau_size / force_unit_ / command_unit_;
  const double far = kFarDemand * (reach > 0.0 ? reach : 1.0);
  demand_scaled_ = demand_size > far;
  if (demand_scaled_) {
    tau_double_ = tau * (far / tau_size);
  } else {
    tau_double_ = tau / (force_unit_ * command_unit_);
  }
  tau_ = tau_double_.cast<float>();
  force_scale_ = static_cast<float>(tau_double_.lpNorm<Eigen::Infinity>() + reach);
  // Every entry is now in float's range by construction; a non-finite one would be a defect of
  // the normalisation above: refuse it, naming the field, rather than solve with ∞.
  const char* field = !B_.allFinite()                                ? "B"
                      : !tau_.allFinite()                            ? "tau"
                      : !(lower_.allFinite() && upper_.allFinite())  ? "bounds"
                      : !preferred_.allFinite()                      ? "preferred"
                      : !d_.allFinite()                              ? "actuator weights"
                      : c != nullptr && !c_.allFinite()              ? "gamma"
                                                                     : nullptr;
  if (field != nullptr) {
    solution->SetMessage("%s is not finite in float32 after normalisation", field);
    return false;
  }
  return true;
}

void FloatBoundary::Reserve(Eigen::Index axes, Eigen::Index actuators) {
  B_.resize(axes, actuators);
  for (Vector* v : {&lower_, &upper_, &preferred_, &d_}) v->resize(actuators);
  for (Vector* v : {&tau_, &c_, &demand_weight_}) v->resize(axes);
  tau_double_.resize(axes);
  preferred_double_.resize(actuators);
}

void FloatBoundary::ToScaled(const Eigen::VectorXd& u, Vector& scaled) const {
  scaled = (u / command_unit_).cast<float>();
}

void FloatBoundary::FromScaled(const Vector& scaled, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                               Eigen::VectorXd& u) const {
  u.resize(scaled.size());
  for (Eigen::Index j = 0; j < scaled.size(); ++j) {
    // A float command equal to the converted bound or u_p is the solver holding it there (a
    // bound in the working set; an actuator that cannot move, d' = 0, at u_p): the
    // double value itself, not s_u times its float rounding — that rounding, divided by a tiny
    // inverse weight, would be a huge effort in the stated problem.
    if (scaled[j] == lower_[j]) {
      u[j] = lower[j];
    } else if (scaled[j] == upper_[j]) {
      u[j] = upper[j];
    } else if (!(d_[j] >= std::numeric_limits<float>::min()) || scaled[j] == preferred_[j]) {
      u[j] = std::clamp(preferred_double_[j], lower[j], upper[j]);
    } else {
      u[j] = std::clamp(command_unit_ * static_cast<double>(scaled[j]), lower[j], upper[j]);
    }
  }
}

void FloatBoundary::Multipliers(const AxisVector& lambda, const Vector& g, double extra, ftalloc::AxisVector& lambda_out,
                                Eigen::VectorXd& g_out) const {
  // λ = λ'·s_u/(s_B d_max), g = g'·s_u/d_max (see the class comment).
  lambda_out = lambda.cast<double>() * (command_unit_ / (force_unit_ * weight_unit_ * extra));
  g_out = g.cast<double>() * (command_unit_ / (weight_unit_ * extra));
}

}  // namespace ftalloc
