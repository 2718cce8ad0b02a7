// Allocates one cycle through the installed ftalloc::algorithms; exits 0 when B u = τ.
#include <cstdio>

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
  const double miss = (solution.tau_achieved - problem.tau).norm();
  std::printf("consumer: %zu allocators installed, |Bu - tau| = %g\n",
              ftalloc::Registry::Global().entries().size(), miss);
  return miss < 1e-12 ? 0 : 1;
}
