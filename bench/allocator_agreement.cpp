// Whether two allocators give the same answers on the benchmark's problem sets, so that a side-by-
// side latency table cannot rank a faster wrong answer first: per (set, allocator), against a
// reference allocator run on the same demands in the same order (warm starts as the benchmark
// sees them), the largest command difference max_k ‖u − u_ref‖∞ / range and the largest
// objective excess max_k (J(u) − J(u_ref)) / max(J(u_ref), 1e-300), J the WLS objective
// (u − u_p)ᵀW(u − u_p) + γ‖W_v(Bu − τ)‖² of the faulted problem; also the demands the allocator
// left unusable or not exact where the reference was exact. One JSON object per line.
//   build/peers/bench/allocator_agreement --reference active-set-wls \
//       --allocators 'daqp-wls|qpmad-wls|qpoases-wls|osqp-wls' [--sets REGEX]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/all_allocators.h"
#include "problem_families.h"

namespace ftalloc::bench {
namespace {

// J(u) of the faulted problem: removed actuators have inverse weight 0 and a zero column.
double WlsObjective(const EffectiveProblem& e, const Eigen::VectorXd& u) {
  double effort = 0.0;
  for (Eigen::Index j = 0; j < u.size(); ++j) {
    if (!e.free[j] || e.inverse_weight[j] == 0.0) continue;
    const double step = u[j] - e.preferred[j];
    effort += step * step / e.inverse_weight[j];
  }
  const Eigen::VectorXd miss = (e.B * u - e.tau).cwiseProduct(e.demand_weight);
  return effort + e.gamma * miss.squaredNorm();
}

struct Agreement {
  double command_difference = 0.0;  // max over demands of ‖u − u_ref‖∞ / max range
  double objective_excess = 0.0;    // max over demands of (J − J_ref) / J_ref
  double objective_deficit = 0.0;   // max over demands of (J_ref − J) / J_ref (the reference worse)
  int unusable = 0;                 // demands without a usable answer
  int not_exact = 0;                // demands the reference solved exactly and it did not
  int demands = 0;
};

Agreement Compare(const ProblemSet& source, const std::string& reference_name, const std::string& name) {
  ProblemSet set = source;
  const Registry& registry = reference::AllAllocators();
  std::unique_ptr<Allocator> reference = registry.Create(reference_name);
  std::unique_ptr<Allocator> other = registry.Create(name);
  EffectiveProblemBuilder faulted;
  Solution expected, got;
  Agreement a;
  for (std::size_t k = 0; k < set.demands.size(); ++k) {
    set.Apply(k, &set.problem);
    reference->allocate(set.problem, &expected);
    other->allocate(set.problem, &got);
    ++a.demands;
    if (!expected.IsUsable()) continue;
    if (!got.IsUsable()) {
      ++a.unusable;
      continue;
    }
    if (expected.status == Status::kExact && got.status != Status::kExact) ++a.not_exact;
    faulted.Build(set.problem);
    const EffectiveProblem& e = faulted.effective();
    const double range = std::max(1e-300, (e.upper - e.lower).maxCoeff());
    a.command_difference = std::max(a.command_difference, (got.u - expected.u).lpNorm<Eigen::Infinity>() / range);
    const double j_ref = WlsObjective(e, expected.u), j = WlsObjective(e, got.u);
    const double scale = std::max(j_ref, 1e-300);
    a.objective_excess = std::max(a.objective_excess, (j - j_ref) / scale);
    a.objective_deficit = std::max(a.objective_deficit, (j_ref - j) / scale);
  }
  return a;
}

int Run(int argc, char** argv) {
  CLI::App app{"Answers of allocators against a reference on the benchmark's problem sets"};
  std::string reference_name = "active-set-wls", allocators, sets = ".";
  int demands = 512;
  app.add_option("--reference", reference_name, "the allocator the others are compared with");
  app.add_option("--allocators", allocators, "regular expression on the names of the others")->required();
  app.add_option("--sets", sets, "regular expression on the set names");
  app.add_option("--demands", demands, "demands per random set")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  const Registry& registry = reference::AllAllocators();
  if (registry.Find(reference_name) == nullptr) {
    std::cerr << "--reference: no allocator " << reference_name << '\n';
    return 2;
  }
  const std::regex allocator_pattern(allocators), set_pattern(sets);
  std::vector<ProblemSet> all;
  for (const Size& size : kRandomSizes) {
    for (bool trajectory : {false, true}) all.push_back(RandomFamily(size.axes, size.actuators, trajectory, demands));
  }
  for (ProblemSet& set : ChangingProblemSets(demands)) all.push_back(std::move(set));
  for (ProblemSet& set : VehicleSets()) all.push_back(std::move(set));
  for (const auto& entry : registry.entries()) {
    if (entry.name == reference_name || !std::regex_search(entry.name, allocator_pattern)) continue;
    for (const ProblemSet& set : all) {
      if (!std::regex_search(set.name, set_pattern)) continue;
      const Agreement a = Compare(set, reference_name, entry.name);
      const nlohmann::json line = {{"set", set.name},
                                   {"allocator", entry.name},
                                   {"reference", reference_name},
                                   {"demands", a.demands},
                                   {"command_difference", a.command_difference},
                                   {"objective_excess", a.objective_excess},
                                   {"objective_deficit", a.objective_deficit},
                                   {"unusable", a.unusable},
                                   {"not_exact", a.not_exact}};
      std::cout << line.dump() << '\n';
    }
  }
  return 0;
}

}  // namespace
}  // namespace ftalloc::bench

int main(int argc, char** argv) { return ftalloc::bench::Run(argc, argv); }
