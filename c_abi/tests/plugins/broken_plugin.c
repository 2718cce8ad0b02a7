/* A plugin whose allocators break the contract on purpose, for the tests that the host and the
 * test kit catch them: "broken-leaves-bounds" does not clip its last pass when an actuator has
 * failed; "broken-nan" returns NaN when τ₀ > 0.5; "broken-crash" dereferences NULL when an
 * actuator has failed. Without a failed actuator (or with τ₀ ≤ 0.5) they answer correctly. */
#include <math.h>
#include <stdlib.h>

#include "c_pseudo_inverse.h"

static int any_removed(const ftalloc_plugin_problem* p) {
  for (int j = 0; j < p->actuators; ++j)
    if (!p->free[j]) return 1;
  return 0;
}

static void* create(void* context) {
  (void)context;
  return malloc(1);
}

static void destroy(void* instance) { free(instance); }

static int leaves_bounds(void* instance, const ftalloc_plugin_problem* p, double* u, ftalloc_plugin_result* r) {
  (void)instance;
  return c_redistributed_pseudo_inverse(p, u, !any_removed(p), &r->iterations);
}

static int returns_nan(void* instance, const ftalloc_plugin_problem* p, double* u, ftalloc_plugin_result* r) {
  (void)instance;
  const int status = c_redistributed_pseudo_inverse(p, u, 1, &r->iterations);
  if (p->tau[0] > 0.5) u[0] = nan("");
  return status;
}

static int crashes(void* instance, const ftalloc_plugin_problem* p, double* u, ftalloc_plugin_result* r) {
  (void)instance;
  if (any_removed(p)) {
    volatile double* nowhere = NULL;
    u[0] = *nowhere;
  }
  return c_redistributed_pseudo_inverse(p, u, 1, &r->iterations);
}

int ftalloc_plugin_register(int abi_version, ftalloc_plugin_host* host) {
  if (abi_version != FTALLOC_PLUGIN_ABI_VERSION) return FTALLOC_PLUGIN_ABI_VERSION;
  static const ftalloc_traits traits = {FTALLOC_HEURISTIC, 0, 1, 1e-9, 2.220446049250313e-16};
  static const ftalloc_plugin_allocator allocators[] = {
      {"broken-leaves-bounds", "leaves its bounds when an actuator has failed", traits, NULL, create, destroy,
       leaves_bounds, NULL},
      {"broken-nan", "returns NaN when tau[0] > 0.5", traits, NULL, create, destroy, returns_nan, NULL},
      {"broken-crash", "crashes when an actuator has failed", traits, NULL, create, destroy, crashes, NULL},
  };
  for (int k = 0; k < 3; ++k) host->add(host, &allocators[k]);
  return FTALLOC_PLUGIN_ABI_VERSION;
}
