// The installed `property_suites` program: the test kit's suites on the plugin allocators of
// FTALLOC_PLUGINS (docs/testing-kit.md), the same library a test program links.
#include "ftalloc/testing.h"

int main(int argc, char** argv) { return ftalloc_testing_main(argc, argv, nullptr); }
