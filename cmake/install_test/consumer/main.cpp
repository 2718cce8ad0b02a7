// A downstream application of the installed ftalloc::algorithms (public headers only). The
// install test builds it with the default flags and again with -march=native under ASan+UBSan:
// it checks that it and the library agree on Eigen's ABI settings, then allocates through the
// registry and a factory into its own structs, whose fixed-size Eigen members sit beside the
// Problem and Solution the library reads and resizes. Exits 0 when every answer is right.
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string_view>
#include <vector>

#include "ftalloc/allocators.h"
#include "ftalloc/eigen_abi.h"
#include "ftalloc/registry.h"

namespace {

// One allocation channel of the application. Eigen::Vector4d is 32 bytes (32-byte aligned
// under AVX), Matrix4d 128 (64-byte aligned under AVX-512): they move the library's objects.
struct Channel {
  char tag = 'c';
  Eigen::Matrix<double, 4, 1> command_filter = Eigen::Matrix<double, 4, 1>::Zero();
  ftalloc::Problem problem;
  Eigen::Matrix4d mixer = Eigen::Matrix4d::Identity();
  ftalloc::Solution solution;
  std::unique_ptr<ftalloc::Allocator> allocator;
};

void Print(const char* who, const ftalloc::EigenAbi& abi) {
  std::printf("consumer: %s EIGEN_MAX_ALIGN_BYTES=%d EIGEN_MAX_STATIC_ALIGN_BYTES=%d "
              "EIGEN_DEFAULT_ALIGN_BYTES=%d EIGEN_MALLOC_ALREADY_ALIGNED=%d\n",
              who, abi.max_align_bytes, abi.max_static_align_bytes, abi.default_align_bytes,
              abi.malloc_already_aligned ? 1 : 0);
}

// B u = τ with B = [1 1 0; 0 1 1], τ = (0.5, −0.25), |u| ≤ 1: the minimum-norm answer
// u* = Bᵀ(BBᵀ)⁻¹τ = (5/12, 1/12, −1/3) is inside the bounds, so every exact allocator meets it.
void SetProblem(ftalloc::Problem* problem) {
  problem->B.resize(2, 3);
  problem->B << 1, 1, 0, 0, 1, 1;
  problem->tau.resize(2);
  problem->tau << 0.5, -0.25;
  problem->lower = -Eigen::VectorXd::Ones(3);
  problem->upper = Eigen::VectorXd::Ones(3);
}

// Allocates twice into a solution the application sized first (the library frees the
// application's blocks and the application frees the library's), then checks u against u*.
bool Allocate(Channel* channel, double tolerance) {
  channel->solution.u = Eigen::VectorXd::Constant(7, 9.0);
  channel->solution.tau_achieved = Eigen::VectorXd::Zero(5);
  for (int cycle = 0; cycle < 2; ++cycle) {
    if (channel->allocator->allocate(channel->problem, &channel->solution) != ftalloc::Status::kExact) {
      const std::string_view name = channel->allocator->name(), message = channel->solution.message();
      std::printf("consumer: %.*s: %.*s\n", static_cast<int>(name.size()), name.data(),
                  static_cast<int>(message.size()), message.data());
      return false;
    }
  }
  const Eigen::Vector3d expected(5.0 / 12.0, 1.0 / 12.0, -1.0 / 3.0);
  channel->command_filter.head<3>() = channel->solution.u;
  channel->command_filter(3) = (channel->solution.tau_achieved - channel->problem.tau).norm();
  const Eigen::Vector4d mixed = channel->mixer * channel->command_filter;
  const double error = (mixed.head<3>() - expected).lpNorm<Eigen::Infinity>();
  const std::string_view name = channel->allocator->name();
  std::printf("consumer: %-24.*s |u - u*| = %.3g, |Bu - tau| = %.3g\n", static_cast<int>(name.size()),
              name.data(), error, mixed(3));
  return channel->tag == 'c' && error <= tolerance && mixed(3) <= tolerance;
}

}  // namespace

int main() {
  Print("library", ftalloc::LibraryEigenAbi());
  Print("consumer", ftalloc::kEigenAbiHere);
  if (!(ftalloc::LibraryEigenAbi() == ftalloc::kEigenAbiHere)) {
    std::printf("consumer: Eigen ABI mismatch: link against ftalloc::algorithms (find_package) "
                "so that its compile definitions apply\n");
    return 3;
  }
  // Registry names and the tolerance of each on u*: WLS (γ = 1e6) trades 1/γ of the demand.
  const std::vector<std::pair<const char*, double>> cases = {
      {"weighted-pseudo-inverse", 1e-12}, {"active-set-min-norm", 1e-12},
      {"warm-active-set-wls", 1e-5},      {"active-set-sls", 1e-9},
      {"pseudo-inverse-qp", 1e-9},        {"active-set-wls-f32", 1e-5}};
  std::vector<Channel> channels;
  for (const auto& [name, tolerance] : cases) {
    Channel& channel = channels.emplace_back();
    channel.allocator = ftalloc::Registry::Global().Create(name);
    if (channel.allocator == nullptr) {
      std::printf("consumer: %s is not registered\n", name);
      return 1;
    }
    SetProblem(&channel.problem);
  }
  int failed = 0;
  for (std::size_t i = 0; i < channels.size(); ++i) failed += Allocate(&channels[i], cases[i].second) ? 0 : 1;

  auto channel = std::make_unique<Channel>();  // on the heap: over-aligned new of the members
  ftalloc::ActiveSetWlsOptions options = ftalloc::ActiveSetWlsOptionsFor<double>();
  options.active_set.max_iterations = 40;
  channel->allocator = ftalloc::MakeActiveSetWls<double>(ftalloc::WarmStart::kWarm, options);
  SetProblem(&channel->problem);
  failed += Allocate(channel.get(), 1e-5) ? 0 : 1;
  channels.clear();  // the application frees what the library allocated

  std::printf("consumer: %zu allocators installed, %d of %zu checks failed\n",
              ftalloc::Registry::Global().entries().size(), failed, cases.size() + 1);
  return failed == 0 ? 0 : 1;
}
