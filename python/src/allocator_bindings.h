// The parts of the Python module `ftalloc`, each adding its names to it.
#pragma once

#include <pybind11/pybind11.h>

namespace ftalloc::python {

void AddAllocatorBindings(pybind11::module_& module);  // allocators(), Allocator, Solution, Health
void AddReferenceBindings(pybind11::module_& module);  // load_vehicle(), Vehicle, compare(), recommend()

}  // namespace ftalloc::python
