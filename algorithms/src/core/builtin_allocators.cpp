// One line per allocator of ftalloc::algorithms; every suite, benchmark and command picks
// them up from here.
#include "ftalloc/active_set.h"
#include "ftalloc/factored_pseudo_inverse_allocator.h"
#include "ftalloc/pseudo_inverse.h"
#include "ftalloc/pseudo_inverse_qp_f32.h"
#include "ftalloc/registry.h"
#include "prioritized_allocator.h"
#include "px4_sequential_desaturation.h"

namespace ftalloc {

template <typename T>
static std::unique_ptr<Allocator> Make() {
  return std::make_unique<T>();
}

void RegisterBuiltinAllocators(Registry& registry) {
  registry.Add(Make<PseudoInverseAllocator>);
  registry.Add(Make<WeightedPseudoInverseAllocator>);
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
  registry.Add([] { return std::make_unique<PseudoInverseQpF32Allocator>(); });
  // eq. 38 and redistribution in float32: the same templates, B⁺ factored and applied in float.
  registry.Add(Make<BasicClippedPseudoInverseAllocator<float>>);
  registry.Add(Make<BasicRedistributedPseudoInverseAllocator<float>>);
  // The factored pseudo-inverses (eq. 37 by SVD, COD, Cholesky, precomputed, eigen), double then float.
  constexpr PseudoInverseMethod kMethods[] = {PseudoInverseMethod::kSvd, PseudoInverseMethod::kCod,
                                              PseudoInverseMethod::kCholesky, PseudoInverseMethod::kPrecomputed,
                                              PseudoInverseMethod::kEigen};
  for (const PseudoInverseMethod method : kMethods) {
    registry.Add([method] { return std::make_unique<FactoredPseudoInverseAllocator<double>>(method); });
  }
  for (const PseudoInverseMethod method : kMethods) {
    registry.Add([method] { return std::make_unique<FactoredPseudoInverseAllocator<float>>(method); });
  }
  // The plain pseudo-inverse (W = I) in float32: B⁺ by the SVD, formed once while B stays, as
  // "pseudo-inverse" keeps its B⁺ (and with the orthogonal floor 64 ε_f below the family's 1e-5).
  registry.Add([] {
    return std::make_unique<FactoredPseudoInverseAllocator<float>>(PseudoInverseMethod::kPrecomputed,
                                                                   PseudoInverseWeights::kUnit);
  });
  // What autopilots run today: axis-priority allocation (one group by default: SLS; yaw after
  // the other axes) and PX4's multicopter sequential desaturation.
  registry.Add([] { return std::make_unique<PrioritizedAllocator>(WarmStart::kCold); });
  registry.Add([] { return std::make_unique<PrioritizedAllocator>(WarmStart::kWarm); });
  registry.Add([] { return std::make_unique<PrioritizedAllocator>(WarmStart::kCold, PrioritizedOptions{.yaw_last = true}); });
  registry.Add(Make<Px4SequentialDesaturationAllocator>);
}

}  // namespace ftalloc
