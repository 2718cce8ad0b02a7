/* ftalloc plugins: allocators in a shared library, loaded at run time by `ftalloc --plugin
 * libmine.so <command>` (or FTALLOC_PLUGINS), the benchmarks and ftalloc::LoadPlugin. Plain C,
 * so a plugin may be written in C, C++ or anything with a C ABI; it needs this header only.
 *
 * The library exports one function,
 *
 *   int ftalloc_plugin_register(int abi_version, ftalloc_plugin_host* host);
 *
 * which returns FTALLOC_PLUGIN_ABI_VERSION when it speaks the host's version (anything else is
 * refused) and calls host->add(host, &allocator) once per allocator it provides. The host
 * copies the description; the function pointers and `context` must outlive the process's use
 * of the library (static data is the usual choice).
 *
 * The host validates every problem and applies the faults before a plugin sees it (the plugin
 * gets the effective problem, as built-in allocators do) and checks every answer: a status out
 * of range, a command outside [lower, upper] or not finite is reported as the plugin's defect,
 * with the problem that triggered it, and the answer is replaced by a numerical failure; a
 * crash inside a plugin's call prints the allocator and its problem before the process dies.
 * docs/plugins.md has the whole contract. */
#ifndef FTALLOC_PLUGIN_H
#define FTALLOC_PLUGIN_H

#include "ftalloc/ftalloc.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FTALLOC_PLUGIN_ABI_VERSION 1

/* The problem as the host built it: validated, the faults applied. Removed actuators (failed
 * or stuck) have a zero column in B, bounds [0, 0], preferred 0, inverse_weight 0 and free 0;
 * the host writes their final command. Arrays are valid during the call only. */
typedef struct ftalloc_plugin_problem {
  int axes;                      /* m */
  int actuators;                 /* n */
  const double* B;               /* m×n column-major: B·diag(f) (or B, weight-only faults) */
  const double* tau;             /* m: τ less the stuck actuators' contribution */
  const double* lower;           /* n: this cycle's box (ranges and rate limits applied) */
  const double* upper;           /* n */
  const double* preferred;       /* n: u_p */
  const double* inverse_weight;  /* n: diag(W⁻¹), W = W_u²·diag(exp(1/f − 1)); 0 when removed */
  const double* demand_weight;   /* m: diag(W_v) */
  double gamma;                  /* γ */
  const unsigned char* free;     /* n: 1 where the allocator may move the actuator */
  /* m: what FTALLOC_EXACT is judged against: w_v,i·|(Bu − τ)_i| ≤ traits.demand_tolerance ·
   * axis_force_scale_i · max w_v on every axis; |τ_i| + Σ_j |b_ij|·max(|u̲_j|, |ū_j|) over the
   * vehicle's position bounds, stuck actuators included, so not computable from the rest. */
  const double* axis_force_scale;
} ftalloc_plugin_problem;

/* What a plugin's allocate writes besides u. The host zeroes it before each call. */
typedef struct ftalloc_plugin_result {
  int iterations;     /* allocator-specific work count */
  char message[192];  /* optional, NUL-terminated */
} ftalloc_plugin_result;

/* One allocator. `create` returns an instance (NULL: out of memory), called once per
 * allocator object the host makes; `allocate` writes u (n entries) within [lower, upper] and
 * returns an ftalloc_status (FTALLOC_EXACT, FTALLOC_BEST_EFFORT, FTALLOC_MAX_ITERATIONS or
 * FTALLOC_NUMERICAL_FAILURE, whose u is not read: the host sends u_p clamped into the box);
 * `reset` (may be NULL) forgets warm-start state. */
typedef struct ftalloc_plugin_allocator {
  const char* name;     /* unique among all allocators; lower-case words joined by '-' */
  const char* summary;  /* one line for `ftalloc list` */
  ftalloc_traits traits;
  void* context;        /* handed to create */
  void* (*create)(void* context);
  void (*destroy)(void* instance);
  int (*allocate)(void* instance, const ftalloc_plugin_problem* problem, double* u, ftalloc_plugin_result* result);
  void (*reset)(void* instance);
} ftalloc_plugin_allocator;

typedef struct ftalloc_plugin_host ftalloc_plugin_host;
struct ftalloc_plugin_host {
  /* Registers one allocator; returns 1, or 0 when refused (a name taken, a NULL function). */
  int (*add)(ftalloc_plugin_host* host, const ftalloc_plugin_allocator* allocator);
  void* state; /* the host's */
};

typedef int (*ftalloc_plugin_register_fn)(int abi_version, ftalloc_plugin_host* host);

#ifdef __cplusplus
}
#endif

#endif /* FTALLOC_PLUGIN_H */
