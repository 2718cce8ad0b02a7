// The paper's T-S fuzzy PDC (eqs. 9–25). Premise variables: surge u and yaw rate r; fuzzy sets
// u ∈ {0.5, 1} m/s and r ∈ {−0.1, 0, 0.1} rad/s with the triangular / shoulder memberships of
// eqs. 18–19 (linear between neighbouring points, saturating outside), rule weights
// h_ij = μ_i(u) μ_j(r) normalised to sum to 1 (eq. 10). Rule (i, j): the vehicle linearised at
// ν = (u_i, 0, 0, 0, r_j): A = M⁻¹ ∂n/∂ν, B = the columns X, Z, M, N of M⁻¹ (state
// x = ν − ν_ref, input δτ on [X Z M N]; no sway feedback, see controller.h). Gains K_ij (4×5)
// from the LMIs of eqs. 16–17 (lmi_design.h). Control (tracking version of the PDC):
//   τ_d = M ν̇_ref − n̂(ν_ref, θ) − Σ h_ij K_ij (ν − ν_ref)   (no feedback term on τ_Y)
// The feedforward −n̂(ν_ref, θ) holds the trim (damping at the reference speed, net buoyancy);
// the paper's PDC is the regulation case ν_ref = 0. We read eq. 25's garbled typesetting as this.
#pragma once

#include <array>

#include "ftalloc/reference/controller.h"
#include "ftalloc/reference/lmi_design.h"

namespace ftalloc::reference {

struct TsFuzzyOptions {
  std::array<double, 2> surge_points = {0.5, 1.0};        // m/s (eq. 18)
  std::array<double, 3> yaw_rate_points = {-0.1, 0.0, 0.1};  // rad/s (eq. 19)
  PdcLmiOptions lmi;
  OuterLoopGains outer;
};

// The six rule weights h (eq. 10) at surge u and yaw rate r, rule index = 3·i_u + i_r.
std::array<double, 6> RuleWeights(const TsFuzzyOptions& options, double surge, double yaw_rate);
// The six local linear models of eq. 9 for `model`.
std::vector<LocalModel> LocalModels(const AuvModel& model, const TsFuzzyOptions& options);

struct TsFuzzyDesign {
  TsFuzzyOptions options;
  std::vector<LocalModel> models;
  PdcCertificate certificate;
};
// Builds the local models and solves the LMIs. false only on malformed options; read
// design->certificate.feasible for the outcome.
bool DesignTsFuzzy(const AuvModel& model, const TsFuzzyOptions& options, TsFuzzyDesign* design,
                   std::string* error);

class TsFuzzyController final : public Controller {
 public:
  // The design must be feasible (certificate.feasible).
  TsFuzzyController(const AuvModel& nominal, TsFuzzyDesign design) : model_(nominal), design_(std::move(design)) {}
  std::string_view name() const override { return "ts-fuzzy"; }
  Wrench5 Compute(const AuvState& measured, const TrackingReference& reference) override;
  const TsFuzzyDesign& design() const { return design_; }

 private:
  AuvModel model_;
  TsFuzzyDesign design_;
};

}  // namespace ftalloc::reference
