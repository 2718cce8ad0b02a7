// One line per allocator of ftalloc::algorithms; every suite, benchmark and command picks
// them up from here.
#include "ftalloc/allocators.h"
#include "ftalloc/registry.h"

namespace ftalloc {

void RegisterBuiltinAllocators(Registry& registry) {
  using Method = PseudoInverseMethod;
  using Weights = PseudoInverseWeights;
  using Caching = PseudoInverseCaching;
  // eq. 37 with W = I, then with the fault weights: B⁺ formed in double while the vehicle stays.
  registry.Add([] { return MakePseudoInverse<double>(Method::kEigenMatrix, Weights::kUnit, Caching::kWhileSameActuators); });
  registry.Add([] { return MakePseudoInverse<double>(Method::kEigenMatrix, Weights::kFault, Caching::kWhileSameActuators); });
  registry.Add([] { return MakeClippedPseudoInverse<double>(); });
  registry.Add([] { return MakeRedistributedPseudoInverse<double>(); });
  registry.Add([] { return MakePseudoInverseQp<double>(); });
  registry.Add([] { return MakeActiveSetWls<double>(WarmStart::kCold); });
  registry.Add([] { return MakeActiveSetWls<double>(WarmStart::kWarm); });
  registry.Add([] { return MakeActiveSetSls<double>(ProblemClass::kMinNorm, WarmStart::kCold); });
  registry.Add([] { return MakeActiveSetSls<double>(ProblemClass::kMinNorm, WarmStart::kWarm); });
  registry.Add([] { return MakeActiveSetSls<double>(ProblemClass::kSls, WarmStart::kCold); });
  // The active-set solvers in float32 (normalised and converted at the boundary).
  registry.Add([] { return MakeActiveSetWls<float>(WarmStart::kCold); });
  registry.Add([] { return MakeActiveSetWls<float>(WarmStart::kWarm); });
  registry.Add([] { return MakeActiveSetSls<float>(ProblemClass::kMinNorm, WarmStart::kCold); });
  registry.Add([] { return MakeActiveSetSls<float>(ProblemClass::kMinNorm, WarmStart::kWarm); });
  registry.Add([] { return MakeActiveSetSls<float>(ProblemClass::kSls, WarmStart::kCold); });
  registry.Add([] { return MakePseudoInverseQp<float>(); });
  // eq. 38 and redistribution in float32: the same templates, B⁺ factored and applied in float.
  registry.Add([] { return MakeClippedPseudoInverse<float>(); });
  registry.Add([] { return MakeRedistributedPseudoInverse<float>(); });
  // The factored pseudo-inverses (eq. 37 by SVD, COD, Cholesky, precomputed, eigen), double then float.
  // Only kPrecomputed keeps its B⁺; the others show what their factorization costs per cycle.
  constexpr Method kMethods[] = {Method::kSvd, Method::kCod, Method::kCholesky, Method::kPrecomputed, Method::kEigen};
  const auto caching = [](Method method) {
    return method == Method::kPrecomputed ? Caching::kWhileSameActuators : Caching::kEveryCall;
  };
  for (const Method method : kMethods) {
    registry.Add([=] { return MakePseudoInverse<double>(method, Weights::kFault, caching(method)); });
  }
  for (const Method method : kMethods) {
    registry.Add([=] { return MakePseudoInverse<float>(method, Weights::kFault, caching(method)); });
  }
  // The plain pseudo-inverse (W = I) in float32: B⁺ by the SVD, formed once while B stays, as
  // "pseudo-inverse" keeps its B⁺ (and with the orthogonal floor 64 ε_f below the family's 1e-5).
  registry.Add([] { return MakePseudoInverse<float>(Method::kPrecomputed, Weights::kUnit, Caching::kWhileSameActuators); });
  // What autopilots run today: axis-priority allocation (one group by default: SLS; yaw after
  // the other axes) and PX4's multicopter sequential desaturation.
  // The vehicle's axis priorities, when it has them; prioritized-yaw-last is yaw last by name.
  const auto prioritized = [](WarmStart warm_start) {
    return [=](const AllocatorConfig& config) {
      return MakePrioritized(warm_start, PrioritizedOptions{.axis_priority = config.axis_priority});
    };
  };
  registry.Add([] { return MakePrioritized(WarmStart::kCold); }, prioritized(WarmStart::kCold));
  registry.Add([] { return MakePrioritized(WarmStart::kWarm); }, prioritized(WarmStart::kWarm));
  registry.Add([] {
    PrioritizedOptions yaw_last;
    yaw_last.yaw_last = true;
    return MakePrioritized(WarmStart::kCold, yaw_last);
  });
  registry.Add([] { return MakePx4SequentialDesaturation(); });
}

}  // namespace ftalloc
