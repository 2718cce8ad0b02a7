// Seeded demand sets for a vehicle under a fault case: attainable, boundary, unattainable.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ftalloc/problem.h"
#include "ftalloc/reference/vehicle.h"

namespace ftalloc::reference {

enum class DemandKind {
  kAttainable,    // τ = B_model u*, u* uniform inside the fault-adjusted box (shrunk by 0.9)
  kBoundary,      // τ = B_model u*, u* at a random vertex of the fault-adjusted box
  kUnattainable,  // 3 × a boundary demand: outside the attainable set unless B loses rank
};
const char* DemandKindName(DemandKind kind);

// The problem of one cycle for `vehicle` at its nominal speed under `fault` (healthy if null).
Problem VehicleProblem(const Vehicle& vehicle, const FaultCase* fault, FaultModel model);

// `count` demands of `kind` for the problem's faulted actuators, seeded and deterministic.
std::vector<Eigen::VectorXd> MakeDemands(const Problem& problem, DemandKind kind, int count,
                                         std::uint64_t seed);

}  // namespace ftalloc::reference
