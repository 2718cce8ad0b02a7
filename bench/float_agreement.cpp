// The float32 active sets, the two-stage method and the plain / clipped / redistributed
// pseudo-inverses ("-f32") against their double counterparts on the benchmark's problem
// sets (bench/support/problem_families.h: the random WLS families and every vehicle × fault case): the
// largest command difference relative to each actuator's range, the largest achieved-τ
// difference relative to the force scale, the mean working-set changes of each, and how often
// the status differs. Prints a markdown table; the latency ratio comes from allocator_latency.
//   build/release/bench/float_agreement [set-name regex, default every set]
//   (FTALLOC_SHOW_WORST=1 also prints each new worst case as a problem file)
#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <regex>
#include <string>

#include "ftalloc/effective_problem_builder.h"
#include "ftalloc/reference/all_allocators.h"
#include "ftalloc/reference/problem_json.h"
#include "problem_families.h"

namespace ftalloc::bench {
namespace {

struct Row {
  double command = 0.0, demand = 0.0;
  long double_iterations = 0, float_iterations = 0;
  int solves = 0, status_differs = 0;
};

Row Compare(const std::string& name, const ProblemSet& set) {
  Row row;
  auto in_double = reference::AllAllocators().Create(name);
  auto in_float = reference::AllAllocators().Create(name + "-f32");
  Problem p = set.problem;
  EffectiveProblemBuilder faulted;
  faulted.Build(p);
  const Eigen::VectorXd range = (faulted.effective().upper - faulted.effective().lower).cwiseMax(1e-300);
  for (const Eigen::VectorXd& tau : set.demands) {
    p.tau = tau;
    faulted.Build(p);
    Solution d, f;
    const Status double_status = in_double->allocate(p, &d);
    const Status float_status = in_float->allocate(p, &f);
    const double du = (f.u - d.u).cwiseAbs().cwiseQuotient(range).maxCoeff();
    // FTALLOC_SHOW_WORST=1: each new worst command difference of a set, as a problem file for
    // `ftalloc solve`, on standard error.
    if (du > row.command && std::getenv("FTALLOC_SHOW_WORST")) {
      std::cerr << name << " " << set.name << ": |du|/range " << du << "\n"
                << ftalloc::reference::ProblemToJson(p).dump() << "\n  u double " << d.u.transpose()
                << "\n  u float  " << f.u.transpose() << "\n";
    }
    row.command = std::max(row.command, du);
    row.demand = std::max(row.demand, (f.tau_achieved - d.tau_achieved).lpNorm<Eigen::Infinity>() /
                                          faulted.effective().force_scale);
    row.double_iterations += d.iterations;
    row.float_iterations += f.iterations;
    row.status_differs += double_status != float_status ? 1 : 0;
    ++row.solves;
  }
  return row;
}

}  // namespace
}  // namespace ftalloc::bench

int main(int argc, char** argv) {
  using namespace ftalloc::bench;
  const std::regex filter(argc > 1 ? argv[1] : ".*");
  std::vector<ProblemSet> sets;
  for (const Size& size : kRandomSizes) sets.push_back(RandomFamily(size.axes, size.actuators, false));
  for (const Size& size : kRandomSizes) sets.push_back(RandomFamily(size.axes, size.actuators, true));
  for (ProblemSet& set : VehicleSets()) sets.push_back(std::move(set));
  std::printf("| allocator | set | solves | max abs(du)/range | max abs(dtau)/scale | iterations double | iterations float | status differs |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const char* name : {"active-set-wls", "warm-active-set-wls", "compact-wls", "active-set-min-norm", "warm-active-set-min-norm",
                           "active-set-sls", "pseudo-inverse-qp", "pseudo-inverse", "clipped-pseudo-inverse",
                           "redistributed-pseudo-inverse"}) {
    for (const ProblemSet& set : sets) {
      if (!std::regex_search(set.name, filter)) continue;
      const Row row = Compare(name, set);
      std::printf("| %s-f32 | %s | %d | %.2e | %.2e | %.2f | %.2f | %d |\n", name, set.name.c_str(), row.solves,
                  row.command, row.demand, double(row.double_iterations) / row.solves,
                  double(row.float_iterations) / row.solves, row.status_differs);
    }
  }
  return 0;
}
