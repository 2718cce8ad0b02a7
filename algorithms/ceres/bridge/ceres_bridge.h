// The one call into Ceres, across plain arrays. Debian's libceres.a is compiled with Eigen's
// default alignment, ftalloc with EIGEN_MAX_ALIGN_BYTES=64: both in one link, the linker keeps
// one copy of each inline Eigen function (aligned_malloc, …) for all of them, and memory one
// side allocates the other frees wrongly. So Ceres lives in a shared library of its own
// (ftalloc_ceres_bridge: this function, compiled as Ceres is, every other symbol hidden), and no
// Eigen type crosses this header.
#pragma once

#if defined(FTALLOC_CERES_BRIDGE_BUILDING)
#define FTALLOC_CERES_BRIDGE_API __attribute__((visibility("default")))
#else
#define FTALLOC_CERES_BRIDGE_API
#endif

namespace ftalloc::ceres_bridge {

// min ½‖r(u)‖² over lower ≤ u ≤ upper, u_j fixed for j in held,
//   r = [√γ W_v (B u − τ); W^½ (u − u_p)]   (m + n residuals, J constant).
// Arrays: B column-major m×n; tau, demand_weight m; preferred, root_weight (W^½), lower, upper n.
struct LeastSquares {
  int axes = 0, actuators = 0;
  const double* B = nullptr;
  const double* tau = nullptr;
  const double* demand_weight = nullptr;
  double gamma = 0.0;
  const double* preferred = nullptr;
  const double* root_weight = nullptr;
  const double* lower = nullptr;
  const double* upper = nullptr;
  const int* held = nullptr;  // actuator indices, ascending
  int held_count = 0;
  // Ceres' stopping rules (CeresWlsOptions) and its iteration cap.
  double function_tolerance = 0.0, gradient_tolerance = 0.0, parameter_tolerance = 0.0;
  int max_iterations = 200;
};

struct Outcome {
  bool solved = false;     // Ceres ran (else message says why: out of memory, an exception)
  bool converged = false;  // its termination was CONVERGENCE
  int iterations = 0;
  char termination[32] = {};  // ceres::TerminationTypeToString
  char message[192] = {};     // Summary::message, or why it did not run
};

// Runs Ceres (Levenberg–Marquardt, dense QR) from u (n entries: the start, then the answer).
// Never throws.
FTALLOC_CERES_BRIDGE_API Outcome SolveBoundedLeastSquares(const LeastSquares& problem, double* u) noexcept;

}  // namespace ftalloc::ceres_bridge
