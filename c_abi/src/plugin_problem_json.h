// A plugin's problem as problem JSON, written without the heap (the crash report runs it in a
// signal handler).
#pragma once

#include <cstddef>

#include "ftalloc/plugin.h"

namespace ftalloc::plugins {

// Writes `problem` into buffer (NUL-terminated, truncated to size) as a problem `ftalloc solve`
// replays: B, τ and the box as given to the plugin, actuator_weights = 1/√inverse_weight, and
// the removed actuators (inverse_weight 0) failed. Returns the length it wanted.
std::size_t WriteProblemJson(const ftalloc_plugin_problem& problem, char* buffer, std::size_t size) noexcept;

}  // namespace ftalloc::plugins
