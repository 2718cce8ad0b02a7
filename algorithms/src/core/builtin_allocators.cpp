// One line per allocator of ftalloc::algorithms; every suite, benchmark and command picks
// them up from here.
#include "ftalloc/active_set.h"
#include "ftalloc/pseudo_inverse.h"
#include "ftalloc/pseudo_inverse_qp.h"
#include "ftalloc/registry.h"

namespace ftalloc {

template <typename T>
static std::unique_ptr<Allocator> Make() {
  return std::make_unique<T>();
}

void RegisterBuiltinAllocators(Registry& registry) {
  using Method = PseudoInverseMethod;
  using Weights = PseudoInverseWeights;
  using Caching = PseudoInverseCaching;
  // eq. 37 with W = I, then with the fault weights: B⁺ formed in double while the vehicle stays.
  registry.Add([] {
    return std::make_unique<PseudoInverseAllocator>(Method::kEigenMatrix, Weights::kUnit, Caching::kWhileSameActuators);
  });
  registry.Add([] {
    return std::make_unique<PseudoInverseAllocator>(Method::kEigenMatrix, Weights::kFault, Caching::kWhileSameActuators);
  });
  registry.Add(Make<ClippedPseudoInverseAllocator>);
  registry.Add(Make<RedistributedPseudoInverseAllocator>);
  registry.Add([] { return std::make_unique<PseudoInverseQpAllocator>(); });
  registry.Add([] { return std::make_unique<ActiveSetWlsAllocator>(WarmStart::kCold); });
  registry.Add([] { return std::make_unique<ActiveSetWlsAllocator>(WarmStart::kWarm); });
  registry.Add([] { return std::make_unique<ActiveSetSlsAllocator>(ProblemClass::kMinNorm, WarmStart::kCold); });
  registry.Add([] { return std::make_unique<ActiveSetSlsAllocator>(ProblemClass::kMinNorm, WarmStart::kWarm); });
  registry.Add([] { return std::make_unique<ActiveSetSlsAllocator>(ProblemClass::kSls, WarmStart::kCold); });
  // The active-set solvers in float32 (normalised and converted at the boundary).
  registry.Add([] { return std::make_unique<BasicActiveSetWlsAllocator<float>>(WarmStart::kCold); });
  registry.Add([] { return std::make_unique<BasicActiveSetWlsAllocator<float>>(WarmStart::kWarm); });
  registry.Add([] { return std::make_unique<BasicActiveSetSlsAllocator<float>>(ProblemClass::kMinNorm, WarmStart::kCold); });
  registry.Add([] { return std::make_unique<BasicActiveSetSlsAllocator<float>>(ProblemClass::kMinNorm, WarmStart::kWarm); });
  registry.Add([] { return std::make_unique<BasicActiveSetSlsAllocator<float>>(ProblemClass::kSls, WarmStart::kCold); });
  registry.Add(Make<BasicPseudoInverseQpAllocator<float>>);
  // eq. 38 and redistribution in float32: the same templates, B⁺ factored and applied in float.
  registry.Add(Make<BasicClippedPseudoInverseAllocator<float>>);
  registry.Add(Make<BasicRedistributedPseudoInverseAllocator<float>>);
  // The factored pseudo-inverses (eq. 37 by SVD, COD, Cholesky, precomputed, eigen), double then float.
  // Only kPrecomputed keeps its B⁺; the others show what their factorization costs per cycle.
  constexpr Method kMethods[] = {Method::kSvd, Method::kCod, Method::kCholesky, Method::kPrecomputed, Method::kEigen};
  const auto caching = [](Method method) {
    return method == Method::kPrecomputed ? Caching::kWhileSameActuators : Caching::kEveryCall;
  };
  for (const Method method : kMethods) {
    registry.Add([=] { return std::make_unique<PseudoInverseAllocator>(method, Weights::kFault, caching(method)); });
  }
  for (const Method method : kMethods) {
    registry.Add([=] {
      return std::make_unique<BasicPseudoInverseAllocator<float>>(method, Weights::kFault, caching(method));
    });
  }
  // The plain pseudo-inverse (W = I) in float32: B⁺ by the SVD, formed once while B stays, as
  // "pseudo-inverse" keeps its B⁺ (and with the orthogonal floor 64 ε_f below the family's 1e-5).
  registry.Add([] {
    return std::make_unique<BasicPseudoInverseAllocator<float>>(Method::kPrecomputed, Weights::kUnit,
                                                                Caching::kWhileSameActuators);
  });
}

}  // namespace ftalloc
