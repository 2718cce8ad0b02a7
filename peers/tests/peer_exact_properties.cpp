// The exact-WLS properties that proptests/ checks on active-set-wls by name (the oracle, the
// KKT multipliers, stationarity on every family), here on every peer adapter. The tolerances
// are those of proptests/, scaled for an approximate peer by its declared ε as the suites scale
// the float allocators': max(tolerance, 64ε) relative — unchanged for a double peer.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "counterexample.h"
#include "ftalloc/peers.h"
#include "ftalloc/reference/all_allocators.h"
#include "generators.h"
#include "oracle.h"
#include "random_problems.h"
#include "small_problems.h"
#include "wls_optimality.h"

namespace ftalloc::proptest {
namespace {

std::vector<const RegisteredAllocator*> Peers() {
  std::vector<const RegisteredAllocator*> peers;
  for (const RegisteredAllocator& entry : reference::AllAllocators().entries()) {
    if (IsPeerAllocator(entry.name)) peers.push_back(&entry);
  }
  return peers;
}

// The one peer a property runs on (each property exists once per peer, so ctest names it).
std::vector<const RegisteredAllocator*> Peer(const char* name) {
  const RegisteredAllocator* entry = reference::AllAllocators().Find(name);
  RC_ASSERT(entry != nullptr);
  return {entry};
}

double Relative(double tolerance, const RegisteredAllocator& entry) {
  return std::max(tolerance, 64.0 * entry.traits.epsilon);
}

TEST(PeerProperties, EveryPeerIsRegistered) { EXPECT_EQ(Peers().size(), 7u); }

// exact_oracle_properties.cpp, WlsSolversMatchTheOracle.
void MatchesTheOracle(const char* name) {
  oracle::OracleProblem p = GenerateSmallProblem(true);
  const bool attainable = Pick(0, 2) == 1;
  SetDemand(p, attainable);
  Keep(ToProblem(p));
  const oracle::OracleAnswer best = oracle::SolveWls(p);
  RC_ASSERT(std::isfinite(static_cast<double>(best.objective)));
  const Problem problem = ToProblem(p);
  for (const RegisteredAllocator* entry : Peer(name)) {
    Solution s;
    const Status status = entry->create()->allocate(problem, &s);
    RC_LOG() << entry->name << ": " << ToString(status) << ", " << s.message() << "\n";
    RC_ASSERT(status == Status::kExact || status == Status::kBestEffort);
    const double miss = std::abs(WlsObjective(p, s.u) - static_cast<double>(best.objective));
    RC_LOG() << "  objective miss " << miss / WlsScale(p) << " of the scale\n";
    RC_ASSERT(miss <= Relative(1e-10, *entry) * WlsScale(p));
  }
}

// exact_kkt_properties.cpp, WlsReportsMultipliersThatSatisfyKkt.
void ReportsMultipliersThatSatisfyKkt(const char* name) {
  oracle::OracleProblem p = GenerateSmallProblem(true);
  SetDemand(p, Pick(0, 2) == 1);
  Keep(ToProblem(p));
  for (const RegisteredAllocator* entry : Peer(name)) {
    Solution s;
    entry->create()->allocate(ToProblem(p), &s);
    RC_LOG() << entry->name << ": " << s.message() << "\n";
    AssertWlsKkt(p, s, Relative(1e-9, *entry));
  }
}

// exact_kkt_properties.cpp, WlsIsStationary: in long double, on every family with faults.
void WlsIsStationary(const char* name, bool weight_immobile_actuators) {
  GeneratedProblem g = GenerateProblem();
  RC_PRE(!AllFailed(g.problem));
  if (!weight_immobile_actuators) {
    for (int j = 0; j < g.problem.actuators(); ++j) RC_PRE(Mobile(g.problem, j) || test::IsRemoved(g.problem, j));
  }
  const Problem& p = g.problem;
  Keep(p);
  RC_LOG() << g.origin << ", " << ToString(g.demand) << " demand\n";
  const LongDoubleWls wls(p);
  for (const RegisteredAllocator* entry : Peer(name)) {
    Solution s;
    const Status status = entry->create()->allocate(p, &s);
    RC_LOG() << entry->name << ": " << ToString(status) << ", " << s.iterations << " iterations, " << s.message() << "\n";
    RC_ASSERT(status == Status::kExact || status == Status::kBestEffort);
    wls.AssertStationary(s, Relative(1e-9, *entry));
  }
}
#define FTALLOC_PEER_PROPERTIES(Peer, name)                                                                    \
  FTALLOC_PROPERTY(PeerProperties, Peer##MatchesTheWlsOracle) { MatchesTheOracle(name); }                      \
  FTALLOC_PROPERTY(PeerProperties, Peer##ReportsMultipliersThatSatisfyKkt) { ReportsMultipliersThatSatisfyKkt(name); } \
  FTALLOC_PROPERTY(PeerProperties, Peer##IsStationaryOnEveryFamily) { WlsIsStationary(name, false); }          \
  FTALLOC_PROPERTY(PeerProperties, Peer##IsStationaryOnEveryFamilyWithWeightImmobileActuators) {               \
    WlsIsStationary(name, true);                                                                               \
  }

FTALLOC_PEER_PROPERTIES(DaqpWls, "daqp-wls")
FTALLOC_PEER_PROPERTIES(WarmDaqpWls, "warm-daqp-wls")
FTALLOC_PEER_PROPERTIES(QpmadWls, "qpmad-wls")
FTALLOC_PEER_PROPERTIES(QpoasesWls, "qpoases-wls")
FTALLOC_PEER_PROPERTIES(WarmQpoasesWls, "warm-qpoases-wls")
FTALLOC_PEER_PROPERTIES(OsqpWls, "osqp-wls")
FTALLOC_PEER_PROPERTIES(WarmOsqpWls, "warm-osqp-wls")

}  // namespace
}  // namespace ftalloc::proptest
