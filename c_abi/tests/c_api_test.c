/* The C interface from a C99 program, as a C code base uses it: by name, plain arrays, no
 * Eigen. Counts the heap with glibc's __libc_* functions interposed (not under a sanitizer)
 * to show that nothing after ftalloc_create allocates. Exit status 0 when every check holds. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ftalloc/ftalloc.h"

#ifdef FTALLOC_COUNT_HEAP
extern void* __libc_malloc(size_t size);
extern void* __libc_calloc(size_t count, size_t size);
extern void* __libc_realloc(void* block, size_t size);
extern void* __libc_memalign(size_t alignment, size_t size);
static volatile long heap_allocations;
void* malloc(size_t size) { ++heap_allocations; return __libc_malloc(size); }
void* calloc(size_t count, size_t size) { ++heap_allocations; return __libc_calloc(count, size); }
void* realloc(void* block, size_t size) { ++heap_allocations; return __libc_realloc(block, size); }
void* memalign(size_t alignment, size_t size) { ++heap_allocations; return __libc_memalign(alignment, size); }
void* aligned_alloc(size_t alignment, size_t size) { ++heap_allocations; return __libc_memalign(alignment, size); }
int posix_memalign(void** block, size_t alignment, size_t size) {
  ++heap_allocations;
  *block = __libc_memalign(alignment, size);
  return *block == NULL ? 12 /* ENOMEM */ : 0;
}
#endif

static int failures;
#define CHECK(condition, ...)                                            \
  do {                                                                   \
    if (!(condition)) {                                                  \
      ++failures;                                                        \
      fprintf(stderr, "%s:%d: %s failed: ", __FILE__, __LINE__, #condition); \
      fprintf(stderr, __VA_ARGS__);                                      \
      fprintf(stderr, "\n");                                             \
    }                                                                    \
  } while (0)

enum { M = 6, N = 8 };

/* B ∈ [−1, 1]^(M×N), column-major, from a linear congruential sequence. */
static void fill_effectiveness(double* B, unsigned seed) {
  for (int k = 0; k < M * N; ++k) {
    seed = seed * 1664525u + 1013904223u;
    B[k] = 2.0 * (seed >> 8) / (double)(1u << 24) - 1.0;
  }
}

static void product(const double* B, const double* u, double* tau) {
  for (int i = 0; i < M; ++i) {
    tau[i] = 0.0;
    for (int j = 0; j < N; ++j) tau[i] += B[i + M * j] * u[j];
  }
}

static double largest_miss(const double* B, const double* u, const double* tau) {
  double achieved[M], miss = 0.0;
  product(B, u, achieved);
  for (int i = 0; i < M; ++i) miss = fmax(miss, fabs(achieved[i] - tau[i]));
  return miss;
}

static int within(const double* u, const double* lower, const double* upper) {
  for (int j = 0; j < N; ++j)
    if (!(u[j] >= lower[j] && u[j] <= upper[j])) return 0;
  return 1;
}

static void test_registry(void) {
  int found = 0;
  for (int k = 0; k < ftalloc_allocator_count(); ++k)
    if (strcmp(ftalloc_allocator_name(k), "active-set-wls") == 0) found = 1;
  CHECK(found, "active-set-wls is not among %d allocators", ftalloc_allocator_count());
  CHECK(ftalloc_allocator_name(-1) == NULL && ftalloc_allocator_name(ftalloc_allocator_count()) == NULL, "names out of range");
  ftalloc_traits traits;
  CHECK(ftalloc_allocator_traits("active-set-wls", &traits) == 1 && traits.solves == FTALLOC_WLS &&
            traits.allocation_free == 1, "active-set-wls's traits");
  CHECK(ftalloc_allocator_traits("no-such-allocator", &traits) == 0, "traits of an unknown name");
  CHECK(strcmp(ftalloc_status_name(FTALLOC_BEST_EFFORT), "best-effort") == 0, "status name");
}

static void test_creation_refusals(void) {
  char error[160];
  CHECK(ftalloc_create("no-such-allocator", M, N, NULL, error, sizeof error) == NULL &&
            strstr(error, "unknown allocator 'no-such-allocator'") != NULL, "%s", error);
  CHECK(ftalloc_create("active-set-wls", 7, N, NULL, error, sizeof error) == NULL && strstr(error, "sizes") != NULL,
        "%s", error);
  CHECK(ftalloc_create("active-set-wls", M, 0, NULL, error, sizeof error) == NULL, "%s", error);
  const int priority[M] = {0, 0, 0, 1, 1, 1};
  ftalloc_options options = {priority, 3};
  CHECK(ftalloc_create("prioritized-allocation", M, N, &options, error, sizeof error) == NULL &&
            strstr(error, "axis_priority") != NULL, "%s", error);
  options.axis_priority_count = M;
  CHECK(ftalloc_create("active-set-wls", M, N, &options, error, sizeof error) == NULL &&
            strstr(error, "takes no axis priorities") != NULL, "%s", error);
  ftalloc_allocator* prioritized = ftalloc_create("prioritized-allocation", M, N, &options, error, sizeof error);
  CHECK(prioritized != NULL && error[0] == '\0', "%s", error);
  ftalloc_destroy(prioritized);
  ftalloc_destroy(NULL);
}

/* One allocator through a vehicle, attainable and unattainable demands, a failure announced,
 * a new B announced, rate limits; refused inputs in between change nothing. */
static void test_cycles(const char* name) {
  char error[160];
  ftalloc_allocator* a = ftalloc_create(name, M, N, NULL, error, sizeof error);
  CHECK(a != NULL, "%s: %s", name, error);
  if (a == NULL) return;
  ftalloc_traits traits;
  ftalloc_allocator_traits(name, &traits);
  double B[M * N], lower[N], upper[N], u0[N], tau[M], far[M], previous[N], rate[N];
  fill_effectiveness(B, 7u);
  for (int j = 0; j < N; ++j) {
    lower[j] = -1.0;
    upper[j] = 1.0;
    u0[j] = 0.4 * sin(1.0 + j);
    previous[j] = 0.0;
    rate[j] = 20.0;
  }
  product(B, u0, tau);
  for (int i = 0; i < M; ++i) far[i] = 50.0 * (i % 2 == 0 ? 1.0 : -1.0);
  ftalloc_vehicle vehicle;
  ftalloc_vehicle_init(&vehicle, M, N);
  vehicle.B = B;
  vehicle.lower = lower;
  vehicle.upper = upper;
  ftalloc_health health[N];
  for (int j = 0; j < N; ++j) health[j] = ftalloc_healthy();
  double kept[N];
  int sound = 1;

#ifdef FTALLOC_COUNT_HEAP
  const long heap_before = heap_allocations;
#endif
  CHECK(ftalloc_allocate(a, tau, NULL) == FTALLOC_INVALID_INPUT && strstr(ftalloc_message(a), "no vehicle") != NULL,
        "%s: %s", name, ftalloc_message(a));
  sound &= ftalloc_set_vehicle(a, &vehicle);
  for (int cycle = 0; cycle < 50; ++cycle) {
    const ftalloc_status status = ftalloc_allocate(a, cycle % 5 == 4 ? far : tau, NULL);
    sound &= status == FTALLOC_EXACT || status == FTALLOC_BEST_EFFORT;
    sound &= within(ftalloc_command(a), lower, upper);
  }
  ftalloc_allocate(a, tau, NULL);
  const ftalloc_status healthy_status = ftalloc_status_of(a);
  const double healthy_miss = largest_miss(B, ftalloc_command(a), tau);
  memcpy(kept, ftalloc_command(a), sizeof kept);
  /* Refused: NaN in τ, lower > upper, a NULL B, a wrong size. */
  double bad_tau[M];
  memcpy(bad_tau, tau, sizeof bad_tau);
  bad_tau[2] = NAN;
  const ftalloc_status nan_status = ftalloc_allocate(a, bad_tau, NULL);
  const int nan_named = strstr(ftalloc_message(a), "tau") != NULL;
  const int unchanged = memcmp(kept, ftalloc_command(a), sizeof kept) == 0;
  lower[3] = 2.0;
  const int inverted = ftalloc_set_vehicle(a, &vehicle);
  const int inverted_named = strstr(ftalloc_message(a), "lower") != NULL || strstr(ftalloc_message(a), "upper") != NULL;
  lower[3] = -1.0;
  vehicle.B = NULL;
  const int null_b = ftalloc_set_vehicle(a, &vehicle);
  vehicle.B = B;
  vehicle.actuators = N - 1;
  const int resized = ftalloc_set_vehicle(a, &vehicle);
  vehicle.actuators = N;
  /* The vehicle before the refusals still answers (a cold allocator: the same command). */
  ftalloc_allocate(a, tau, NULL);
  const int same_again = traits.warm_start || memcmp(kept, ftalloc_command(a), sizeof kept) == 0;
  /* Actuator 2 fails, announced; then B halves, announced. */
  health[2].effectiveness = 0.0;
  sound &= ftalloc_set_health(a, health);
  ftalloc_allocate(a, tau, NULL);
  const double failed_command = ftalloc_command(a)[2];
  sound &= within(ftalloc_command(a), lower, upper);
  double half[M * N];
  for (int k = 0; k < M * N; ++k) half[k] = 0.5 * B[k];
  sound &= ftalloc_set_effectiveness(a, half);
  ftalloc_allocate(a, tau, NULL);
  sound &= within(ftalloc_command(a), lower, upper);
  /* Rate limits: every cycle moves at most ρΔt from the last command. */
  health[2].effectiveness = 1.0;
  vehicle.rate_limit = rate;
  vehicle.cycle_time = 0.01;
  sound &= ftalloc_set_vehicle(a, &vehicle);
  int rate_kept = 1;
  for (int cycle = 0; cycle < 20; ++cycle) {
    ftalloc_allocate(a, far, previous);
    for (int j = 0; j < N; ++j) {
      rate_kept &= fabs(ftalloc_command(a)[j] - previous[j]) <= rate[j] * 0.01 * (1 + 1e-12);
      previous[j] = ftalloc_command(a)[j];
    }
  }
  const ftalloc_status no_previous = ftalloc_allocate(a, far, NULL);
#ifdef FTALLOC_COUNT_HEAP
  const long heap_used = heap_allocations - heap_before;
  CHECK(!traits.allocation_free || heap_used == 0, "%s: %ld heap allocations after ftalloc_create", name, heap_used);
#endif
  CHECK(sound, "%s: a call was refused or a command left its bounds: %s", name, ftalloc_message(a));
  CHECK(healthy_status == FTALLOC_EXACT || traits.solves == FTALLOC_HEURISTIC, "%s: %s", name,
        ftalloc_status_name(healthy_status));
  CHECK(healthy_status != FTALLOC_EXACT || healthy_miss < 1e-6, "%s: exact, but misses τ by %g", name, healthy_miss);
  CHECK(nan_status == FTALLOC_INVALID_INPUT && nan_named && unchanged, "%s: NaN in tau", name);
  CHECK(!inverted && inverted_named, "%s: lower > upper accepted", name);
  CHECK(!null_b && !resized, "%s: a NULL B or another size accepted", name);
  CHECK(same_again, "%s: a refused vehicle changed the answer", name);
  CHECK(failed_command == 0.0, "%s: the failed actuator is commanded %g", name, failed_command);
  CHECK(rate_kept, "%s: a command moved faster than its rate limit", name);
  CHECK(no_previous == FTALLOC_INVALID_INPUT, "%s: a rate-limited cycle without u(k-1) was accepted", name);
  ftalloc_destroy(a);
}

int main(int argc, char** argv) {
  test_registry();
  test_creation_refusals();
  const int builtin = ftalloc_allocator_count();
  for (int k = 0; k < builtin; ++k) test_cycles(ftalloc_allocator_name(k));
  if (argc > 1) { /* a plugin's path: its allocators through the same calls */
    char error[256];
    CHECK(ftalloc_load_plugin(argv[1], error, sizeof error) == 1, "%s", error);
    test_cycles("c-redistributed-pseudo-inverse");
    CHECK(ftalloc_load_plugin("/nonexistent/libnothing.so", error, sizeof error) == 0 &&
              strstr(error, "libnothing") != NULL, "%s", error);
  }
  if (failures == 0) printf("c_api_test: every check passed\n");
  return failures == 0 ? 0 : 1;
}
