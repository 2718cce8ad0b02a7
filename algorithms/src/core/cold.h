// FTALLOC_COLD marks what runs once per allocator or per problem size, never per cycle:
// construction, sizing and destruction. GCC and Clang optimise such a function for size and
// place it apart from the per-cycle code. At -O3 each of them would inline the code of every
// member it builds or frees: on a Cortex-M that was a fifth of an active set's flash
// (embedded/README.md, "The deployment table").
#pragma once

#define FTALLOC_COLD [[gnu::cold]]
