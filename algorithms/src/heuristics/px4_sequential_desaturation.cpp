#include "px4_sequential_desaturation.h"

#include <algorithm>
#include <cmath>

#include "pseudo_inverse_steps.h"

namespace ftalloc {

MulticopterAxes MulticopterAxesFor(int axes) noexcept {
  switch (axes) {
    case 6: return {.thrust = 2, .roll = 3, .pitch = 4, .yaw = 5};
    case 5: return {.thrust = 2, .roll = -1, .pitch = 3, .yaw = 4};
    case 4: return {.thrust = 0, .roll = 1, .pitch = 2, .yaw = 3};
    case 3: return {.thrust = -1, .roll = 0, .pitch = 1, .yaw = 2};
    default: return {};
  }
}

Px4SequentialDesaturationAllocator::Px4SequentialDesaturationAllocator(Px4DesaturationOptions options)
    : options_(options), pseudo_inverse_(kMethod<PseudoInverseMethod::kEigenMatrix>, options.rank_tolerance) {}

Px4SequentialDesaturationAllocator::~Px4SequentialDesaturationAllocator() = default;

std::string_view Px4SequentialDesaturationAllocator::summary() const noexcept {
  return "PX4 multicopter sequential desaturation: pseudo-inverse, then thrust, roll/pitch, yaw reduced";
}

AllocatorTraits Px4SequentialDesaturationAllocator::traits() const noexcept {
  AllocatorTraits traits{ProblemClass::kHeuristic, /*warm_start=*/false, /*allocation_free=*/true,
                         options_.demand_tolerance};
  return traits;
}

double Px4SequentialDesaturationAllocator::DesaturationGain(const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::VectorXd& u,
                                                            const Eigen::VectorXd& lower,
                                                            const Eigen::VectorXd& upper) {
  // A component below 1e-9 of the column's largest cannot unsaturate its actuator: skipped.
  const double negligible = 1e-9 * v.lpNorm<Eigen::Infinity>();
  double k_min = 0.0, k_max = 0.0;
  for (Eigen::Index j = 0; j < v.size(); ++j) {
    if (!(std::abs(v[j]) > negligible)) continue;
    double k = 0.0;
    if (u[j] < lower[j]) {
      k = (lower[j] - u[j]) / v[j];
    } else if (u[j] > upper[j]) {
      k = (upper[j] - u[j]) / v[j];
    } else {
      continue;
    }
    k_min = std::min(k_min, k);
    k_max = std::max(k_max, k);
  }
  return k_min + k_max;
}

bool Px4SequentialDesaturationAllocator::WithinBox(const Eigen::VectorXd& u) const {
  for (Eigen::Index j = 0; j < u.size(); ++j) {
    if (!(u[j] >= lower_[j] && u[j] <= upper_[j])) return false;
  }
  return true;
}

void Px4SequentialDesaturationAllocator::Desaturate(int axis, double reduce_only, const Eigen::VectorXd& upper,
                                                    Eigen::VectorXd& u) const {
  if (axis < 0) return;
  const auto v = pseudo_inverse_.matrix().col(axis);
  const auto allowed = [reduce_only](double k) { return reduce_only == 0.0 || k * reduce_only < 0.0 ? k : 0.0; };
  const double gain = allowed(DesaturationGain(v, u, lower_, upper));
  u.noalias() += gain * v;
  const double balance = allowed(0.5 * DesaturationGain(v, u, lower_, upper));
  u.noalias() += balance * v;
}

Status Px4SequentialDesaturationAllocator::DoAllocate(const EffectiveProblem& problem, Solution* solution) {
  if (problem.actuators_id == 0 || problem.actuators_id != pseudo_inverse_id_) {
    pseudo_inverse_id_ = 0;  // until the factorization has succeeded
    pseudo_inverse_.Reserve(problem.axes(), problem.actuators());
    pseudo_inverse_.Factor(problem.B, problem.inverse_weight);
    pseudo_inverse_id_ = problem.actuators_id;
  }
  const MulticopterAxes axes = MulticopterAxesFor(problem.axes());
  lower_ = problem.lower;
  upper_ = problem.upper;
  widened_upper_ = upper_;
  widened_upper_ += options_.yaw_headroom * (upper_ - lower_);
  // PX4's trim: the preferred command u_p and the τ it produces, B u_p.
  residual_ = problem.tau;
  residual_.noalias() -= problem.B * problem.preferred;
  Eigen::VectorXd& u = solution->u;
  u = problem.preferred;
  u.noalias() += pseudo_inverse_.matrix() * residual_;
  solution->iterations = 1;
  if (WithinBox(u)) {  // nothing saturates: nothing to desaturate
    return internal::PseudoInverseStatus(problem, u, options_.demand_tolerance, pseudo_inverse_.rank(), solution);
  }
  double yaw_demand = 0.0;
  if (axes.yaw >= 0) {
    std::swap(yaw_demand, residual_[axes.yaw]);
    u.noalias() -= yaw_demand * pseudo_inverse_.matrix().col(axes.yaw);  // the mix without yaw
  }
  // Thrust may only be reduced (back towards trim), never raised to unsaturate a motor.
  const double thrust_sign = axes.thrust >= 0 ? (residual_[axes.thrust] >= 0.0 ? 1.0 : -1.0) : 0.0;
  Desaturate(axes.thrust, thrust_sign, upper_, u);
  Desaturate(axes.roll, 0.0, upper_, u);
  Desaturate(axes.pitch, 0.0, upper_, u);
  if (axes.yaw >= 0) {
    u.noalias() += yaw_demand * pseudo_inverse_.matrix().col(axes.yaw);
    Desaturate(axes.yaw, 0.0, upper_, u);
    Desaturate(axes.yaw, 0.0, widened_upper_, u);  // some yaw response at full thrust
    Desaturate(axes.thrust, thrust_sign, upper_, u);
  }
  solution->diagnostics.clipped = internal::ClampIntoBox(problem, u);
  return internal::PseudoInverseStatus(problem, u, options_.demand_tolerance, pseudo_inverse_.rank(), solution);
}

}  // namespace ftalloc
