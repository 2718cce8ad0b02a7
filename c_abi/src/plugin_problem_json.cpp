#include "plugin_problem_json.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace ftalloc::plugins {
namespace {

// Appends printf-style output at *length, truncating to size and counting what it wanted.
struct Writer {
  char* buffer;
  std::size_t size;
  std::size_t length = 0;

  void Append(const char* format, ...) __attribute__((format(printf, 2, 3))) {
    va_list args;
    va_start(args, format);
    const std::size_t room = length < size ? size - length : 0;
    const int wrote = std::vsnprintf(room > 0 ? buffer + length : nullptr, room, format, args);
    va_end(args);
    if (wrote > 0) length += static_cast<std::size_t>(wrote);
  }
  void Number(double value) {
    if (std::isfinite(value)) {
      Append("%.17g", value);
    } else {
      Append("\"%s\"", std::isnan(value) ? "nan" : value > 0 ? "inf" : "-inf");  // not replayable
    }
  }
  // values[k·stride] for k = 0 … count − 1.
  void Array(const double* values, int count, int stride = 1) {
    Append("[");
    for (int k = 0; k < count; ++k) {
      if (k > 0) Append(", ");
      Number(values[static_cast<long>(k) * stride]);
    }
    Append("]");
  }
};

}  // namespace

std::size_t WriteProblemJson(const ftalloc_plugin_problem& p, char* buffer, std::size_t size) noexcept {
  Writer w{buffer, size};
  if (size > 0) buffer[0] = '\0';
  const int m = p.axes, n = p.actuators;
  w.Append("{\"notes\": \"the effective problem the plugin was given: faults applied, removed actuators failed\",\n");
  w.Append(" \"B\": [");
  for (int i = 0; i < m; ++i) {
    if (i > 0) w.Append(",\n       ");
    w.Array(p.B + i, n, m);  // row i of the column-major B
  }
  w.Append("],\n \"tau\": ");
  w.Array(p.tau, m);
  w.Append(",\n \"lower\": ");
  w.Array(p.lower, n);
  w.Append(",\n \"upper\": ");
  w.Array(p.upper, n);
  w.Append(",\n \"preferred\": ");
  w.Array(p.preferred, n);
  w.Append(",\n \"actuator_weights\": [");
  for (int j = 0; j < n; ++j) {
    if (j > 0) w.Append(", ");
    w.Number(p.inverse_weight[j] > 0.0 ? 1.0 / std::sqrt(p.inverse_weight[j]) : 1.0);
  }
  w.Append("],\n \"demand_weights\": ");
  w.Array(p.demand_weight, m);
  w.Append(",\n \"gamma\": ");
  w.Number(p.gamma);
  w.Append(",\n \"health\": [");
  for (int j = 0; j < n; ++j) w.Append("%s{\"effectiveness\": %d}", j > 0 ? ", " : "", p.inverse_weight[j] > 0.0 ? 1 : 0);
  w.Append("]}");
  if (size > 0 && w.length >= size) buffer[size - 1] = '\0';
  return w.length;
}

}  // namespace ftalloc::plugins
