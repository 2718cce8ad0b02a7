// The factories of allocators.h: each builds the class that implements a registered name.
#include "active_set.h"
#include "compact_wls_allocator.h"
#include "ftalloc/allocators.h"
#include "prioritized_allocator.h"
#include "pseudo_inverse.h"
#include "pseudo_inverse_qp.h"
#include "px4_sequential_desaturation.h"

namespace ftalloc {

template <typename Scalar>
std::unique_ptr<Allocator> MakeActiveSetWls(WarmStart warm_start, const ActiveSetWlsOptions& options) {
  return std::make_unique<BasicActiveSetWlsAllocator<Scalar>>(warm_start, options);
}

template <typename Scalar>
std::unique_ptr<Allocator> MakeCompactWls(const CompactWlsOptions& options) {
  return std::make_unique<BasicCompactWlsAllocator<Scalar>>(options);
}

template <typename Scalar>
std::unique_ptr<Allocator> MakeActiveSetSls(ProblemClass declared, WarmStart warm_start,
                                            const ActiveSetSlsOptions& options) {
  return std::make_unique<BasicActiveSetSlsAllocator<Scalar>>(declared, warm_start, options);
}

template <typename Scalar>
std::unique_ptr<Allocator> MakePseudoInverse(PseudoInverseMethod method, PseudoInverseWeights weights,
                                             PseudoInverseCaching caching, const PseudoInverseOptions& options) {
  return std::make_unique<BasicPseudoInverseAllocator<Scalar>>(method, weights, caching, options);
}

template <typename Scalar>
std::unique_ptr<Allocator> MakeClippedPseudoInverse(const PseudoInverseOptions& options) {
  return std::make_unique<BasicClippedPseudoInverseAllocator<Scalar>>(options);
}

template <typename Scalar>
std::unique_ptr<Allocator> MakeRedistributedPseudoInverse(const RedistributedPseudoInverseOptions& options) {
  return std::make_unique<BasicRedistributedPseudoInverseAllocator<Scalar>>(options);
}

template <typename Scalar>
std::unique_ptr<Allocator> MakePseudoInverseQp(const ActiveSetSlsOptions& options) {
  return std::make_unique<BasicPseudoInverseQpAllocator<Scalar>>(options);
}

std::unique_ptr<Allocator> MakePrioritized(WarmStart warm_start, const PrioritizedOptions& options) {
  return std::make_unique<PrioritizedAllocator>(warm_start, options);
}

std::unique_ptr<Allocator> MakePx4SequentialDesaturation(const Px4DesaturationOptions& options) {
  return std::make_unique<Px4SequentialDesaturationAllocator>(options);
}

#define FTALLOC_INSTANTIATE_FACTORIES(Scalar)                                                              \
  template std::unique_ptr<Allocator> MakeActiveSetWls<Scalar>(WarmStart, const ActiveSetWlsOptions&);   \
  template std::unique_ptr<Allocator> MakeCompactWls<Scalar>(const CompactWlsOptions&);                  \
  template std::unique_ptr<Allocator> MakeActiveSetSls<Scalar>(ProblemClass, WarmStart,                  \
                                                               const ActiveSetSlsOptions&);              \
  template std::unique_ptr<Allocator> MakePseudoInverse<Scalar>(PseudoInverseMethod, PseudoInverseWeights, \
                                                                PseudoInverseCaching,                    \
                                                                const PseudoInverseOptions&);            \
  template std::unique_ptr<Allocator> MakeClippedPseudoInverse<Scalar>(const PseudoInverseOptions&);     \
  template std::unique_ptr<Allocator> MakeRedistributedPseudoInverse<Scalar>(                            \
      const RedistributedPseudoInverseOptions&);                                                         \
  template std::unique_ptr<Allocator> MakePseudoInverseQp<Scalar>(const ActiveSetSlsOptions&);
FTALLOC_INSTANTIATE_FACTORIES(double)
FTALLOC_INSTANTIATE_FACTORIES(float)
#undef FTALLOC_INSTANTIATE_FACTORIES

}  // namespace ftalloc
