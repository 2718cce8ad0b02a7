/* ftalloc's property suites in your own test program: find_package(ftalloc COMPONENTS testing)
 * and link ftalloc::testing. Your allocators enter through the plugin ABI (ftalloc/plugin.h),
 * as a registration function linked into the program rather than a library loaded at run time:
 *
 *   int main(int argc, char** argv) { return ftalloc_testing_main(argc, argv, my_register); }
 *
 * Plain C; the suites, their generators, the long-double oracle and GoogleTest stay inside the
 * library, so the program needs no other dependency. docs/testing-kit.md has the whole kit. */
#ifndef FTALLOC_TESTING_H
#define FTALLOC_TESTING_H

#include "ftalloc/plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Registers the allocators `register_allocators` adds (NULL: none) and those of FTALLOC_PLUGINS,
 * then runs the property suites on them — every allocator registered here, or the ones
 * FTALLOC_TEST_ALLOCATORS names (comma-separated, built-in ones allowed). Their traits decide
 * which properties apply. FTALLOC_TEST_SUITES picks suites (comma-separated: conformance,
 * metamorphic, warm_start, weight, exact; default all); argv takes GoogleTest's flags, which
 * win (--gtest_filter, --gtest_list_tests). RC_PARAMS="max_success=N seed=S" sets the cases (default 100, a random seed).
 * A failing case is shrunk, printed and written as kept-case JSON to $FTALLOC_REGRESSION_DIR
 * (default ./ftalloc_counterexamples), replayable with `ftalloc solve`.
 * Returns 0 when every property holds, 1 when one fails, 2 when the allocators cannot be
 * registered or selected (the reason on stderr). Once per process (GoogleTest's rule).
 *
 * `<program> --replay FILE` instead solves a kept counterexample with the same allocators and
 * prints each answer as solution JSON: 0, or 3 when one answered out of the plugin contract
 * (a command outside its bounds, NaN; the defect and its problem printed). */
int ftalloc_testing_main(int argc, char** argv, ftalloc_plugin_register_fn register_allocators);

#ifdef __cplusplus
}
#endif

#endif /* FTALLOC_TESTING_H */
