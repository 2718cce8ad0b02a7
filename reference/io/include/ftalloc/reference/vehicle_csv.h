// A raw effectiveness matrix B in CSV, turned into a vehicle file ("B", "lower", "upper").
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ftalloc::reference {

struct CsvVehicleOptions {
  std::string name;               // the vehicle's name
  std::string source;             // the CSV's file name, for messages and "sources"
  std::vector<std::string> axes;  // empty: from the rows' labels, or X Y Z K M N for six rows
  // One number for every actuator, or one per column of B.
  std::vector<double> lower = {-1.0};
  std::vector<double> upper = {1.0};
};

// CSV: one row of B per line, comma separated; '#' starts a comment. An optional first line of
// actuator names; an optional first field per row naming its axis (X, Y, Z, K, M, N).
// *vehicle is a vehicle object in the raw-matrix form; *error = "<source>:<line>: <reason>".
bool VehicleFromCsv(const std::string& text, const CsvVehicleOptions& options, nlohmann::json* vehicle,
                    std::string* error);

}  // namespace ftalloc::reference
