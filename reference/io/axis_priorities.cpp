#include "ftalloc/reference/axis_priorities.h"

#include <algorithm>
#include <cctype>

namespace ftalloc::reference {
namespace {

using nlohmann::json;

std::string RowList(const PriorityRows& rows) {
  std::string names;
  for (const std::string& name : rows.names) names += (names.empty() ? "" : " ") + name;
  if (!rows.by_index) return names;
  const std::string indices = "0.." + std::to_string(rows.count - 1);
  return names.empty() ? indices : indices + " or " + names;
}

bool IsIndexText(const std::string& text) {
  return !text.empty() && text.size() < 10 && std::all_of(text.begin(), text.end(), [](unsigned char c) {
    return std::isdigit(c) != 0;
  });
}

// The row `entry` names (a name, or with by_index an integer or its digits), or -1.
int RowOf(const json& entry, const PriorityRows& rows) {
  if (entry.is_string()) {
    const std::string text = entry.get<std::string>();
    const auto it = std::find(rows.names.begin(), rows.names.end(), text);
    if (it != rows.names.end()) return static_cast<int>(it - rows.names.begin());
    if (!rows.by_index || !IsIndexText(text)) return -1;
    const int index = std::stoi(text);
    return index < rows.count ? index : -1;
  }
  if (rows.by_index && entry.is_number_integer()) {
    const auto index = entry.get<long long>();
    return index >= 0 && index < rows.count ? static_cast<int>(index) : -1;
  }
  return -1;
}

bool NameRow(const json& entry, const std::string& path, const PriorityRows& rows, int level,
             std::vector<int>* levels, std::vector<std::string>* named_at, std::string* error) {
  const int row = RowOf(entry, rows);
  if (row < 0) {
    *error = path + ": " + entry.dump() + " is not " + rows.noun + " (" + RowList(rows) + ")";
    return false;
  }
  std::string& first = (*named_at)[static_cast<std::size_t>(row)];
  if (!first.empty()) {
    *error = path + ": " + entry.dump() + " given twice (already at " + first + "; each axis is in one group)";
    return false;
  }
  first = path;
  (*levels)[static_cast<std::size_t>(row)] = level;
  return true;
}

bool ParseGroups(const json& value, const std::string& path, const PriorityRows& rows, std::vector<int>* levels,
                 std::vector<std::string>* named_at, std::string* error) {
  if (value.empty()) {
    *error = path + ": expected at least one group";
    return false;
  }
  for (std::size_t g = 0; g < value.size(); ++g) {
    const std::string group_path = path + "[" + std::to_string(g) + "]";
    if (!value[g].is_array() || value[g].empty()) {
      *error = group_path + ": expected a non-empty array of axes (one group), got " +
               (value[g].is_array() ? "an empty array" : std::string(value[g].type_name()));
      return false;
    }
    for (std::size_t i = 0; i < value[g].size(); ++i) {
      const std::string entry_path = group_path + "[" + std::to_string(i) + "]";
      if (!NameRow(value[g][i], entry_path, rows, static_cast<int>(g), levels, named_at, error)) return false;
    }
  }
  return true;
}

bool ParseLevels(const json& value, const std::string& path, const PriorityRows& rows, std::vector<int>* levels,
                 std::vector<std::string>* named_at, std::string* error) {
  if (value.empty()) {
    *error = path + ": expected at least one axis with its level";
    return false;
  }
  for (const auto& [name, level] : value.items()) {
    const std::string entry_path = path + "." + name;
    if (!level.is_number_integer() || level.get<long long>() < 0 || level.get<long long>() > 1000) {
      *error = entry_path + ": expected a level, an integer in [0, 1000] (0 is met first), got " + level.dump();
      return false;
    }
    if (!NameRow(json(name), entry_path, rows, level.get<int>(), levels, named_at, error)) return false;
  }
  return true;
}

}  // namespace

PriorityRows VehiclePriorityRows(const std::vector<std::string>& axis_names) {
  return {axis_names, static_cast<int>(axis_names.size()), false, "an axis of this vehicle"};
}

PriorityRows ProblemPriorityRows(int rows) {
  PriorityRows out{{}, rows, true, "a row of this problem"};
  if (rows == 6) out.names = {"X", "Y", "Z", "K", "M", "N"};
  return out;
}

bool ParseAxisPriorities(const json& value, const std::string& path, const PriorityRows& rows,
                         std::vector<int>* levels, std::string* error) {
  std::vector<int> read(static_cast<std::size_t>(rows.count), -1);
  std::vector<std::string> named_at(read.size());
  bool ok = false;
  if (value.is_array()) {
    ok = ParseGroups(value, path, rows, &read, &named_at, error);
  } else if (value.is_object()) {
    ok = ParseLevels(value, path, rows, &read, &named_at, error);
  } else {
    *error = path + ": expected groups of axes, highest priority first ([[\"Z\", \"K\", \"M\"], [\"N\"]]), or a " +
             "level per axis ({\"Z\": 0, \"N\": 1}), got " + value.type_name();
  }
  if (!ok) return false;
  const int last = *std::max_element(read.begin(), read.end()) + 1;
  for (int& level : read) {
    if (level < 0) level = last;  // rows named nowhere: one group after every named one
  }
  *levels = std::move(read);
  return true;
}

bool ParseAxisPriorityText(const std::string& text, const std::string& path, const PriorityRows& rows,
                           std::vector<int>* levels, std::string* error) {
  json groups = json::array();
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(';', start), text.size());
    json group = json::array();
    std::size_t item = start;
    while (item <= end) {
      const std::size_t comma = std::min(text.find(',', item), end);
      std::string name = text.substr(item, comma - item);
      name.erase(0, name.find_first_not_of(' '));
      name.erase(name.find_last_not_of(' ') + 1);
      if (!name.empty()) group.push_back(name);
      item = comma + 1;
    }
    groups.push_back(group);
    start = end + 1;
  }
  return ParseAxisPriorities(groups, path, rows, levels, error);
}

}  // namespace ftalloc::reference
