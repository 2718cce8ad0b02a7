// The options several commands share. The validators are stricter than CLI11's: CLI11 reads "-1"
// into a std::uint64_t as 2⁶⁴ − 1 and lets "nan" through CLI::PositiveNumber.
#pragma once

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

#include "commands.h"
#include "ftalloc/health.h"

namespace ftalloc::cli {

// A seed: decimal digits only, at most 2⁶⁴ − 1.
inline const CLI::Validator kSeed(
    [](std::string& text) -> std::string {
      const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
      errno = 0;
      if (digits) std::strtoull(text.c_str(), nullptr, 10);
      if (!digits || errno == ERANGE) return "'" + text + "' is not an integer in [0, 18446744073709551615]";
      return {};
    },
    "UINT64");

// A number > 0 and finite (rejects nan and inf, which compare false with every bound).
inline const CLI::Validator kPositiveFinite(
    [](std::string& text) -> std::string {
      char* end = nullptr;
      const double value = std::strtod(text.c_str(), &end);
      if (end == text.c_str() || *end != '\0' || !std::isfinite(value) || !(value > 0)) {
        return "'" + text + "' is not a finite number > 0";
      }
      return {};
    },
    "POSITIVE");

inline void AddFaultModelOption(CLI::App* command, std::string* fault_model) {
  command->add_option("--fault-model", *fault_model, "effectiveness-aware or weight-only")->capture_default_str();
}

// --fault-model's text: kExitOk with *model set, or kExitInvalidInput after printing
// "ftalloc <command>: --fault-model: '<text>' is not weight-only or effectiveness-aware".
inline int ParseFaultModelOption(const std::string& command, const std::string& text, FaultModel* model) {
  const auto parsed = ParseFaultModel(text);
  if (!parsed) {
    std::cerr << "ftalloc " << command << ": --fault-model: '" << text
              << "' is not weight-only or effectiveness-aware\n";
    return kExitInvalidInput;
  }
  *model = *parsed;
  return kExitOk;
}

}  // namespace ftalloc::cli
