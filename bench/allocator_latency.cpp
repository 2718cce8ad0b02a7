// Per-solve latency of every registered allocator on DESIGN.md's random WLS families, beside
// the in-run baselines (Eigen LLT of the WLS Hessian + solve; solve only; a matrix-vector
// product with a precomputed pseudo-inverse). Each solve is timed into a preallocated buffer:
// the counters p50/p90/p99/max are per solve, in ns. Pin with `taskset -c 1`.
#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <chrono>
#include <random>

#include "ftalloc/reference/all_allocators.h"

namespace {

constexpr int kProblems = 512;  // demands per family, cycled

struct Family {
  ftalloc::Problem problem;            // B, bounds, γ = 1e3, W = I
  std::vector<Eigen::VectorXd> demands;
};

// B ∈ U[−1,1], bounds [−1,1]; cold: τ = B u*, u* ∈ U[−1.3,1.3]ⁿ; warm: u*_j(k) = 1.3 sin(0.01k + φ_j).
Family MakeFamily(int m, int n, bool trajectory, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Family f;
  f.problem.B = Eigen::MatrixXd::NullaryExpr(m, n, [&] { return unit(random); });
  f.problem.lower = -Eigen::VectorXd::Ones(n);
  f.problem.upper = Eigen::VectorXd::Ones(n);
  f.problem.gamma = 1e3;
  Eigen::VectorXd phase = Eigen::VectorXd::NullaryExpr(n, [&] { return 3.14159 * unit(random); });
  for (int k = 0; k < kProblems; ++k) {
    Eigen::VectorXd u_star(n);
    for (int j = 0; j < n; ++j) u_star[j] = trajectory ? 1.3 * std::sin(0.01 * k + phase[j]) : 1.3 * unit(random);
    f.demands.push_back(f.problem.B * u_star);
  }
  f.problem.tau = f.demands[0];
  return f;
}

void Report(benchmark::State& state, std::vector<double>& ns, long solves) {
  if (ns.empty()) return;
  std::sort(ns.begin(), ns.end());
  auto at = [&](double q) { return ns[std::min(ns.size() - 1, static_cast<std::size_t>(q * ns.size()))]; };
  state.counters["p50_ns"] = at(0.50);
  state.counters["p90_ns"] = at(0.90);
  state.counters["p99_ns"] = at(0.99);
  state.counters["p999_ns"] = at(0.999);
  state.counters["max_ns"] = ns.back();
  state.counters["solves"] = static_cast<double>(solves);
}

void BM_Allocator(benchmark::State& state, std::string name, int m, int n, bool trajectory) {
  Family f = MakeFamily(m, n, trajectory, 20261213u + static_cast<unsigned>(m * 100 + n));
  auto allocator = ftalloc::reference::AllAllocators().Create(name);
  ftalloc::Solution solution;
  allocator->allocate(f.problem, &solution);  // first call sizes everything
  std::vector<double> ns;
  ns.reserve(1 << 20);
  long k = 0, iterations = 0, saturated = 0;
  for (auto _ : state) {
    f.problem.tau = f.demands[static_cast<std::size_t>(k % kProblems)];
    const auto start = std::chrono::steady_clock::now();
    allocator->allocate(f.problem, &solution);
    const auto stop = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(solution.u.data());
    if (ns.size() < ns.capacity()) ns.push_back(std::chrono::duration<double, std::nano>(stop - start).count());
    iterations += solution.iterations;
    saturated += ((solution.u.array() == f.problem.lower.array()) || (solution.u.array() == f.problem.upper.array())).any();
    ++k;
  }
  state.counters["iterations_mean"] = static_cast<double>(iterations) / std::max(1L, k);
  state.counters["saturated_share"] = static_cast<double>(saturated) / std::max(1L, k);
  Report(state, ns, k);
}

// Baselines: H = 2(γBᵀB + I), g = 2γBᵀτ.
void BM_Baseline(benchmark::State& state, int kind, int m, int n) {
  Family f = MakeFamily(m, n, false, 20261213u + static_cast<unsigned>(m * 100 + n));
  const Eigen::MatrixXd H = 2.0 * (f.problem.gamma * f.problem.B.transpose() * f.problem.B + Eigen::MatrixXd::Identity(n, n));
  Eigen::LLT<Eigen::MatrixXd> llt(n);
  llt.compute(H);
  const Eigen::MatrixXd pinv = f.problem.B.completeOrthogonalDecomposition().pseudoInverse();
  Eigen::VectorXd g(n), u(n);
  std::vector<double> ns;
  ns.reserve(1 << 20);
  long k = 0;
  for (auto _ : state) {
    const Eigen::VectorXd& tau = f.demands[static_cast<std::size_t>(k % kProblems)];
    const auto start = std::chrono::steady_clock::now();
    if (kind == 0) {  // cold: factor + solve
      llt.compute(H);
      g.noalias() = 2.0 * f.problem.gamma * f.problem.B.transpose() * tau;
      u = llt.solve(g);
    } else if (kind == 1) {  // warm: solve only
      g.noalias() = 2.0 * f.problem.gamma * f.problem.B.transpose() * tau;
      u = llt.solve(g);
    } else {  // floor: u = B⁺τ
      u.noalias() = pinv * tau;
    }
    const auto stop = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(u.data());
    if (ns.size() < ns.capacity()) ns.push_back(std::chrono::duration<double, std::nano>(stop - start).count());
    ++k;
  }
  Report(state, ns, k);
}

const int kSizes[][2] = {{3, 4}, {5, 8}, {6, 8}, {6, 16}, {6, 32}};

int RegisterAll() {
  const char* const kBaselines[] = {"baseline/llt-factor-solve", "baseline/llt-solve-only", "baseline/pinv-matvec"};
  for (const auto& size : kSizes) {
    const int m = size[0], n = size[1];
    const std::string tag = "(" + std::to_string(m) + "," + std::to_string(n) + ")";
    for (int kind = 0; kind < 3; ++kind) {
      benchmark::RegisterBenchmark((std::string(kBaselines[kind]) + "/" + tag).c_str(), BM_Baseline, kind, m, n);
    }
    for (const auto& entry : ftalloc::reference::AllAllocators().entries()) {
      for (bool trajectory : {false, true}) {
        const std::string set = trajectory ? "/warm-trajectory/" : "/cold-set/";
        benchmark::RegisterBenchmark((entry.name + set + tag).c_str(), BM_Allocator, entry.name, m, n, trajectory);
      }
    }
  }
  return 0;
}
const int kRegistered = RegisterAll();

}  // namespace

BENCHMARK_MAIN();
