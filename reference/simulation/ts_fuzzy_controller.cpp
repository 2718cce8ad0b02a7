#include "ftalloc/reference/ts_fuzzy_controller.h"

#include <Eigen/LU>
#include <algorithm>

#include "ftalloc/reference/sliding_mode_controller.h"

namespace ftalloc::reference {
namespace {

// Memberships of `value` in the fuzzy sets centred at `points` (sorted): triangles between
// neighbours, shoulders (1) beyond the ends. They sum to 1.
template <std::size_t N>
std::array<double, N> Memberships(const std::array<double, N>& points, double value) {
  std::array<double, N> mu{};
  if (value <= points.front()) {
    mu.front() = 1.0;
    return mu;
  }
  if (value >= points.back()) {
    mu.back() = 1.0;
    return mu;
  }
  for (std::size_t k = 0; k + 1 < N; ++k) {
    if (value <= points[k + 1]) {
      const double s = (value - points[k]) / (points[k + 1] - points[k]);
      mu[k] = 1.0 - s;
      mu[k + 1] = s;
      break;
    }
  }
  return mu;
}

}  // namespace

std::array<double, 6> RuleWeights(const TsFuzzyOptions& options, double surge, double yaw_rate) {
  const auto mu_u = Memberships(options.surge_points, surge);
  const auto mu_r = Memberships(options.yaw_rate_points, yaw_rate);
  std::array<double, 6> h{};
  double sum = 0.0;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 3; ++j) sum += h[3 * i + j] = mu_u[i] * mu_r[j];
  }
  for (double& w : h) w /= sum;  // eq. 10
  return h;
}

std::vector<LocalModel> LocalModels(const AuvModel& model, const TsFuzzyOptions& options) {
  const Matrix5 mass_inverse = model.MassMatrix().inverse();
  std::vector<LocalModel> models;
  for (double u : options.surge_points) {
    for (double r : options.yaw_rate_points) {
      Velocity5 nu;
      nu << u, 0, 0, 0, r;
      // Inputs [X Z M N]: no sway feedback (controller.h), so B = the other columns of M⁻¹.
      Eigen::MatrixXd B(5, 4);
      B << mass_inverse.col(0), mass_inverse.col(2), mass_inverse.col(3), mass_inverse.col(4);
      models.push_back({mass_inverse * model.ForceJacobian(nu), B});
    }
  }
  return models;
}

bool DesignTsFuzzy(const AuvModel& model, const TsFuzzyOptions& options, TsFuzzyDesign* design,
                   std::string* error) {
  if (!std::is_sorted(options.surge_points.begin(), options.surge_points.end()) ||
      !std::is_sorted(options.yaw_rate_points.begin(), options.yaw_rate_points.end())) {
    return *error = "ts-fuzzy: the fuzzy set points must be increasing", false;
  }
  design->options = options;
  design->models = LocalModels(model, options);
  return DesignPdcGains(design->models, options.lmi, &design->certificate, error);
}

Wrench5 TsFuzzyController::Compute(const AuvState& x, const TrackingReference& reference) {
  const Velocity5 nu = x.head<5>();
  const Velocity5 nu_ref = VelocityReference(x, reference, design_.options.outer);
  const auto h = RuleWeights(design_.options, nu[0], nu[4]);
  Eigen::Vector4d feedback = Eigen::Vector4d::Zero();  // on [X Z M N]
  for (int k = 0; k < 6; ++k) feedback += h[k] * (design_.certificate.gains[k] * (nu - nu_ref));
  Wrench5 tau = model_.MassMatrix() * ReferenceAcceleration(reference) -
                model_.NonActuatorForces(nu_ref, nu_ref, x[kPitch]);
  tau[0] -= feedback[0];
  tau[2] -= feedback[1];
  tau[3] -= feedback[2];
  tau[4] -= feedback[3];
  tau[kSwayAxis] = SwayFeedforward(model_, x, reference);  // controller.h
  return tau;
}

}  // namespace ftalloc::reference
