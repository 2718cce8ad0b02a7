// The deployment-numerics study of the pseudo-inverse implementations: for families of B from
// well conditioned to near singular (prescribed singular values) and for the shipped vehicles
// with each fault case (some remove an axis), the relative error of each implementation and
// scalar type against a long-double reference, the rank it used, and its latency.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ftalloc/problem.h"
#include "ftalloc/registry.h"
#include "ftalloc/reference/vehicle.h"

namespace ftalloc::reference {

struct AccuracyOptions {
  int cases_per_family = 40;          // seeds per conditioned family, demands per vehicle case
  int timing_repeats = 100;           // calls per case timed as one batch (per latency kind)
  std::uint64_t seed = 20261213;
  int actuators = 12;                 // n of the conditioned families (m = 6)
  // Condition numbers κ of the conditioned families: σ_i = κ^{−i/(m−1)}, i = 0…m−1.
  std::vector<double> conditions = {1.0, 1e1, 1e2, 1e3, 1e4, 1e7, 1e10};
  // The reference drops σ ≤ rank_threshold·σ_max, the family's threshold (eigenvalues of
  // BW⁻¹Bᵀ at 1e-10, PseudoInverseOptions::rank_tolerance).
  double rank_threshold = 1e-5;
  // Empty: pseudo-inverse[-f32] (against the reference with W = I), weighted-pseudo-inverse and
  // every registered "*-pseudo-inverse[-f32]" that is factored.
  std::vector<std::string> allocators;
};

// The default implementations compared: the plain ones, the eigen-decomposition one and the factored ones.
std::vector<std::string> DefaultAccuracyAllocators(const Registry& registry);

struct AccuracyCase {
  std::string family;  // "kappa=1e4 (6x12)" or "<vehicle>/<fault case>"
  Problem problem;     // τ of unit norm, bounds wide enough that no step is shortened
};

// The cases, seeded: the conditioned families, then every vehicle nominal and per fault case.
std::vector<AccuracyCase> AccuracyCases(const std::vector<Vehicle>& vehicles, const AccuracyOptions& options);

struct AccuracyRow {
  std::string family;
  std::string allocator;
  int cases = 0;
  double reference_condition = 0.0;  // median σ_max / σ_min over the directions the reference keeps
  int reference_rank = 0;            // the most common reference rank
  double error_median = 0.0;         // ‖u − u_ref‖₂ / ‖u_ref‖₂ over the free actuators
  double error_max = 0.0;
  int rank_mismatches = 0;           // cases where the allocator's rank differs from the reference's
  double varying_ns = 0.0;           // ns per allocate(), B changing every call (median over cases)
  double constant_ns = 0.0;          // ns per allocate(), the same problem again (median over cases)
};

// Runs every allocator over every case. Returns false with *error on an unknown allocator.
bool RunAccuracyStudy(const std::vector<Vehicle>& vehicles, const AccuracyOptions& options,
                      const Registry& registry, std::vector<AccuracyRow>* rows, std::string* error);

// Markdown: max relative error per family (rows) × allocator (columns), then latency.
std::string AccuracyTable(const std::vector<AccuracyRow>& rows);
void WriteAccuracyCsv(const std::vector<AccuracyRow>& rows, std::ostream& out);
nlohmann::json AccuracyToJson(const std::vector<AccuracyRow>& rows, const AccuracyOptions& options);

}  // namespace ftalloc::reference
