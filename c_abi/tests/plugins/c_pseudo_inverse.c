#include "c_pseudo_inverse.h"

#include <math.h>

enum { kMaxActuators = 64 };

/* Solves Mx = r by Cholesky, M m×m symmetric positive semi-definite with unit diagonal (or a
 * zero row): a pivot below 1e-10 (a direction the movable actuators cannot produce apart from
 * the others, to rounding) is dropped, its x component 0, so that rank loss gives a bounded step
 * instead of one of size 1/rounding. */
static void solve_psd(int m, double M[6][6], const double* r, double* x) {
  double L[6][6] = {{0}};
  int kept[6];
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j <= i; ++j) {
      double sum = M[i][j];
      for (int k = 0; k < j; ++k) sum -= L[i][k] * L[j][k];
      if (i == j) {
        kept[i] = sum > 1e-10;
        L[i][i] = kept[i] ? sqrt(sum) : 0.0;
      } else {
        L[i][j] = kept[j] ? sum / L[j][j] : 0.0;
      }
    }
  }
  double y[6];
  for (int i = 0; i < m; ++i) {
    double sum = r[i];
    for (int k = 0; k < i; ++k) sum -= L[i][k] * y[k];
    y[i] = kept[i] ? sum / L[i][i] : 0.0;
  }
  for (int i = m - 1; i >= 0; --i) {
    double sum = y[i];
    for (int k = i + 1; k < m; ++k) sum -= L[k][i] * x[k];
    x[i] = kept[i] ? sum / L[i][i] : 0.0;
  }
}

static double entry(const ftalloc_plugin_problem* p, int i, int j) { return p->B[i + p->axes * j]; }

/* One pass: moves the movable actuators (movable[j]) to meet r = τ − B·u by the weighted
 * least-norm step, step_j = w_j·B_jᵀx with Mx = r, M = B_F W⁻¹ B_Fᵀ. M is scaled to unit
 * diagonal, S M S y = S r with S = diag(1/√M_ii), x = S y: the rank decision is then relative
 * to what each axis can get, so an axis only a nearly failed actuator (w_j ~ 1e-14) reaches is
 * not dropped, and w_j·s_i·|b_ij| ≤ √w_j keeps the step finite however small the weights.
 * Returns 0 when the step is not finite. */
static int pass(const ftalloc_plugin_problem* p, const unsigned char* movable, double* u) {
  const int m = p->axes, n = p->actuators;
  double residual[6], M[6][6] = {{0}}, scale[6], y[6];
  for (int i = 0; i < m; ++i) {
    residual[i] = p->tau[i];
    for (int j = 0; j < n; ++j) residual[i] -= entry(p, i, j) * u[j];
  }
  for (int j = 0; j < n; ++j) {
    if (!movable[j]) continue;
    for (int i = 0; i < m; ++i)
      for (int k = 0; k < m; ++k) M[i][k] += entry(p, i, j) * p->inverse_weight[j] * entry(p, k, j);
  }
  for (int i = 0; i < m; ++i) scale[i] = M[i][i] > 0.0 && isfinite(M[i][i]) ? 1.0 / sqrt(M[i][i]) : 0.0;
  for (int i = 0; i < m; ++i) {
    for (int k = 0; k < m; ++k) M[i][k] = M[i][k] * scale[i] * scale[k]; /* left to right: no inf·0 */
    residual[i] *= scale[i];
  }
  solve_psd(m, M, residual, y);
  for (int j = 0; j < n; ++j) {
    if (!movable[j]) continue;
    double step = 0.0;
    for (int i = 0; i < m; ++i) step += (p->inverse_weight[j] * scale[i]) * entry(p, i, j) * y[i];
    u[j] += step;
    if (!isfinite(u[j])) return 0;
  }
  return 1;
}

int c_redistributed_pseudo_inverse(const ftalloc_plugin_problem* p, double* u, int clip, int* passes) {
  const int m = p->axes, n = p->actuators;
  if (m > 6 || n > kMaxActuators) return FTALLOC_NUMERICAL_FAILURE;
  unsigned char movable[kMaxActuators];
  for (int j = 0; j < n; ++j) {
    /* The first pass from u_p itself, eq. 37's least-norm step (u_p may lie outside the box;
     * the fixing below brings it in). An actuator that cannot move stays at u_p clamped into
     * the box — removed, u̲ = ū, or an inverse weight below the normal range (f < 0.0014:
     * subnormal arithmetic in M would leave it no precision to factor). */
    movable[j] = p->free[j] && isnormal(p->inverse_weight[j]) && p->lower[j] < p->upper[j];
    u[j] = movable[j] ? p->preferred[j] : fmin(fmax(p->preferred[j], p->lower[j]), p->upper[j]);
  }
  *passes = 0;
  for (int k = 0; k < n; ++k) {
    ++*passes;
    if (!pass(p, movable, u)) return FTALLOC_NUMERICAL_FAILURE;
    /* Fixed at a bound: the actuators the step took past it by more than rounding (1e-12 of the
     * range), so that the order of the actuators cannot change which are fixed. */
    int fixed = 0;
    for (int j = 0; j < n; ++j) {
      if (!movable[j]) continue;
      const double slack = 1e-12 * (p->upper[j] - p->lower[j]);
      if (u[j] < p->lower[j] - slack || u[j] > p->upper[j] + slack) {
        movable[j] = 0;
        ++fixed;
      }
      if (clip) u[j] = fmin(fmax(u[j], p->lower[j]), p->upper[j]);
    }
    if (fixed == 0) break;
  }
  /* Exact when every axis meets τ within 1e-9 of what its own terms can reach (mixed units:
   * a row of B 1e12 times another is judged on its own scale). */
  for (int i = 0; i < m; ++i) {
    double achieved = 0.0, reach = fabs(p->tau[i]);
    for (int j = 0; j < n; ++j) {
      achieved += entry(p, i, j) * u[j];
      reach += fabs(entry(p, i, j)) * fmax(fabs(p->lower[j]), fabs(p->upper[j]));
    }
    if (!(fabs(achieved - p->tau[i]) <= 1e-9 * reach)) return FTALLOC_BEST_EFFORT;
  }
  return FTALLOC_EXACT;
}
