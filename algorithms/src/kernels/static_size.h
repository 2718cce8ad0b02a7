// Small kernels at a compile-time size: WithStaticSize(k, f) calls f with
// std::integral_constant<int, k> for k = 1…kMaxAxes (6), else with the run-time value, so that
// f's loops over `size` unroll completely instead of paying loop control and alias checks. The
// operations and their order are those of the loop either way: the results are the same bits.
#pragma once

#include <Eigen/Core>
#include <type_traits>
#include <utility>

#include "ftalloc/problem.h"

namespace ftalloc::internal {

// Inlined where it is called (always_inline): a call per use would cost what it saves.
// With FTALLOC_SMALL_KERNELS, f gets the run-time size always: one copy of each kernel instead
// of seven, for flash (the same results).
template <typename F>
[[gnu::always_inline]] inline decltype(auto) WithStaticSize(Eigen::Index k, F&& f) {
  static_assert(kMaxAxes == 6, "WithStaticSize lists the sizes 1…kMaxAxes");
#if FTALLOC_SMALL_KERNELS
  return f(k);
#endif
  switch (k) {
    case 1: return f(std::integral_constant<int, 1>{});
    case 2: return f(std::integral_constant<int, 2>{});
    case 3: return f(std::integral_constant<int, 3>{});
    case 4: return f(std::integral_constant<int, 4>{});
    case 5: return f(std::integral_constant<int, 5>{});
    case 6: return f(std::integral_constant<int, 6>{});
    default: return f(k);
  }
}

// f(integral_constant<int, 0>{}, …, integral_constant<int, M − 1>{}): a loop of M trips at a
// compile-time M, written as a fold over the pack — ((sum += a[i] * b[i]), ...) — is unrolled
// completely, in the loop's order. GCC at -O2 keeps an M-trip loop as a loop (for M = 6 and
// double, three packet trips with a counter and the accumulators on the stack), and ignores an
// unroll pragma inside these lambdas. Same operations, same order: the same bits.
template <int M, typename F>
[[gnu::always_inline]] inline decltype(auto) ForEachAxis(std::integral_constant<int, M>, F&& f) {
  return [&]<int... I>(std::integer_sequence<int, I...>) -> decltype(auto) {
    return f(std::integral_constant<int, I>{}...);
  }(std::make_integer_sequence<int, M>{});
}

}  // namespace ftalloc::internal
