// Solution::diagnostics: what happened in a solve, as fields, on problems small enough to know
// the answer by hand; reset by the next allocate().
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "ftalloc/registry.h"

namespace ftalloc {
namespace {

// B = [1 1 1], τ = 2.4, box [−1, 1]³, W_u = (0.5, 1, 1): eq. 37 puts 2.4·4/6 = 1.6 on actuator 0
// (W⁻¹ = 4, 1, 1), beyond its bound.
Problem OneSaturating() {
  Problem p;
  p.B = Eigen::RowVector3d(1.0, 1.0, 1.0);
  p.tau = Eigen::VectorXd::Constant(1, 2.4);
  p.lower = Eigen::Vector3d::Constant(-1.0);
  p.upper = Eigen::Vector3d::Constant(1.0);
  p.actuator_weight = Eigen::Vector3d(0.5, 1.0, 1.0);
  return p;
}

Solution Solve(const std::string& name, const Problem& problem) {
  Solution s;
  std::unique_ptr<Allocator> allocator = Registry::Global().Create(name);
  EXPECT_NE(allocator, nullptr) << name;
  if (allocator != nullptr) allocator->allocate(problem, &s);
  return s;
}

TEST(Diagnostics, ClippedPseudoInverseCountsTheClippedActuator) {
  const Solution s = Solve("clipped-pseudo-inverse", OneSaturating());
  EXPECT_EQ(s.diagnostics.clipped, 1) << s.message();
}

TEST(Diagnostics, RedistributedPseudoInverseCountsTheFixedActuator) {
  const Solution s = Solve("redistributed-pseudo-inverse", OneSaturating());
  EXPECT_EQ(s.status, Status::kExact);
  EXPECT_EQ(s.diagnostics.fixed_at_bound, 1) << s.message();
}

// The shortened step: u = α·1.6 on actuator 0 hits its bound 1 at α = 1/1.6 = 0.625.
TEST(Diagnostics, ShortenedPseudoInverseGivesTheStepFraction) {
  const Solution s = Solve("weighted-pseudo-inverse", OneSaturating());
  EXPECT_NEAR(s.diagnostics.step_fraction, 0.625, 1e-12) << s.message();
}

// τ = 4 is beyond the box's reach (3): the SLS answer, all three at their upper bound.
TEST(Diagnostics, MinNormSaysTheAnswerIsTheClosestAttainable) {
  Problem p = OneSaturating();
  p.tau[0] = 4.0;
  for (const char* name : {"active-set-min-norm", "active-set-sls"}) {
    const Solution s = Solve(name, p);
    EXPECT_EQ(s.status, Status::kBestEffort) << name;
    EXPECT_TRUE(s.diagnostics.closest_attainable) << name;
    EXPECT_FALSE(s.diagnostics.penalty_stage) << name;
  }
}

TEST(Diagnostics, RatePinnedActuatorsAreCounted) {
  Problem p = OneSaturating();
  p.previous_command = Eigen::Vector3d(3.0, 0.0, 0.0);  // 2 outside the box, a rate step of 1
  p.rate_limit = Eigen::Vector3d::Constant(10.0);
  p.cycle_time = 0.1;
  const Solution s = Solve("active-set-wls", p);
  EXPECT_EQ(s.diagnostics.rate_pinned, 1) << s.message();
  EXPECT_EQ(s.diagnostics.first_rate_pinned, 0);
}

TEST(Diagnostics, AreResetByTheNextSolve) {
  std::unique_ptr<Allocator> allocator = Registry::Global().Create("clipped-pseudo-inverse");
  Solution s;
  allocator->allocate(OneSaturating(), &s);
  ASSERT_EQ(s.diagnostics.clipped, 1);
  Problem inside = OneSaturating();
  inside.tau[0] = 0.3;
  allocator->allocate(inside, &s);
  EXPECT_EQ(s.diagnostics.clipped, 0);
  EXPECT_EQ(s.diagnostics.step_fraction, 1.0);
  EXPECT_FALSE(s.diagnostics.closest_attainable);
}


// The message's words come from the fields, in one fixed order, "; "-separated after the
// allocator's own text; written once, on the first read.
TEST(Diagnostics, MessageIsWrittenFromTheFields) {
  Solution s;
  s.tau_achieved = Eigen::VectorXd::Zero(3);
  s.SetMessage("ceres");
  s.diagnostics.clipped = 2;
  s.diagnostics.penalty_stage = true;
  s.diagnostics.rate_pinned = 1;
  s.diagnostics.first_rate_pinned = 5;
  s.rank = 2;
  s.unreachable_axes = 0b100;
  EXPECT_EQ(std::string(s.message()),
            "ceres; 2 actuator(s) clipped; rank 2 < 3 axes after faults "
            "(unreachable axes: 2); penalty-stage answer (the exact stage failed): the effort only "
            "approximately least; rate box misses the position box for 1 actuator(s) (first 5): at "
            "the nearest bound");
  EXPECT_EQ(std::string(s.message()), std::string(s.message()));  // not written twice
}

TEST(Diagnostics, NothingSetWritesNothing) {
  Solution s;
  s.tau_achieved = Eigen::VectorXd::Zero(3);
  EXPECT_EQ(std::string(s.message()), "");
}

// A dependent row: the SVD pseudo-inverse drops one direction; the message names it after the
// rank it used.
TEST(Diagnostics, FactoredPseudoInverseNamesTheDroppedAxis) {
  Problem p;
  p.B = Eigen::Matrix<double, 2, 3>{{1.0, 0.0, 1.0}, {2.0, 0.0, 2.0}};
  p.tau = Eigen::Vector2d(0.1, 0.2);
  p.lower = Eigen::Vector3d::Constant(-1.0);
  p.upper = Eigen::Vector3d::Constant(1.0);
  const Solution s = Solve("svd-pseudo-inverse", p);
  ASSERT_NE(s.diagnostics.dropped_axes, 0u) << s.message();
  EXPECT_EQ(s.rank, 1);
  EXPECT_NE(std::string(s.message()).find("rank 1 < 2 axes after faults; dropped axes (sigma <= "), std::string::npos)
      << s.message();
}

TEST(Diagnostics, AllocateWritesTheMessageFromTheFields) {
  const Solution s = Solve("clipped-pseudo-inverse", OneSaturating());
  ASSERT_EQ(s.diagnostics.clipped, 1);
  EXPECT_EQ(std::string(s.message()), "1 actuator(s) clipped");
}

}  // namespace
}  // namespace ftalloc
