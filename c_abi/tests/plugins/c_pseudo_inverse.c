#include "c_pseudo_inverse.h"

#include <math.h>

enum { kMaxActuators = 64 };

/* Solves (M + δI)x = r by Cholesky, M m×m symmetric positive semi-definite (row-major), δ a
 * tiny multiple of its trace so that rank loss gives a least-norm-like step, not a failure. */
static int solve_spd(int m, double M[6][6], const double* r, double* x) {
  double L[6][6] = {{0}};
  double trace = 0.0;
  for (int i = 0; i < m; ++i) trace += M[i][i];
  const double delta = 1e-12 * (trace > 0.0 ? trace : 1.0);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j <= i; ++j) {
      double sum = M[i][j] + (i == j ? delta : 0.0);
      for (int k = 0; k < j; ++k) sum -= L[i][k] * L[j][k];
      if (i == j) {
        if (!(sum > 0.0)) return 0;
        L[i][i] = sqrt(sum);
      } else {
        L[i][j] = sum / L[j][j];
      }
    }
  }
  double y[6];
  for (int i = 0; i < m; ++i) {
    double sum = r[i];
    for (int k = 0; k < i; ++k) sum -= L[i][k] * y[k];
    y[i] = sum / L[i][i];
  }
  for (int i = m - 1; i >= 0; --i) {
    double sum = y[i];
    for (int k = i + 1; k < m; ++k) sum -= L[k][i] * x[k];
    x[i] = sum / L[i][i];
  }
  return 1;
}

static double entry(const ftalloc_plugin_problem* p, int i, int j) { return p->B[i + p->axes * j]; }

/* One pass: moves the movable actuators (movable[j]) to meet τ − B·u by the weighted least-norm
 * step. Returns 0 when the normal equations fail. */
static int pass(const ftalloc_plugin_problem* p, const unsigned char* movable, double* u) {
  const int m = p->axes, n = p->actuators;
  double residual[6], M[6][6] = {{0}}, y[6];
  for (int i = 0; i < m; ++i) {
    residual[i] = p->tau[i];
    for (int j = 0; j < n; ++j) residual[i] -= entry(p, i, j) * u[j];
  }
  for (int j = 0; j < n; ++j) {
    if (!movable[j]) continue;
    for (int i = 0; i < m; ++i)
      for (int k = 0; k < m; ++k) M[i][k] += entry(p, i, j) * p->inverse_weight[j] * entry(p, k, j);
  }
  if (!solve_spd(m, M, residual, y)) return 0;
  for (int j = 0; j < n; ++j) {
    if (!movable[j]) continue;
    double step = 0.0;
    for (int i = 0; i < m; ++i) step += entry(p, i, j) * y[i];
    u[j] += p->inverse_weight[j] * step;
  }
  return 1;
}

int c_redistributed_pseudo_inverse(const ftalloc_plugin_problem* p, double* u, int clip, int* passes) {
  const int m = p->axes, n = p->actuators;
  if (m > 6 || n > kMaxActuators) return FTALLOC_NUMERICAL_FAILURE;
  unsigned char movable[kMaxActuators];
  for (int j = 0; j < n; ++j) {
    movable[j] = p->free[j] && p->inverse_weight[j] > 0.0;
    u[j] = p->free[j] ? p->preferred[j] : 0.0;
  }
  *passes = 0;
  for (int k = 0; k < n; ++k) {
    ++*passes;
    if (!pass(p, movable, u)) return FTALLOC_NUMERICAL_FAILURE;
    int fixed = 0;
    for (int j = 0; j < n; ++j) {
      if (!movable[j]) continue;
      if (u[j] < p->lower[j] || u[j] > p->upper[j]) {
        if (clip) u[j] = u[j] < p->lower[j] ? p->lower[j] : p->upper[j];
        movable[j] = 0;
        ++fixed;
      }
    }
    if (fixed == 0) break;
  }
  double miss = 0.0, scale = 0.0;
  for (int i = 0; i < m; ++i) {
    double achieved = 0.0;
    for (int j = 0; j < n; ++j) achieved += entry(p, i, j) * u[j];
    miss = fmax(miss, fabs(achieved - p->tau[i]));
    scale = fmax(scale, fabs(p->tau[i]));
  }
  return miss <= 1e-9 * (1.0 + scale) ? FTALLOC_EXACT : FTALLOC_BEST_EFFORT;
}
