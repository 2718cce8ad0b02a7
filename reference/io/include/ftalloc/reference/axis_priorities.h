// Axis priorities as users write them: groups of axis names, highest priority first
// ([["Z", "K", "M"], ["N"]]), or a level per axis ({"Z": 0, "K": 0, "M": 0, "N": 1}); read into
// one level per row of B, the form of PrioritizedOptions::axis_priority (docs/prioritized.md).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ftalloc::reference {

// The rows priorities may name.
struct PriorityRows {
  std::vector<std::string> names;  // each row's name ("X", ..., "N"); empty: rows by index only
  int count = 0;                   // rows of B
  bool by_index = false;           // rows may also be named by their 0-based index
  std::string noun = "an axis of this vehicle";  // for "\"Q\" is not <noun> (X Y Z)"
};

// A vehicle's rows: its axes by name.
PriorityRows VehiclePriorityRows(const std::vector<std::string>& axis_names);
// A problem's m rows: by index, and by X Y Z K M N when m = 6.
PriorityRows ProblemPriorityRows(int rows);

// Reads groups or levels into one level per row (lower first). Rows named nowhere form one
// group after every named one. False with "<path>[g][i]: <reason>" (or "<path>.<name>: ...") for
// a row that does not exist, a row named twice, an empty group or a level that is not an
// integer ≥ 0.
bool ParseAxisPriorities(const nlohmann::json& value, const std::string& path, const PriorityRows& rows,
                         std::vector<int>* levels, std::string* error);
// The command-line form "Z,K,M;N": groups separated by ';', rows by ','; errors as above with
// `path` (e.g. "--priorities").
bool ParseAxisPriorityText(const std::string& text, const std::string& path, const PriorityRows& rows,
                           std::vector<int>* levels, std::string* error);
}  // namespace ftalloc::reference
