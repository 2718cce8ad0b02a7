// Eigen types of the active-set solvers in a chosen scalar (double, or float for the "-f32"
// allocators): dynamic n-sized storage and the fixed-capacity m×m storage of kMaxAxes.
#pragma once

#include <Eigen/Core>

#include "ftalloc/problem.h"

namespace ftalloc {

template <typename Scalar>
struct ScalarTypes {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;                 // m×n
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;                              // n
  using AxisVector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxAxes, 1>;  // m
  using AxisMatrix =
      Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxAxes, kMaxAxes>;  // m×m
};

}  // namespace ftalloc
