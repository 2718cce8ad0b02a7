// ftalloc.verify: the test kit's property suites on allocators registered from Python. The
// suites run in their own process (property_suites); the Python classes stay here and answer
// its proxies through the remote plugin (c_abi/src/remote_protocol.h), so a class defined
// anywhere, a notebook's included, is judged as it is.
#pragma once

#include <pybind11/pybind11.h>

namespace ftalloc::python {

void AddVerifyBinding(pybind11::module_& m);

}  // namespace ftalloc::python
