#include "ftalloc/reference/accuracy_study.h"

#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <ostream>
#include <random>
#include <sstream>

#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/build_info.h"

namespace ftalloc::reference {
namespace {

using LongMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using LongVector = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

// Columns of a random n×k matrix with orthonormal columns (Householder QR of a Gaussian one).
Eigen::MatrixXd RandomOrthonormal(std::mt19937_64& rng, int n, int k) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd gaussian(n, k);
  for (Eigen::Index j = 0; j < k; ++j)
    for (Eigen::Index i = 0; i < n; ++i) gaussian(i, j) = normal(rng);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(gaussian);
  return qr.householderQ() * Eigen::MatrixXd::Identity(n, k);
}

Eigen::VectorXd RandomUnitVector(std::mt19937_64& rng, int m) {
  std::normal_distribution<double> normal;
  Eigen::VectorXd v(m);
  for (Eigen::Index i = 0; i < m; ++i) v[i] = normal(rng);
  return v / v.norm();
}

std::string FormatCondition(double kappa) {
  char text[32];
  std::snprintf(text, sizeof text, kappa == 1.0 ? "1" : "1e%.0f", std::log10(kappa));
  return text;
}

// The plain pseudo-inverses ignore the fault weights (W = I over the free actuators); the
// others use ω of eq. 32.
bool UsesUnitWeights(const std::string& allocator) {
  return allocator == "pseudo-inverse" || allocator == "pseudo-inverse-f32";
}

// The long-double reference over the free actuators: u = D (A)⁺ τ_e with A = B_e D,
// D = diag(sqrt(ω)) (ω = 1 on the free actuators, 0 on the removed ones, with unit_weights),
// σ ≤ threshold·σ_max dropped (the truncated weighted Moore–Penrose inverse).
struct Reference {
  Eigen::VectorXd u;   // n, 0 for removed actuators
  int rank = 0;
  double condition = 1.0;  // σ_max / σ_min,kept
};

Reference ComputeReference(const EffectiveProblem& e, double threshold, bool unit_weights = false) {
  const Eigen::Index m = e.axes(), n = e.actuators();
  Eigen::VectorXd inverse_weight = e.inverse_weight;
  if (unit_weights) {
    for (Eigen::Index j = 0; j < n; ++j) inverse_weight[j] = e.free[j] ? 1.0 : 0.0;
  }
  const long double largest_weight = inverse_weight.maxCoeff();
  LongVector root(n);
  for (Eigen::Index j = 0; j < n; ++j) root[j] = std::sqrt(static_cast<long double>(inverse_weight[j]) / largest_weight);
  const LongMatrix A = e.B.cast<long double>() * root.asDiagonal();
  const Eigen::JacobiSVD<LongMatrix> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const LongVector& sigma = svd.singularValues();
  LongVector coefficient = svd.matrixU().transpose() * e.tau.cast<long double>();
  Reference reference;
  for (Eigen::Index i = 0; i < sigma.size(); ++i) {
    const bool kept = sigma[0] > 0 && sigma[i] > static_cast<long double>(threshold) * sigma[0];
    coefficient[i] = kept ? coefficient[i] / sigma[i] : 0.0L;
    if (kept) reference.rank++, reference.condition = static_cast<double>(sigma[0] / sigma[i]);
  }
  const LongVector x = svd.matrixV() * coefficient;
  reference.u = root.cwiseProduct(x).cast<double>();
  (void)m;
  return reference;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t k = values.size() / 2;
  return values.size() % 2 == 1 ? values[k] : 0.5 * (values[k - 1] + values[k]);
}

// Mean ns per allocate() over `repeats` calls, alternating between a and b.
double TimeCalls(Allocator& allocator, const Problem& a, const Problem& b, int repeats, Solution* solution) {
  allocator.allocate(a, solution);  // sizes the storage
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < repeats; ++k) allocator.allocate(k % 2 == 0 ? b : a, solution);
  const auto stop = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::nano>(stop - start).count() / repeats;
}

}  // namespace

std::vector<std::string> DefaultAccuracyAllocators(const Registry& registry) {
  std::vector<std::string> names;
  // The box is too wide to bite (AccuracyCases), so clipped and redistributed are eq. 37 through
  // their own code path: in float, FactoredPseudoInverse<float> by kEigen. The plain ones against the
  // reference with W = I.
  for (const std::string& name : {"pseudo-inverse", "pseudo-inverse-f32", "weighted-pseudo-inverse", "clipped-pseudo-inverse", "redistributed-pseudo-inverse",
                                  "svd-pseudo-inverse", "cod-pseudo-inverse", "cholesky-pseudo-inverse",
                                  "precomputed-pseudo-inverse", "eigen-pseudo-inverse", "clipped-pseudo-inverse-f32",
                                  "redistributed-pseudo-inverse-f32", "svd-pseudo-inverse-f32", "cod-pseudo-inverse-f32",
                                  "cholesky-pseudo-inverse-f32", "precomputed-pseudo-inverse-f32",
                                  "eigen-pseudo-inverse-f32"}) {
    if (registry.Find(name) != nullptr) names.push_back(name);
  }
  return names;
}

std::vector<AccuracyCase> AccuracyCases(const std::vector<Vehicle>& vehicles, const AccuracyOptions& options) {
  std::vector<AccuracyCase> cases;
  std::mt19937_64 rng(options.seed);
  const int m = kMaxAxes, n = std::max(options.actuators, m);
  for (const double kappa : options.conditions) {
    const std::string family = "kappa=" + FormatCondition(kappa) + " (" + std::to_string(m) + "x" + std::to_string(n) + ")";
    for (int k = 0; k < options.cases_per_family; ++k) {
      Eigen::VectorXd sigma(m);
      for (int i = 0; i < m; ++i) sigma[i] = std::pow(kappa, -static_cast<double>(i) / (m - 1));
      AccuracyCase c{family, {}};
      c.problem.B = RandomOrthonormal(rng, m, m) * sigma.asDiagonal() * RandomOrthonormal(rng, n, m).transpose();
      c.problem.tau = RandomUnitVector(rng, m);
      cases.push_back(std::move(c));
    }
  }
  for (const Vehicle& vehicle : vehicles) {
    std::vector<FaultCase> faults = {FaultCase{"nominal", {}}};
    faults.insert(faults.end(), vehicle.fault_cases.begin(), vehicle.fault_cases.end());
    for (const FaultCase& fault : faults) {
      for (int k = 0; k < options.cases_per_family; ++k) {
        AccuracyCase c{vehicle.name + "/" + fault.name, {}};
        c.problem.B = vehicle.Effectiveness();
        c.problem.tau = RandomUnitVector(rng, vehicle.axis_count()) * c.problem.B.norm();
        c.problem.lower = vehicle.Lower();
        c.problem.upper = vehicle.Upper();
        c.problem.health = fault.health;
        cases.push_back(std::move(c));
      }
    }
  }
  // Bounds wide enough that the reference step is never shortened (a stuck value stays inside).
  for (AccuracyCase& c : cases) {
    const int actuators = c.problem.actuators();
    if (c.problem.lower.size() == 0) {
      c.problem.lower = Eigen::VectorXd::Constant(actuators, -1.0);
      c.problem.upper = Eigen::VectorXd::Constant(actuators, 1.0);
    }
    EffectiveProblemBuilder builder;
    builder.Build(c.problem);
    const double weighted = ComputeReference(builder.effective(), options.rank_threshold).u.lpNorm<Eigen::Infinity>();
    const double plain = ComputeReference(builder.effective(), options.rank_threshold, true).u.lpNorm<Eigen::Infinity>();
    const double reach = 10.0 * std::max(weighted, plain) + 1.0;
    c.problem.lower = c.problem.lower.cwiseMin(-reach);
    c.problem.upper = c.problem.upper.cwiseMax(reach);
  }
  return cases;
}

bool RunAccuracyStudy(const std::vector<Vehicle>& vehicles, const AccuracyOptions& options,
                      const Registry& registry, std::vector<AccuracyRow>* rows, std::string* error) {
  const std::vector<std::string> names = options.allocators.empty() ? DefaultAccuracyAllocators(registry) : options.allocators;
  for (const std::string& name : names) {
    if (registry.Find(name) == nullptr) return *error = "allocator '" + name + "' is not registered", false;
  }
  const std::vector<AccuracyCase> cases = AccuracyCases(vehicles, options);
  // The references, once per case: with the fault weights, and with W = I.
  std::vector<Reference> weighted_references, plain_references;
  std::vector<Eigen::Matrix<bool, Eigen::Dynamic, 1>> free;
  for (const AccuracyCase& c : cases) {
    EffectiveProblemBuilder builder;
    builder.Build(c.problem);
    weighted_references.push_back(ComputeReference(builder.effective(), options.rank_threshold));
    plain_references.push_back(ComputeReference(builder.effective(), options.rank_threshold, true));
    free.push_back(builder.effective().free);
  }
  rows->clear();
  for (const std::string& name : names) {
    auto allocator = registry.Create(name);
    const std::vector<Reference>& references = UsesUnitWeights(name) ? plain_references : weighted_references;
    std::size_t begin = 0;
    while (begin < cases.size()) {
      std::size_t end = begin;
      while (end < cases.size() && cases[end].family == cases[begin].family) ++end;
      AccuracyRow row{cases[begin].family, name};
      std::vector<double> errors, conditions, varying, constant;
      std::map<int, int> ranks;
      for (std::size_t k = begin; k < end; ++k) {
        const Reference& reference = references[k];
        Solution solution;
        allocator->reset();
        allocator->allocate(cases[k].problem, &solution);
        double miss = 0.0, size = 0.0;
        for (Eigen::Index j = 0; j < solution.u.size(); ++j) {
          if (!free[k][j]) continue;
          miss += (solution.u[j] - reference.u[j]) * (solution.u[j] - reference.u[j]);
          size += reference.u[j] * reference.u[j];
        }
        errors.push_back(size > 0.0 ? std::sqrt(miss / size) : std::sqrt(miss));
        conditions.push_back(reference.condition);
        ++ranks[reference.rank];
        row.rank_mismatches += solution.rank != reference.rank ? 1 : 0;
        Problem twin = cases[k].problem;  // B differs in the last bit of one entry: caches miss
        twin.B(0, 0) = std::nextafter(twin.B(0, 0), 2.0 * twin.B(0, 0) + 1.0);
        varying.push_back(TimeCalls(*allocator, cases[k].problem, twin, options.timing_repeats, &solution));
        constant.push_back(TimeCalls(*allocator, cases[k].problem, cases[k].problem, options.timing_repeats, &solution));
      }
      row.cases = static_cast<int>(end - begin);
      row.error_median = Median(errors);
      row.error_max = *std::max_element(errors.begin(), errors.end());
      row.reference_condition = Median(conditions);
      row.reference_rank = std::max_element(ranks.begin(), ranks.end(), [](auto& a, auto& b) { return a.second < b.second; })->first;
      row.varying_ns = Median(varying);
      row.constant_ns = Median(constant);
      rows->push_back(row);
      begin = end;
    }
  }
  return true;
}

std::string AccuracyTable(const std::vector<AccuracyRow>& rows) {
  std::vector<std::string> families, allocators;
  for (const AccuracyRow& r : rows) {
    if (std::find(families.begin(), families.end(), r.family) == families.end()) families.push_back(r.family);
    if (std::find(allocators.begin(), allocators.end(), r.allocator) == allocators.end()) allocators.push_back(r.allocator);
  }
  const auto find = [&](const std::string& family, const std::string& allocator) -> const AccuracyRow* {
    for (const AccuracyRow& r : rows)
      if (r.family == family && r.allocator == allocator) return &r;
    return nullptr;
  };
  std::ostringstream out;
  char cell[64];
  out << "Max relative error ‖u − u_ref‖/‖u_ref‖ against the long-double reference (rank mismatches in brackets)\n\n";
  out << "| family | κ kept | rank |";
  for (const std::string& a : allocators) out << ' ' << a << " |";
  out << "\n|---|---|---|";
  for (std::size_t k = 0; k < allocators.size(); ++k) out << "---|";
  out << '\n';
  for (const std::string& f : families) {
    const AccuracyRow* first = find(f, allocators.front());
    std::snprintf(cell, sizeof cell, "%.3g", first->reference_condition);
    out << "| " << f << " | " << cell << " | " << first->reference_rank << " |";
    for (const std::string& a : allocators) {
      const AccuracyRow* r = find(f, a);
      std::snprintf(cell, sizeof cell, "%.1e", r->error_max);
      out << ' ' << cell;
      if (r->rank_mismatches > 0) out << " [" << r->rank_mismatches << "/" << r->cases << "]";
      out << " |";
    }
    out << '\n';
  }
  out << "\nLatency, ns per allocate() (median over the cases of the 6x" << "n families and vehicles; B changing every call / constant B)\n\n";
  out << "| allocator | varying B | constant B |\n|---|---|---|\n";
  for (const std::string& a : allocators) {
    std::vector<double> varying, constant;
    for (const AccuracyRow& r : rows)
      if (r.allocator == a) varying.push_back(r.varying_ns), constant.push_back(r.constant_ns);
    std::snprintf(cell, sizeof cell, "| %s | %.0f | %.0f |\n", a.c_str(), Median(varying), Median(constant));
    out << cell;
  }
  return out.str();
}

void WriteAccuracyCsv(const std::vector<AccuracyRow>& rows, std::ostream& out) {
  out << "family,allocator,cases,reference_condition,reference_rank,error_median,error_max,rank_mismatches,"
         "varying_ns,constant_ns\n";
  for (const AccuracyRow& r : rows) {
    char line[512];
    std::snprintf(line, sizeof line, "\"%s\",%s,%d,%.6g,%d,%.6g,%.6g,%d,%.1f,%.1f\n", r.family.c_str(),
                  r.allocator.c_str(), r.cases, r.reference_condition, r.reference_rank, r.error_median, r.error_max,
                  r.rank_mismatches, r.varying_ns, r.constant_ns);
    out << line;
  }
}

nlohmann::json AccuracyToJson(const std::vector<AccuracyRow>& rows, const AccuracyOptions& options) {
  nlohmann::json j;
  j["provenance"] = Provenance();
  j["options"] = {{"cases_per_family", options.cases_per_family}, {"timing_repeats", options.timing_repeats},
                  {"seed", options.seed}, {"actuators", options.actuators}, {"conditions", options.conditions},
                  {"rank_threshold", options.rank_threshold}};
  j["rows"] = nlohmann::json::array();
  for (const AccuracyRow& r : rows) {
    j["rows"].push_back({{"family", r.family}, {"allocator", r.allocator}, {"cases", r.cases},
                         {"reference_condition", r.reference_condition}, {"reference_rank", r.reference_rank},
                         {"error_median", r.error_median}, {"error_max", r.error_max},
                         {"rank_mismatches", r.rank_mismatches}, {"varying_ns", r.varying_ns},
                         {"constant_ns", r.constant_ns}});
  }
  return j;
}

}  // namespace ftalloc::reference
