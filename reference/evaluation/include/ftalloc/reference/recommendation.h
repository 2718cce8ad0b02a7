// Which allocator to deploy on a vehicle: ranked by exactness, fault robustness and measured
// latency within a budget, with the reasons. The engine behind `ftalloc recommend`.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ftalloc/registry.h"
#include "ftalloc/reference/vehicle.h"

namespace ftalloc::reference {

struct RecommendOptions {
  int demands_per_set = 50;          // per fault case and demand kind (attainable, boundary, unattainable)
  std::uint64_t seed = 1;
  double latency_budget_us = 1000.0; // p99 of one allocate() allowed (a 1 kHz cycle by default)
  std::vector<std::string> fault_cases;  // names in the vehicle file, or "healthy"; empty: all
  FaultModel fault_model = FaultModel::kEffectivenessAware;
  std::vector<std::string> allocators;   // empty: every registered allocator
  // Timed passes over every demand set per allocator, on a pinned thread (PinnedThread); the
  // p99 that ranks and excludes is the median over passes of each pass's p99 (SummariseLatency).
  int latency_repeats = 5;
  // Called after each fault case is assessed by every allocator: (done, total, its name).
  std::function<void(int done, int total, const std::string& fault_case)> on_fault_case;
};

struct AllocatorAssessment {
  std::string allocator;
  int solves = 0;
  int attainable_solves = 0, attainable_exact = 0;  // attainable + boundary demands, status exact
  int unusable = 0;                                   // invalid-input or numerical-failure
  int bound_violations = 0;                           // on the sets and the trajectories
  // Excess error: (‖W_v(Bu − τ)‖ − least)⁺ / ‖W_v(|τ| + r)‖ (RelativeExcess), the miss beyond
  // the least attainable one (LeastMissSolver, no ranked allocator; 0 for attainable τ). An
  // unusable solve and a non-finite excess count as 1 (the latter also as a defect).
  // Healthy: the healthy case; faults: every selected fault case.
  double healthy_excess_max = 0.0, healthy_excess_mean = 0.0;
  double fault_excess_max = 0.0, fault_excess_mean = 0.0;
  int healthy_tier = 0, fault_tier = 0;  // ExcessTier of the worst excess
  int defect_count = 0;                  // its entries in Recommendation::defects (all, listed or not)
  // steady_clock around each allocate(), µs, on the pinned thread, over latency_repeats passes of
  // every demand set (each after one untimed warm-up solve, as in a running control loop):
  // p50 of all samples; p99 the median of the passes' p99 (SummariseLatency).
  double latency_p50_us = 0.0, latency_p99_us = 0.0;
  std::vector<double> latency_pass_p99_us;
  // The same on the trajectories (one per fault case: smooth demands, the fault switched on at
  // the middle step, run without reset), what a warm-started allocator is used on.
  double trajectory_excess_max = 0.0, trajectory_excess_mean = 0.0;
  int trajectory_tier = 0;
  double trajectory_latency_p50_us = 0.0, trajectory_latency_p99_us = 0.0;
  std::vector<double> trajectory_latency_pass_p99_us;
  // Warm-started allocators are judged on the trajectories (their fault tier is the worse of
  // the two, their p99 the trajectories'), the others on the independent demand sets.
  bool warm_start = false;
  int ranking_fault_tier = 0;
  double ranking_latency_p99_us = 0.0;  // what ranks and excludes
  bool excluded = false;
  std::string exclusion;              // why, when excluded
  int rank = 0;                       // 1 = recommended; excluded ones ranked after the others
  std::vector<std::string> reasons;
};

// A number the ranking cannot take as fact: a non-finite excess ("non-finite"), one above 1
// ("above-1": worse than commanding nothing), an answer that beats the reference by more than
// the tie tolerance ("below-reference"), or a reference whose own KKT check failed
// ("reference-kkt", allocator "least-miss reference"; the least of it and active-set-sls' miss
// is used instead).
struct ExcessDefect {
  std::string kind, allocator, fault_case, demand_kind;
  int demand = 0;        // index in its demand set
  double excess = 0.0;   // the excess (NaN/∞ as measured), or the KKT violation for "reference-kkt"
};

struct Recommendation {
  std::string vehicle;
  std::vector<std::string> fault_cases;  // the cases assessed, "healthy" first when selected
  std::vector<AllocatorAssessment> ranking;  // best first
  std::vector<ExcessDefect> defects;         // the first kMaxListedDefects, in assessment order
  int defect_total = 0;
  // The least-miss reference: demands solved, KKT failures, worst violation, time per demand.
  int reference_demands = 0, reference_kkt_failures = 0;
  double reference_worst_kkt = 0.0, reference_us_per_demand = 0.0;
  int pinned_cpu = -1;        // the CPU latency was measured on, −1: pinning failed (unpinned)
  int samples_per_pass = 0;   // allocate() calls per allocator and pass (what each p99 is over)
  int trajectory_samples_per_pass = 0;  // the same along the trajectories
};

inline constexpr int kMaxListedDefects = 200;

// The tie tolerance: an excess ≤ kTieExcess of the force scale counts as 0 (rounding, solver
// tolerances), so no rank is decided by differences below it.
inline constexpr double kTieExcess = 1e-9;
// Tiers of the worst excess: exact ≤ 1e-9 (kTieExcess), near-exact ≤ 1e-6, close ≤ 1e-3,
// approximate ≤ 0.1, poor ≤ 1, defect beyond 1 or non-finite. Lower is better.
int ExcessTier(double excess);
const char* ExcessTierName(int tier);
inline constexpr double kTierBounds[] = {kTieExcess, 1e-6, 1e-3, 1e-1, 1.0};

// False with *error naming the unknown allocator or fault case.
bool Recommend(const Vehicle& vehicle, const RecommendOptions& options, const Registry& registry,
               Recommendation* out, std::string* error);

nlohmann::json RecommendationToJson(const Recommendation& recommendation, const RecommendOptions& options);
std::string RecommendationTable(const Recommendation& recommendation, const RecommendOptions& options);

}  // namespace ftalloc::reference
