// The peer adapters: registered under the names the build lists, and answering as active-set-wls
// does on WLS problems with and without faults (the property suites check them at large).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <string>

#include "ftalloc/peers.h"
#include "ftalloc/registry.h"

namespace ftalloc {
namespace {

std::set<std::string> Registered() {
  Registry registry;
  RegisterPeerAllocators(registry);
  std::set<std::string> names;
  for (const RegisteredAllocator& entry : registry.entries()) names.insert(entry.name);
  return names;
}

TEST(PeerAllocators, RegisteredNamesAreTheBuildsListAndThePredicates) {
  std::ifstream file(FTALLOC_PEER_ALLOCATOR_LIST);
  std::set<std::string> listed;
  for (std::string line; std::getline(file, line);) {
    if (!line.empty()) listed.insert(line);
  }
  EXPECT_EQ(Registered(), listed);
  for (const std::string& name : listed) EXPECT_TRUE(IsPeerAllocator(name)) << name;
  EXPECT_FALSE(IsPeerAllocator("active-set-wls"));
}

Problem ThrusterProblem() {
  Problem p;
  p.B.resize(3, 5);
  p.B << 1.0, 0.8, 0.0, -0.5, 0.3,  //
      0.0, 0.6, 1.0, 0.4, -0.7,     //
      0.2, -0.3, 0.5, 1.0, 0.9;
  p.tau = Eigen::Vector3d(1.5, -0.4, 0.9);
  p.lower = Eigen::VectorXd::Constant(5, -0.6);
  p.upper = Eigen::VectorXd::Constant(5, 0.8);
  p.gamma = 1e3;
  return p;
}

// Commands agree to 1e-8, or to 100× the stopping tolerance of an approximate peer (OSQP's ε).
void ExpectAgreement(const Problem& problem) {
  auto reference = Registry::Global().Create("active-set-wls");
  Solution expected;
  reference->allocate(problem, &expected);
  Registry registry;
  RegisterPeerAllocators(registry);
  for (const RegisteredAllocator& entry : registry.entries()) {
    auto peer = entry.create();
    const double tolerance = std::max(1e-8, 100.0 * entry.traits.epsilon);
    Solution solution;
    for (int call = 0; call < 3; ++call) {  // warm variants resume on the repeats
      const Status status = peer->allocate(problem, &solution);
      EXPECT_EQ(status, expected.status) << entry.name << ": " << solution.message();
      EXPECT_LE((solution.u - expected.u).lpNorm<Eigen::Infinity>(), tolerance) << entry.name << " call " << call;
    }
  }
}

TEST(PeerAllocators, AgreeWithActiveSetWlsOnAnUnattainableDemand) {
  ExpectAgreement(ThrusterProblem());
}

TEST(PeerAllocators, AgreeWithActiveSetWlsUnderFaults) {
  Problem p = ThrusterProblem();
  p.tau *= 0.3;
  p.health.resize(5);
  p.health[1].effectiveness = 0.0;  // failed
  p.health[2].stuck = 0.2;          // stuck
  p.health[3].effectiveness = 0.5;
  p.health[4].range = 0.5;
  ExpectAgreement(p);
}

TEST(PeerAllocators, RejectInvalidInputThroughFtallocsValidation) {
  Problem p = ThrusterProblem();
  p.lower[2] = 2.0;
  Registry registry;
  RegisterPeerAllocators(registry);
  for (const RegisteredAllocator& entry : registry.entries()) {
    Solution solution;
    EXPECT_EQ(entry.create()->allocate(p, &solution), Status::kInvalidInput) << entry.name;
  }
}

// The benchmark's "solve alone": every peer times its solver call only while asked, and no other
// allocator offers the timer.
TEST(PeerAllocators, TimeTheirSolverCallOnlyWhileAsked) {
  const Problem p = ThrusterProblem();
  Registry registry;
  RegisterPeerAllocators(registry);
  for (const RegisteredAllocator& entry : registry.entries()) {
    auto peer = entry.create();
    PeerSolveTimer* timer = SolveTimerOf(*peer);
    ASSERT_NE(timer, nullptr) << entry.name;
    Solution solution;
    peer->allocate(p, &solution);
    EXPECT_EQ(timer->last_solve_ns(), 0.0) << entry.name << ": timed while not asked";
    timer->TimeSolves(true);
    peer->allocate(p, &solution);
    EXPECT_GT(timer->last_solve_ns(), 0.0) << entry.name;
    timer->TimeSolves(false);
    peer->allocate(p, &solution);
    EXPECT_EQ(timer->last_solve_ns(), 0.0) << entry.name << ": still timing";
  }
  EXPECT_EQ(SolveTimerOf(*Registry::Global().Create("active-set-wls")), nullptr);
}

}  // namespace
}  // namespace ftalloc
