/* A plugin with one allocator, "c-redistributed-pseudo-inverse": what a team's own allocator
 * in C looks like to ftalloc (ftalloc/plugin.h). */
#include <stdio.h>
#include <stdlib.h>

#include "c_pseudo_inverse.h"

static void* create(void* context) {
  (void)context;
  return malloc(1); /* no state; an instance the host can tell apart */
}

static void destroy(void* instance) { free(instance); }

static int allocate(void* instance, const ftalloc_plugin_problem* problem, double* u, ftalloc_plugin_result* result) {
  (void)instance;
  const int status = c_redistributed_pseudo_inverse(problem, u, 1, &result->iterations);
  if (status == FTALLOC_BEST_EFFORT) snprintf(result->message, sizeof result->message, "demand not met");
  return status;
}

int ftalloc_plugin_register(int abi_version, ftalloc_plugin_host* host) {
  if (abi_version != FTALLOC_PLUGIN_ABI_VERSION) return FTALLOC_PLUGIN_ABI_VERSION;
  static const ftalloc_plugin_allocator allocator = {
      "c-redistributed-pseudo-inverse",
      "weighted pseudo-inverse, saturated actuators fixed and the rest re-solved (a C plugin)",
      {FTALLOC_HEURISTIC, 0, 1, 1e-9, 2.220446049250313e-16},
      NULL, create, destroy, allocate, NULL};
  host->add(host, &allocator);
  return FTALLOC_PLUGIN_ABI_VERSION;
}
