// WLS problems in the active set's own form (d, c given in inverse form) for the tests that drive
// BasicBoxActiveSet directly, in double or float, and a byte-for-byte comparison of results.
#pragma once

#include <Eigen/Core>
#include <cstring>

#include "box_active_set.h"
#include "random_problems.h"

namespace ftalloc::test {

template <typename Scalar>
using MatrixOf = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
template <typename Scalar>
using VectorOf = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
using States = Eigen::Matrix<BoundState, Eigen::Dynamic, 1>;  // a working set

// The same shape and the same bytes (−0 and +0 differ; a NaN equals only its own bits).
template <typename A, typename B>
bool SameBits(const A& a, const B& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(typename A::Scalar) * static_cast<std::size_t>(a.size())) == 0;
}

template <typename Scalar>
struct WlsProblem {
  MatrixOf<Scalar> B;
  VectorOf<Scalar> lower, upper, preferred, d, c;
};

// B ∈ U[−1, 1]^{m×n}, bounds [−1, 1], u_p ∈ U[−0.2, 0.2], d = 1/w_u², c = 1/(γ w_v²) with the
// weights in [0.5, 2]. `twins`: column 1 a copy of column 0 up to 1e-9 (n ≥ 2).
template <typename Scalar>
WlsProblem<Scalar> RandomWls(Rng& rng, int m, int n, double gamma, bool twins = false) {
  WlsProblem<Scalar> p;
  Eigen::MatrixXd B = RandomMatrix(rng, m, n);
  if (twins && n >= 2) B.col(1) = B.col(0) * (1.0 + 1e-9);
  p.B = B.cast<Scalar>();
  p.lower = VectorOf<Scalar>::Constant(n, Scalar(-1));
  p.upper = VectorOf<Scalar>::Constant(n, Scalar(1));
  p.preferred = RandomVector(rng, n, -0.2, 0.2).cast<Scalar>();
  p.d = RandomVector(rng, n, 0.5, 2.0).cwiseAbs2().cwiseInverse().cast<Scalar>();
  p.c = (gamma * RandomVector(rng, m, 0.5, 2.0).cwiseAbs2()).cwiseInverse().cast<Scalar>();
  return p;
}

// Demands τ = B u* around and beyond the attainable set: u* ∈ s·U[−1, 1]ⁿ, s from 0.5 to 4.
template <typename Scalar>
VectorOf<Scalar> RandomDemand(Rng& rng, const WlsProblem<Scalar>& p) {
  const double reach = Uniform(rng, 0.5, 4.0);
  return (p.B.template cast<double>() * RandomVector(rng, static_cast<int>(p.B.cols()), -reach, reach))
      .template cast<Scalar>();
}

}  // namespace ftalloc::test
