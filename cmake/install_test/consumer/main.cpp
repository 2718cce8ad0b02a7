// Allocates one cycle through the installed ftalloc::algorithms, by name and by a factory with
// options (the public headers alone); exits 0 when both meet B u = τ.
#include <cstdio>

#include "ftalloc/allocators.h"
#include "ftalloc/registry.h"

int main() {
  ftalloc::Problem problem;
  problem.B.resize(2, 3);
  problem.B << 1, 1, 0, 0, 1, 1;
  problem.tau.resize(2);
  problem.tau << 0.5, -0.25;
  problem.lower = -Eigen::VectorXd::Ones(3);
  problem.upper = Eigen::VectorXd::Ones(3);
  auto allocator = ftalloc::Registry::Global().Create("weighted-pseudo-inverse");
  ftalloc::Solution solution;
  if (allocator == nullptr || allocator->allocate(problem, &solution) != ftalloc::Status::kExact) return 1;
  ftalloc::ActiveSetWlsOptions options = ftalloc::ActiveSetWlsOptionsFor<double>();
  options.active_set.max_iterations = 40;
  auto wls = ftalloc::MakeActiveSetWls<double>(ftalloc::WarmStart::kWarm, options);
  ftalloc::Solution wls_solution;
  if (wls->allocate(problem, &wls_solution) != ftalloc::Status::kExact) return 1;
  const double miss = (solution.tau_achieved - problem.tau).norm();
  std::printf("consumer: %zu allocators installed, |Bu - tau| = %g\n",
              ftalloc::Registry::Global().entries().size(), miss);
  return miss < 1e-12 ? 0 : 1;
}
