/* ftalloc's C interface: any registered allocator from C99 or from C++ without Eigen.
 *
 * Create an allocator by name for m axes and n actuators, set the vehicle once, then allocate
 * one demand per cycle, announcing changes of B or health as they happen. Creation sizes every
 * buffer (it runs the allocator once on a probe problem); after it, an allocation-free allocator
 * (ftalloc_allocation_free) touches the heap no more. No function throws or aborts: a refused
 * input returns its refusal and leaves the vehicle and any warm-start state as they were, and
 * ftalloc_message names the field. Notation: B is m×n, column-major (entry (i, j) at
 * B[i + m·j]); τ has m entries, u and the bounds n. docs/c-abi.md has the whole contract. */
#ifndef FTALLOC_FTALLOC_H
#define FTALLOC_FTALLOC_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FTALLOC_MAX_AXES 6 /* a generalized force has at most six axes (X Y Z K M N) */

typedef enum ftalloc_status {
  FTALLOC_NOT_RUN = 0,           /* no demand allocated yet */
  FTALLOC_EXACT = 1,             /* B·u = τ within the allocator's tolerance */
  FTALLOC_BEST_EFFORT = 2,       /* τ unattainable (or not met by a heuristic); u is feasible */
  FTALLOC_MAX_ITERATIONS = 3,    /* iteration cap reached; u is the best feasible iterate */
  FTALLOC_INVALID_INPUT = 4,     /* refused; ftalloc_message names the field; u unchanged */
  FTALLOC_NUMERICAL_FAILURE = 5  /* an internal computation failed */
} ftalloc_status;

typedef enum ftalloc_fault_model {
  FTALLOC_EFFECTIVENESS_AWARE = 0, /* weights w = exp(1/f − 1) and B·diag(f) */
  FTALLOC_WEIGHT_ONLY = 1          /* the paper's model: the weights alone, B nominal */
} ftalloc_fault_model;

typedef enum ftalloc_problem_class {
  FTALLOC_MIN_NORM = 0,  /* min (u−u_p)ᵀW(u−u_p) s.t. Bu = τ, u̲ ≤ u ≤ ū */
  FTALLOC_WLS = 1,       /* min (u−u_p)ᵀW(u−u_p) + γ‖W_v(Bu−τ)‖² s.t. u̲ ≤ u ≤ ū */
  FTALLOC_SLS = 2,       /* min ‖W_v(Bu−τ)‖ over the box, then least effort among the minimisers */
  FTALLOC_HEURISTIC = 3  /* no optimality claim */
} ftalloc_problem_class;

/* One actuator's health: f ∈ [0, 1] the fraction of its effect left (0: failed), range ∈ (0, 1]
 * the usable fraction of its command range, and, when stuck is non-zero, the command it is
 * stuck at. ftalloc_healthy() is {1, 1, 0, 0}. */
typedef struct ftalloc_health {
  double effectiveness;
  double range;
  int stuck;
  double stuck_value;
} ftalloc_health;

/* The vehicle: everything but the demand. Pointers are read during the call only. NULL for
 * an optional array means its default. ftalloc_vehicle_init fills the defaults. */
typedef struct ftalloc_vehicle {
  int axes;                       /* m, 1 … FTALLOC_MAX_AXES: as created */
  int actuators;                  /* n: as created */
  const double* B;                /* m×n column-major, generalized force per unit command */
  const double* lower;            /* n, u̲ */
  const double* upper;            /* n, ū */
  const double* preferred;        /* n, u_p; NULL: 0 */
  const double* actuator_weight;  /* n, diag(W_u) > 0; NULL: 1 */
  const double* demand_weight;    /* m, diag(W_v) > 0; NULL: 1 */
  double gamma;                   /* γ > 0, the WLS priority of the demand over effort */
  const ftalloc_health* health;   /* n; NULL: all healthy */
  ftalloc_fault_model fault_model;
  /* Rate limits (NULL: none): this cycle's box is [max(u̲, u(k−1) − ρΔt), min(ū, u(k−1) + ρΔt)],
   * and every ftalloc_allocate then takes u(k−1). */
  const double* rate_limit;       /* n, ρ ≥ 0 in command units per second */
  double cycle_time;              /* Δt > 0 in seconds, with rate_limit */
} ftalloc_vehicle;

/* Options of ftalloc_create; NULL means the allocator's defaults. */
typedef struct ftalloc_options {
  const int* axis_priority;  /* m priority levels, lower met first (prioritized allocators); NULL: default */
  int axis_priority_count;   /* 0, or m */
} ftalloc_options;

/* What an allocator solves and promises (C++: ftalloc::AllocatorTraits). */
typedef struct ftalloc_traits {
  ftalloc_problem_class solves;
  int warm_start;           /* keeps state between calls; ftalloc_reset forgets it */
  int allocation_free;      /* no heap allocation after ftalloc_create */
  double demand_tolerance;  /* FTALLOC_EXACT: w_v,i·|(Bu − τ)_i| ≤ this · the axis's force scale */
  double epsilon;           /* machine epsilon of the allocator's scalar type */
} ftalloc_traits;

typedef struct ftalloc_allocator ftalloc_allocator;

/* The registered allocators (the built-ins and any loaded plugin's), by index 0 … count − 1. */
int ftalloc_allocator_count(void);
const char* ftalloc_allocator_name(int index);     /* NULL when out of range */
const char* ftalloc_allocator_summary(int index);  /* NULL when out of range */
/* 1 and *traits filled when `name` is registered; 0 otherwise. */
int ftalloc_allocator_traits(const char* name, ftalloc_traits* traits);

/* Loads the plugin library at `path` (ftalloc/plugin.h) and registers its allocators: 1, or 0
 * with the reason in `error` (the library, its ABI version or a description refused). */
int ftalloc_load_plugin(const char* path, char* error, size_t error_size);

/* "exact", "best-effort", "max-iterations", "invalid-input", "numerical-failure", "not-run". */
const char* ftalloc_status_name(ftalloc_status status);

/* Healthy actuator, and a vehicle of m axes and n actuators with every default: γ = 1e6, no
 * arrays (B, lower and upper must then be set), effectiveness-aware faults, no rate limits. */
ftalloc_health ftalloc_healthy(void);
void ftalloc_vehicle_init(ftalloc_vehicle* vehicle, int axes, int actuators);

/* A new allocator, or NULL with the reason in `error` (up to error_size bytes, NUL-terminated;
 * error may be NULL): unknown name, sizes out of range, bad options, out of memory. */
ftalloc_allocator* ftalloc_create(const char* name, int axes, int actuators,
                                  const ftalloc_options* options, char* error, size_t error_size);
void ftalloc_destroy(ftalloc_allocator* allocator); /* NULL is allowed */

/* The vehicle, and its announced changes. Each returns 1 when accepted, 0 when refused
 * (ftalloc_status then returns FTALLOC_INVALID_INPUT and ftalloc_message names the field). */
int ftalloc_set_vehicle(ftalloc_allocator* allocator, const ftalloc_vehicle* vehicle);
int ftalloc_set_effectiveness(ftalloc_allocator* allocator, const double* B);       /* m×n */
int ftalloc_set_health(ftalloc_allocator* allocator, const ftalloc_health* health); /* n */

/* One cycle: τ (m entries) and, when the vehicle has rate limits, u(k−1) (n entries; NULL
 * otherwise). Returns the status; the answer stays readable until the next call. */
ftalloc_status ftalloc_allocate(ftalloc_allocator* allocator, const double* tau,
                                const double* previous_command);

/* The last call's results. The pointers belong to the allocator and stay valid until its next
 * call; before the first allocation u and τ_achieved read 0. */
ftalloc_status ftalloc_status_of(const ftalloc_allocator* allocator);
const double* ftalloc_command(const ftalloc_allocator* allocator);       /* u, n */
const double* ftalloc_tau_achieved(const ftalloc_allocator* allocator);  /* Bu under the faults, m */
int ftalloc_iterations(const ftalloc_allocator* allocator);
const char* ftalloc_message(const ftalloc_allocator* allocator);         /* "" when none */
int ftalloc_axes(const ftalloc_allocator* allocator);
int ftalloc_actuators(const ftalloc_allocator* allocator);

/* Forgets warm-start state; the vehicle stays. */
void ftalloc_reset(ftalloc_allocator* allocator);

#ifdef __cplusplus
}
#endif

#endif /* FTALLOC_FTALLOC_H */
