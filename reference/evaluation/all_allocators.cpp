#include "ftalloc/reference/all_allocators.h"

#include "ftalloc/ceres_wls.h"
#ifdef FTALLOC_HAVE_PEERS
#include "ftalloc/peers.h"
#endif

namespace ftalloc::reference {

Registry& AllAllocators() {
  static Registry& registry = [] () -> Registry& {
    Registry& global = Registry::Global();
    RegisterCeresAllocators(global);
#ifdef FTALLOC_HAVE_PEERS
    RegisterPeerAllocators(global);  // -DFTALLOC_PEERS=ON: DAQP, qpmad, qpOASES, OSQP
#endif
    return global;
  }();
  return registry;
}

}  // namespace ftalloc::reference
