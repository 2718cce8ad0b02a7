// The problem and solution JSON formats of DESIGN.md ("Data and the command line").
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ftalloc/problem.h"
#include "ftalloc/status.h"

namespace ftalloc::reference {

// {"B": [[…] per axis], "tau", "lower", "upper", optional "preferred", "actuator_weights",
//  "demand_weights", "gamma" (default 1e6), "health": [{"effectiveness", "range", "stuck"}],
//  "fault_model": "weight-only" | "effectiveness-aware" (default), and rate limits:
//  "rate_limit" (per actuator, command units per second; null or "inf" = unlimited),
//  "previous_command" and "cycle_time" (s), all three or none (Problem::rate_limit), and
//  "priorities" for the prioritized allocators: groups of rows, highest first, each row by its
//  index or, when B has 6 rows, by X Y Z K M N ([["Z", "K", "M"], ["N"]], or levels
//  {"Z": 0, "N": 1}), read into *axis_priority (one level per row; empty when absent)}.
// Only the JSON shape is checked here; ValidateProblem checks the values.
bool ParseProblem(const nlohmann::json& value, const std::string& path, Problem* out,
                  std::string* error, std::vector<int>* axis_priority = nullptr);
// One problem (an object) or an array of them; `was_array` tells which; *axis_priorities gets
// one entry per problem.
bool ParseProblems(const nlohmann::json& value, std::vector<Problem>* out, bool* was_array,
                   std::string* error, std::vector<std::vector<int>>* axis_priorities = nullptr);

nlohmann::json ProblemToJson(const Problem& problem);

// {"allocator", "status", "u", "tau_achieved", "iterations", "message", "rank",
//  "unreachable_axes"}. u and tau_achieved are null when status is invalid-input.
nlohmann::json SolutionToJson(std::string_view allocator, const Solution& solution);

}  // namespace ftalloc::reference
