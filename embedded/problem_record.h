// One allocation problem as a flat array of doubles: the problem set of the QEMU images is
// compiled into them in this form (problem_set/problem_set.inc), and the host tool that writes
// it solves the problems read back through the same function, so that both sides solve the
// same bits.
//
// Layout: m, n, γ, fault model (0 weight-only, 1 effectiveness-aware), flags (1 preferred,
// 2 actuator weights, 4 demand weights), B (m·n, column-major), τ (m), lower (n), upper (n),
// [preferred (n)], [actuator weights (n)], [demand weights (m)], effectiveness (n), range (n),
// stuck command (n, NaN: not stuck). Rate limits are not represented.
#pragma once

#include <vector>

#include "ftalloc/problem.h"

namespace ftalloc::embedded {

// Reads the record starting at `record` into *problem, reusing its storage where the sizes
// match; returns the number of doubles the record takes.
int ReadProblemRecord(const double* record, Problem* problem);

// Appends `problem` as a record; false (nothing appended) when it has rate limits.
bool AppendProblemRecord(const Problem& problem, std::vector<double>* records);

}  // namespace ftalloc::embedded
