// One factory per peer adapter (each in its own file); register_peers.cpp lists them.
#pragma once

#include <memory>

#include "ftalloc/allocator.h"

namespace ftalloc::peers {

std::unique_ptr<Allocator> MakeDaqpWls(bool warm);
std::unique_ptr<Allocator> MakeQpmadWls();
std::unique_ptr<Allocator> MakeQpoasesWls(bool warm);
std::unique_ptr<Allocator> MakeOsqpWls(bool warm);

}  // namespace ftalloc::peers
