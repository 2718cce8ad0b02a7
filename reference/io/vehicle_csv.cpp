#include "ftalloc/reference/vehicle_csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "ftalloc/reference/vehicle.h"

namespace ftalloc::reference {
namespace {

std::string Trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t\r") - first + 1);
}

std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, ',')) fields.push_back(Trim(field));
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

bool ParseNumber(const std::string& text, double* out) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *out = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && errno == 0 && std::isfinite(*out);
}

struct CsvTable {
  std::vector<std::string> actuator_names;  // empty when there is no header line
  std::vector<std::string> row_axes;        // empty when the rows carry no labels
  std::vector<std::vector<double>> rows;
};

// One data line: an optional axis label, then numbers.
bool ReadRow(const std::vector<std::string>& fields, const std::string& where, CsvTable* table, std::string* error) {
  std::size_t first = 0;
  const bool labelled = !fields.empty() && ParseAxis(fields[0]).has_value();
  if (labelled) first = 1;
  if (!table->rows.empty() && labelled == table->row_axes.empty()) {
    *error = where + ": label every row with its axis or none";
    return false;
  }
  if (labelled) table->row_axes.push_back(fields[0]);
  std::vector<double> row;
  for (std::size_t k = first; k < fields.size(); ++k) {
    double number = 0.0;
    if (!ParseNumber(fields[k], &number)) {
      *error = where + ", field " + std::to_string(k + 1) + ": \"" + fields[k] + "\" is not a finite number";
      return false;
    }
    row.push_back(number);
  }
  if (row.empty() || (!table->rows.empty() && row.size() != table->rows[0].size())) {
    *error = where + ": has " + std::to_string(row.size()) + " entries, " +
             (table->rows.empty() ? std::string("expected at least one")
                                  : "the first row has " + std::to_string(table->rows[0].size()));
    return false;
  }
  table->rows.push_back(row);
  return true;
}

bool ReadTable(const std::string& text, const std::string& source, CsvTable* table, std::string* error) {
  std::stringstream stream(text);
  std::string line;
  for (int number = 1; std::getline(stream, line); ++number) {
    line = Trim(line.substr(0, line.find('#')));
    if (line.empty()) continue;
    const std::vector<std::string> fields = Fields(line);
    const std::string where = source + ":" + std::to_string(number);
    double ignored = 0.0;
    const bool header = table->rows.empty() && table->actuator_names.empty() && !ParseAxis(fields[0]) &&
                        !ParseNumber(fields[0], &ignored);
    if (header) {
      // A blank or "axis" first field heads the axis-label column.
      const bool corner = fields[0].empty() || fields[0] == "axis";
      table->actuator_names.assign(fields.begin() + (corner ? 1 : 0), fields.end());
      continue;
    }
    if (!ReadRow(fields, where, table, error)) return false;
  }
  if (table->rows.empty()) {
    *error = source + ": no rows of B";
    return false;
  }
  return true;
}

bool BoundsFor(const std::vector<double>& given, std::size_t n, const char* option, std::vector<double>* out,
               std::string* error) {
  if (given.size() != 1 && given.size() != n) {
    *error = std::string(option) + ": give one number or " + std::to_string(n) + " (one per column), got " +
             std::to_string(given.size());
    return false;
  }
  out->assign(n, given[0]);
  if (given.size() == n) *out = given;
  return true;
}

}  // namespace

bool VehicleFromCsv(const std::string& text, const CsvVehicleOptions& options, nlohmann::json* vehicle,
                    std::string* error) {
  CsvTable table;
  if (!ReadTable(text, options.source, &table, error)) return false;
  const std::size_t m = table.rows.size(), n = table.rows[0].size();
  std::vector<std::string> axes = options.axes;
  if (axes.empty()) axes = table.row_axes;
  if (axes.empty() && m == 6) axes = {"X", "Y", "Z", "K", "M", "N"};
  if (axes.size() != m) {
    *error = options.source + ": B has " + std::to_string(m) + " rows; name their axes (--axes, or a label per row)" +
             (axes.empty() ? "" : ", got " + std::to_string(axes.size()) + " axes");
    return false;
  }
  if (!table.actuator_names.empty() && table.actuator_names.size() != n) {
    *error = options.source + ": the header names " + std::to_string(table.actuator_names.size()) +
             " actuators, B has " + std::to_string(n) + " columns";
    return false;
  }
  std::vector<double> lower, upper;
  if (!BoundsFor(options.lower, n, "--lower", &lower, error) ||
      !BoundsFor(options.upper, n, "--upper", &upper, error)) {
    return false;
  }
  nlohmann::json out = {{"name", options.name},
                        {"description", "B given as a matrix (ftalloc vehicle from-csv " + options.source + ")"},
                        {"sources", {options.source}},
                        {"axes", axes},
                        {"B", table.rows},
                        {"lower", lower},
                        {"upper", upper}};
  if (!table.actuator_names.empty()) out["actuator_names"] = table.actuator_names;
  *vehicle = std::move(out);
  return true;
}

}  // namespace ftalloc::reference
