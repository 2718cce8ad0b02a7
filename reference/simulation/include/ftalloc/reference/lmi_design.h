// Gains of a parallel distributed compensator τ = −Σ_j h_j K_j x for the T-S model
// ẋ = Σ_i h_i (A_i x + B_i τ) from the LMI conditions of the paper's eqs. 16–17 (Tanaka & Wang's
// PDC stability conditions with a decay rate α), solved as a semidefinite program by CSDP
// (Debian's libsdp-dev). With X = P⁻¹ and M_i = K_i X:
//   X ⪰ ε I,  X ⪯ x_max I                                          (normalisation of P)
//   Q_ii = A_i X + X A_iᵀ − B_i M_i − M_iᵀ B_iᵀ + 2αX ⪯ −δ I          (eq. 16)
//   Q_ij = (A_i + A_j) X + X (A_i + A_j)ᵀ − B_i M_j − M_jᵀ B_iᵀ
//          − B_j M_i − M_iᵀ B_jᵀ + 4αX ⪯ −δ I,  i < j                   (eq. 17)
//   [κ I  M_iᵀ; M_i  I] ⪰ 0  (‖M_i‖² ≤ κ),  minimise κ                 (the smallest gains)
// Then P = X⁻¹, K_i = M_i X⁻¹ and V = xᵀPx decreases at least as e^{−2αt} along every
// convex combination of rules. The certificate is re-checked from P and K_i alone
// (VerifyPdcCertificate), independently of the solver.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ftalloc::reference {

struct LocalModel {
  Eigen::MatrixXd A;  // n×n
  Eigen::MatrixXd B;  // n×p
};

struct PdcLmiOptions {
  double decay_rate = 0.2;         // α, 1/s
  double definiteness_margin = 1e-4;  // δ and ε: strictness of the inequalities
  double x_max = 1.0;              // X ⪯ x_max I
};

struct PdcCertificate {
  bool feasible = false;           // true only if VerifyPdcCertificate passed on P and K
  int solver_code = -1;            // CSDP's easy_sdp return code (0 = solved)
  std::string message;
  double decay_rate = 0.0;
  double gain_bound = 0.0;         // κ
  Eigen::MatrixXd X, P;            // P = X⁻¹
  std::vector<Eigen::MatrixXd> gains;  // K_i, p×n
  // Largest eigenvalue of each Q_ii and Q_ij (X form, as constrained; must be ≤ −δ), in the order
  // (0,0), (1,1), …, then (0,1), (0,2), …
  std::vector<double> lmi_max_eigenvalues;
  std::vector<std::pair<int, int>> lmi_pairs;
  // The same conditions in P form, recomputed from P and K only: max eigenvalue of
  // G_iiᵀP + P G_ii + 2αP and of the symmetrised pair terms (G_ij = A_i − B_i K_j).
  std::vector<double> verified_max_eigenvalues;
  std::vector<std::vector<std::complex<double>>> closed_loop_eigenvalues;  // of A_i − B_i K_i
  double min_eigenvalue_P = 0.0, max_eigenvalue_P = 0.0;
};

// Solves the SDP. Returns false (with *error) only on malformed input; an infeasible SDP returns
// true with certificate->feasible = false and the reason in certificate->message.
bool DesignPdcGains(const std::vector<LocalModel>& models, const PdcLmiOptions& options,
                    PdcCertificate* certificate, std::string* error);

// Recomputes the P-form conditions from P and K_i (no solver involved). Fills
// verified_max_eigenvalues and closed_loop_eigenvalues; true when every condition holds,
// max eigenvalue ≤ −tolerance·‖P‖.
bool VerifyPdcCertificate(const std::vector<LocalModel>& models, PdcCertificate* certificate,
                          double tolerance = 1e-9);

nlohmann::json ToJson(const PdcCertificate& certificate);

}  // namespace ftalloc::reference
