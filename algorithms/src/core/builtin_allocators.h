// The allocators of ftalloc::algorithms, one line each, numbered in registration order.
// MakeBuiltin<k>() creates allocator k alone, so that a program naming one index links only
// that allocator (the per-allocator images of embedded/); RegisterBuiltinAllocators adds them
// all. `config` is read by the allocators registered as taking AllocatorConfig.
#pragma once

#include <memory>

#include "ftalloc/allocators.h"
#include "ftalloc/registry.h"
#include "pseudo_inverse.h"

namespace ftalloc::builtin {

template <int k>
std::unique_ptr<Allocator> MakeBuiltin(const AllocatorConfig& config = {});
template <int k>
inline constexpr bool kTakesAxisPriority = false;

using Method = PseudoInverseMethod;
using Weights = PseudoInverseWeights;
using Caching = PseudoInverseCaching;

inline PrioritizedOptions YawLast() {
  PrioritizedOptions options;
  options.yaw_last = true;
  return options;
}

// A factored pseudo-inverse with its method fixed here, so that an image of it links that
// method's factorization alone (MakePseudoInverse takes the method at run time).
template <typename Scalar, PseudoInverseMethod M>
std::unique_ptr<Allocator> MakeFactored(Weights weights, Caching caching) {
  return std::make_unique<BasicPseudoInverseAllocator<Scalar>>(kMethod<M>, weights, caching);
}

#define FTALLOC_BUILTIN(index, ...)                                                      \
  template <>                                                                            \
  inline std::unique_ptr<Allocator> MakeBuiltin<index>([[maybe_unused]] const AllocatorConfig& config) { \
    return __VA_ARGS__;                                                                  \
  }
#define FTALLOC_BUILTIN_CONFIGURED(index, make) \
  FTALLOC_BUILTIN(index, make)                  \
  template <>                                   \
  inline constexpr bool kTakesAxisPriority<index> = true;

// eq. 37 with W = I, then with the fault weights: B⁺ formed in double while the vehicle stays.
FTALLOC_BUILTIN(0, MakeFactored<double, Method::kEigenMatrix>(Weights::kUnit, Caching::kWhileSameActuators))
FTALLOC_BUILTIN(1, MakeFactored<double, Method::kEigenMatrix>(Weights::kFault, Caching::kWhileSameActuators))
FTALLOC_BUILTIN(2, MakeClippedPseudoInverse<double>())
FTALLOC_BUILTIN(3, MakeRedistributedPseudoInverse<double>())
FTALLOC_BUILTIN(4, MakePseudoInverseQp<double>())
FTALLOC_BUILTIN(5, MakeActiveSetWls<double>(WarmStart::kCold))
FTALLOC_BUILTIN(6, MakeActiveSetWls<double>(WarmStart::kWarm))
FTALLOC_BUILTIN(7, MakeActiveSetSls<double>(ProblemClass::kMinNorm, WarmStart::kCold))
FTALLOC_BUILTIN(8, MakeActiveSetSls<double>(ProblemClass::kMinNorm, WarmStart::kWarm))
FTALLOC_BUILTIN(9, MakeActiveSetSls<double>(ProblemClass::kSls, WarmStart::kCold))
// The active-set solvers in float32 (normalised and converted at the boundary).
FTALLOC_BUILTIN(10, MakeActiveSetWls<float>(WarmStart::kCold))
FTALLOC_BUILTIN(11, MakeActiveSetWls<float>(WarmStart::kWarm))
FTALLOC_BUILTIN(12, MakeActiveSetSls<float>(ProblemClass::kMinNorm, WarmStart::kCold))
FTALLOC_BUILTIN(13, MakeActiveSetSls<float>(ProblemClass::kMinNorm, WarmStart::kWarm))
FTALLOC_BUILTIN(14, MakeActiveSetSls<float>(ProblemClass::kSls, WarmStart::kCold))
FTALLOC_BUILTIN(15, MakePseudoInverseQp<float>())
// eq. 38 and redistribution in float32: the same templates, B⁺ factored and applied in float.
FTALLOC_BUILTIN(16, MakeClippedPseudoInverse<float>())
FTALLOC_BUILTIN(17, MakeRedistributedPseudoInverse<float>())
// The factored pseudo-inverses (eq. 37 by SVD, COD, Cholesky, precomputed, eigen), double then
// float. Only kPrecomputed keeps its B⁺; the others show what their factorization costs per cycle.
FTALLOC_BUILTIN(18, MakeFactored<double, Method::kSvd>(Weights::kFault, Caching::kEveryCall))
FTALLOC_BUILTIN(19, MakeFactored<double, Method::kCod>(Weights::kFault, Caching::kEveryCall))
FTALLOC_BUILTIN(20, MakeFactored<double, Method::kCholesky>(Weights::kFault, Caching::kEveryCall))
FTALLOC_BUILTIN(21, MakeFactored<double, Method::kPrecomputed>(Weights::kFault, Caching::kWhileSameActuators))
FTALLOC_BUILTIN(22, MakeFactored<double, Method::kEigen>(Weights::kFault, Caching::kEveryCall))
FTALLOC_BUILTIN(23, MakeFactored<float, Method::kSvd>(Weights::kFault, Caching::kEveryCall))
FTALLOC_BUILTIN(24, MakeFactored<float, Method::kCod>(Weights::kFault, Caching::kEveryCall))
FTALLOC_BUILTIN(25, MakeFactored<float, Method::kCholesky>(Weights::kFault, Caching::kEveryCall))
FTALLOC_BUILTIN(26, MakeFactored<float, Method::kPrecomputed>(Weights::kFault, Caching::kWhileSameActuators))
FTALLOC_BUILTIN(27, MakeFactored<float, Method::kEigen>(Weights::kFault, Caching::kEveryCall))
// The plain pseudo-inverse (W = I) in float32: B⁺ by the SVD, formed once while B stays, as
// "pseudo-inverse" keeps its B⁺ (and with the orthogonal floor 64 ε_f below the family's 1e-5).
FTALLOC_BUILTIN(28, MakeFactored<float, Method::kPrecomputed>(Weights::kUnit, Caching::kWhileSameActuators))
// What autopilots run today: axis-priority allocation (one group by default: SLS; the vehicle's
// axis priorities when it has them; yaw after the other axes by name) and PX4's multicopter
// sequential desaturation.
FTALLOC_BUILTIN_CONFIGURED(29, MakePrioritized(WarmStart::kCold, PrioritizedOptions{.axis_priority = config.axis_priority}))
FTALLOC_BUILTIN_CONFIGURED(30, MakePrioritized(WarmStart::kWarm, PrioritizedOptions{.axis_priority = config.axis_priority}))
FTALLOC_BUILTIN(31, MakePrioritized(WarmStart::kCold, YawLast()))
FTALLOC_BUILTIN(32, MakePx4SequentialDesaturation())
// WLS by the plain active set of small code, double then float (the flight controllers' pick).
FTALLOC_BUILTIN(33, MakeCompactWls<double>())
FTALLOC_BUILTIN(34, MakeCompactWls<float>())

#undef FTALLOC_BUILTIN_CONFIGURED
#undef FTALLOC_BUILTIN

inline constexpr int kCount = 35;  // FTALLOC_BUILTIN lines above; embedded/CMakeLists.txt counts them too

}  // namespace ftalloc::builtin
