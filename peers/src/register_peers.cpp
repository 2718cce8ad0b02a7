#include <algorithm>
#include <array>
#include <string_view>

#include "ftalloc/peers.h"
#include "peer_factories.h"
#include "peer_wls.h"

namespace ftalloc {

namespace {

// Also in peers/CMakeLists.txt (FTALLOC_PEER_ALLOCATORS), for the regression gate;
// peer_allocators_test checks that the two lists agree.
constexpr std::array<std::string_view, 7> kPeerNames = {
    "daqp-wls", "warm-daqp-wls", "qpmad-wls", "qpoases-wls", "warm-qpoases-wls", "osqp-wls", "warm-osqp-wls"};

}  // namespace

void RegisterPeerAllocators(Registry& registry) {
  registry.Add([] { return peers::MakeDaqpWls(false); });
  registry.Add([] { return peers::MakeDaqpWls(true); });
  registry.Add([] { return peers::MakeQpmadWls(); });
  registry.Add([] { return peers::MakeQpoasesWls(false); });
  registry.Add([] { return peers::MakeQpoasesWls(true); });
  registry.Add([] { return peers::MakeOsqpWls(false); });
  registry.Add([] { return peers::MakeOsqpWls(true); });
}

bool IsPeerAllocator(std::string_view name) noexcept {
  return std::find(kPeerNames.begin(), kPeerNames.end(), name) != kPeerNames.end();
}

PeerSolveTimer* SolveTimerOf(Allocator& allocator) noexcept { return dynamic_cast<peers::PeerWlsAllocator*>(&allocator); }

}  // namespace ftalloc
