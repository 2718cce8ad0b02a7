/* A user's test program in C: its allocator (c_abi/tests/plugins/redistributed_plugin.c,
 * linked in) judged by ftalloc's property suites through ftalloc::testing alone. */
#include "ftalloc/testing.h"

int ftalloc_plugin_register(int abi_version, ftalloc_plugin_host* host); /* redistributed_plugin.c */

int main(int argc, char** argv) { return ftalloc_testing_main(argc, argv, ftalloc_plugin_register); }
