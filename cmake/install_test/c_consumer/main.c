/* A C program of the installed package: one allocation with active-set-wls, an actuator
 * failure announced, and, when a plugin's path is given, its allocator. Exits 0 when the
 * answers are right. */
#include <math.h>
#include <stdio.h>

#include "ftalloc/ftalloc.h"

static int allocate_with(const char* name) {
  enum { M = 3, N = 4 };
  const double B[M * N] = {1, 0, 0.2, 0.5, 1, -0.1, -0.3, 0.4, 1, 0.2, -0.6, 0.3}; /* column-major */
  const double lower[N] = {-1, -1, -1, -1}, upper[N] = {1, 1, 1, 1}, tau[M] = {0.3, -0.2, 0.4};
  char error[160];
  ftalloc_allocator* a = ftalloc_create(name, M, N, NULL, error, sizeof error);
  if (a == NULL) return fprintf(stderr, "c_consumer: %s\n", error), 1;
  ftalloc_vehicle vehicle;
  ftalloc_vehicle_init(&vehicle, M, N);
  vehicle.B = B;
  vehicle.lower = lower;
  vehicle.upper = upper;
  int ok = ftalloc_set_vehicle(a, &vehicle) && ftalloc_allocate(a, tau, NULL) == FTALLOC_EXACT;
  for (int i = 0; i < M; ++i) ok = ok && fabs(ftalloc_tau_achieved(a)[i] - tau[i]) < 1e-5;
  ftalloc_health health[N];
  for (int j = 0; j < N; ++j) health[j] = ftalloc_healthy();
  health[1].effectiveness = 0.0;
  ok = ok && ftalloc_set_health(a, health) && ftalloc_allocate(a, tau, NULL) != FTALLOC_INVALID_INPUT &&
       ftalloc_command(a)[1] == 0.0;
  printf("c_consumer: %s: %s, u = [%g %g %g %g]\n", name, ftalloc_status_name(ftalloc_status_of(a)),
         ftalloc_command(a)[0], ftalloc_command(a)[1], ftalloc_command(a)[2], ftalloc_command(a)[3]);
  if (!ok) fprintf(stderr, "c_consumer: %s: wrong answer: %s\n", name, ftalloc_message(a));
  ftalloc_destroy(a);
  return ok ? 0 : 1;
}

int main(int argc, char** argv) {
  int failures = allocate_with("active-set-wls");
  if (argc > 1) {
    char error[256];
    if (!ftalloc_load_plugin(argv[1], error, sizeof error)) return fprintf(stderr, "c_consumer: %s\n", error), 1;
    failures += allocate_with("c-redistributed-pseudo-inverse");
  }
  return failures == 0 ? 0 : 1;
}
