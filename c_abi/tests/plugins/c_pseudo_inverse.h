/* A redistributed weighted pseudo-inverse in plain C, the allocator of the test plugins:
 * u = u_p + W⁻¹B_Fᵀ(B_F W⁻¹ B_Fᵀ)⁻¹(τ − B u_p) over the free actuators F; those it pushes past a
 * bound are fixed there and the rest solve again, at most n passes (m ≤ 6). */
#ifndef FTALLOC_TEST_C_PSEUDO_INVERSE_H
#define FTALLOC_TEST_C_PSEUDO_INVERSE_H

#include "ftalloc/plugin.h"

/* Writes u; clip = 0 leaves the last pass unclipped (the broken plugin's defect). Returns an
 * ftalloc_status and the passes in *passes. */
int c_redistributed_pseudo_inverse(const ftalloc_plugin_problem* p, double* u, int clip, int* passes);

#endif
