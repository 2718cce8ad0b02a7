// The problem sets every benchmark of bench/ runs on (DESIGN.md, "Measuring speed"), generated
// deterministically from stated seeds so that two runs, two builds and the committed baseline
// see the same problems.
//
// - Random WLS families named by (m, n): B entries U[−1,1], bounds [−1,1], γ = 1e3, W = I.
//   Cold set: τ_k = B u*_k, u*_k ∈ U[−1.3,1.3]ⁿ. Warm trajectory: the same B,
//   u*_j(k) = 1.3 sin(0.01k + φ_j), φ_j ∈ U[−π,π]. Seed: kRandomSeed + 100m + n (std::mt19937).
// - Vehicles of data/vehicles, healthy and under each of their fault cases (effectiveness-aware
//   fault model, γ = 1e6): demands interleaved attainable / boundary / unattainable
//   (reference::MakeDemands). Seed: kVehicleSeed + 1000·vehicle + 10·fault case + demand kind
//   (std::mt19937_64), vehicle and fault case numbered from 0 in file order, "healthy" first.
//   The library (data/vehicles/library) likewise, its vehicles numbered from 0 among themselves.
// - The regimes where the problem itself changes between solves (the peers' harness's):
//   "cold-new-b/(m,n)": every demand with its own B (U[−1,1]) and τ = B u*, u* ∈ U[−1.3,1.3]ⁿ,
//   as for a vehicle whose B moves with speed (the paper's fins, B ∝ speed²). Seed kNewBSeed +
//   100m + n (std::mt19937). "fault-trajectory/(m,n)": the warm trajectory of (m, n) with its
//   actuator 0 failed (effectiveness 0) from the middle demand on.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "ftalloc/problem.h"

namespace ftalloc::bench {

constexpr unsigned kRandomSeed = 20261213u;
constexpr unsigned kNewBSeed = 20261224u;
constexpr std::uint64_t kVehicleSeed = 20261213u;
constexpr int kRandomDemands = 512;       // demands per random family, cycled
constexpr int kVehicleDemandsPerKind = 64;  // × 3 kinds per vehicle fault case

// The (m, n) sizes of DESIGN.md.
struct Size {
  int axes;       // m
  int actuators;  // n
};
inline constexpr Size kRandomSizes[] = {{3, 4}, {5, 8}, {6, 8}, {6, 16}, {6, 32}};

struct ProblemSet {
  // "cold-set/(6,8)", "warm-trajectory/(6,8)", "vehicle/bluerov2-heavy/t1-failed".
  std::string name;
  Problem problem;                       // tau is overwritten with each demand
  std::vector<Eigen::VectorXd> demands;  // solved in this order, cycled
  bool trajectory = false;               // consecutive demands are close (warm start pays)
  // Per demand, where the set changes them between solves (empty: the problem's, fixed).
  std::vector<Eigen::MatrixXd> effectiveness;
  std::vector<std::vector<ActuatorHealth>> health;

  // Demand k into *problem: τ, and B and the health where the set changes them (no allocation
  // once *problem has the set's sizes).
  void Apply(std::size_t k, Problem* problem) const;
  bool changes_effectiveness() const { return !effectiveness.empty(); }
};

// "(6,8)".
std::string SizeTag(int axes, int actuators);
// Lower case, every run of characters other than [a-z0-9] turned into one '-': benchmark names
// without spaces, parentheses or '%'.
std::string Slug(const std::string& text);

ProblemSet RandomFamily(int axes, int actuators, bool trajectory, int demands = kRandomDemands);
// "cold-new-b/(m,n)" and "fault-trajectory/(m,n)" (above).
ProblemSet NewEffectivenessFamily(int axes, int actuators, int demands = kRandomDemands);
ProblemSet FaultTrajectoryFamily(int axes, int actuators, int demands = kRandomDemands);
// Both, for every size of kRandomSizes.
std::vector<ProblemSet> ChangingProblemSets(int demands = kRandomDemands);
// Every vehicle in `vehicles_directory` (default data/vehicles) × {healthy, each fault case}.
// Throws std::runtime_error when a vehicle file does not load: the benchmark cannot run then.
std::vector<ProblemSet> VehicleSets(int demands_per_kind = kVehicleDemandsPerKind,
                                    const std::string& vehicles_directory = "");
// The same for the vehicle library (data/vehicles/library), named "library/<vehicle>/<case>".
std::vector<ProblemSet> LibraryVehicleSets(int demands_per_kind = kVehicleDemandsPerKind);

}  // namespace ftalloc::bench
