// The per-cycle shortcuts of Allocator::allocate() and the pseudo-inverses keep their results:
// printf-free messages write printf's bytes, and the B⁺ cache keyed on the actuators' id still
// sees a B or a weight the caller changed in place.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "ftalloc/registry.h"
#include "ftalloc/status.h"

namespace ftalloc {
namespace {

std::string Printf(const char* format, double value, int precision) {
  char text[256];
  std::snprintf(text, sizeof text, format, precision, value);
  return text;
}

std::string Appended(double value, int precision) {
  Solution solution;
  solution.AppendText("[");
  solution.AppendGeneral(value, precision);
  solution.AppendText("]");
  return std::string(solution.message());
}

TEST(PerCyclePath, AppendGeneralWritesPrintfsDigits) {
  std::mt19937_64 random(20261213);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < 200000; ++k) {
    const double v = unit(random);
    const int precision = 1 + k % 6;
    // Plain values, values a decade or four lower, and values on both sides of a rounding tie.
    const double tie = (std::floor(v * 1e4) + 0.5) / 1e4;
    for (double x : {v, -v, v * 1e-3, v * 1e-5, tie, std::nextafter(tie, 0.0), std::nextafter(tie, 1.0)}) {
      ASSERT_EQ(Appended(x, 4), Printf("[%.*g]", x, 4)) << x;
      ASSERT_EQ(Appended(x, precision), Printf("[%.*g]", x, precision)) << x << " at precision " << precision;
    }
  }
  for (double x : {0.0, -0.0, 1.0, 1e-4, std::nextafter(1e-4, 0.0), 0.1, std::nextafter(0.1, 0.0), 0.99995,
                   std::nextafter(1.0, 0.0), 1e-5, 123456.0, HUGE_VAL, -HUGE_VAL, std::nan("")}) {
    for (int precision = 1; precision <= 8; ++precision) {
      EXPECT_EQ(Appended(x, precision), Printf("[%.*g]", x, precision)) << x << " at precision " << precision;
    }
  }
}

TEST(PerCyclePath, AppendersTruncateAsAppendMessage) {
  Solution by_pieces, by_printf;
  for (int k = 0; k < 40; ++k) {
    by_pieces.AppendText("; step ");
    by_pieces.AppendInteger(-1234567L * k);
    by_pieces.AppendGeneral(0.123456 / (k + 1), 4);
    by_printf.AppendMessage("; step %ld%.4g", -1234567L * k, 0.123456 / (k + 1));
    ASSERT_EQ(by_pieces.message(), by_printf.message()) << "after " << k + 1 << " appends";
  }
  EXPECT_EQ(by_pieces.message().size(), 255u);  // the buffer, less its terminator
}

// A B (or a weight) changed in place by the caller must reach B⁺, although the actuators' id
// lets a same-vehicle cycle skip comparing B a second time.
TEST(PerCyclePath, ChangedInPlaceProblemIsSeenByTheCachedPseudoInverse) {
  Problem problem;
  problem.B = Eigen::MatrixXd{{1.0, 0.5, -0.3, 0.2}, {0.1, 1.0, 0.4, -0.6}, {0.0, 0.2, 1.0, 0.7}};
  problem.tau = Eigen::Vector3d(0.3, -0.2, 0.1);
  problem.lower = Eigen::VectorXd::Constant(4, -1.0);
  problem.upper = Eigen::VectorXd::Constant(4, 1.0);
  for (const char* name : {"pseudo-inverse", "weighted-pseudo-inverse", "clipped-pseudo-inverse",
                           "redistributed-pseudo-inverse", "precomputed-pseudo-inverse",
                           "precomputed-pseudo-inverse-f32", "pseudo-inverse-f32"}) {
    auto cached = Registry::Global().Create(name);
    ASSERT_NE(cached, nullptr) << name;
    Solution solution;
    Problem p = problem;
    cached->allocate(p, &solution);
    ASSERT_TRUE(solution.IsUsable()) << name;
    cached->allocate(p, &solution);  // the same actuators: B⁺ from the cache
    p.B(1, 2) = -0.9;                  // changed in place
    p.actuator_weight = Eigen::Vector4d(1.0, 2.0, 1.0, 0.5);
    cached->allocate(p, &solution);
    auto fresh = Registry::Global().Create(name);
    Solution expected;
    fresh->allocate(p, &expected);
    EXPECT_EQ(solution.status, expected.status) << name;
    for (Eigen::Index j = 0; j < 4; ++j) EXPECT_EQ(solution.u[j], expected.u[j]) << name << " u[" << j << "]";
    EXPECT_EQ(solution.message(), expected.message()) << name;
  }
}

}  // namespace
}  // namespace ftalloc
