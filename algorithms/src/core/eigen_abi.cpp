#include "ftalloc/eigen_abi.h"

namespace ftalloc {

EigenAbi LibraryEigenAbi() noexcept { return kEigenAbiHere; }

}  // namespace ftalloc
