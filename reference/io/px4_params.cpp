// Reading PX4 parameters: a QGroundControl export or an airframe script's `param set` lines.
#include "ftalloc/reference/px4_params.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <regex>
#include <sstream>

namespace ftalloc::reference {
namespace {

// The parameters the importer reads; every other name is ignored (a QGC export has ~1000).
const std::regex kImportedName(
    "CA_AIRFRAME|CA_ROTOR_COUNT|CA_SV_CS_COUNT|CA_ROTOR[0-9]+_(PX|PY|PZ|AX|AY|AZ|CT|KM)|"
    "CA_SV_CS[0-9]+_(TYPE|TRQ_R|TRQ_P|TRQ_Y)");
const std::regex kIntegerName("CA_AIRFRAME|CA_ROTOR_COUNT|CA_SV_CS_COUNT|CA_SV_CS[0-9]+_TYPE");

std::vector<std::string> Words(const std::string& line) {
  std::vector<std::string> words;
  std::istringstream stream(line);
  for (std::string word; stream >> word;) words.push_back(word);
  return words;
}

bool IsInteger(const std::string& text) {
  return !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
}

std::string Trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t\r\n") - first + 1);
}

// One line that sets a parameter, before its value is checked.
struct Setting {
  std::string name, value;
  bool from_script = false, is_default = false;
};

// *is_setting = false for lines of neither form (other shell commands).
bool ReadLine(const std::string& line, const std::string& where, Setting* setting, bool* is_setting,
              std::string* error) {
  const std::vector<std::string> words = Words(line);
  *is_setting = false;
  if (IsInteger(words[0])) {  // QGC: Vehicle-Id Component-Id Name Value Type
    if (words.size() != 5) {
      *error = where + ": expected 5 fields (Vehicle-Id Component-Id Name Value Type) of a QGroundControl "
               "parameter file, got " + std::to_string(words.size());
      return false;
    }
    if (std::regex_match(words[2], kImportedName) &&
        (!IsInteger(words[4]) || std::atoi(words[4].c_str()) < 1 || std::atoi(words[4].c_str()) > 10)) {
      *error = where + ": " + words[2] + ": type \"" + words[4] + "\" is not a MAVLink parameter type (1-10)";
      return false;
    }
    *setting = {words[2], words[3], false, false};
    *is_setting = true;
    return true;
  }
  if (words[0] != "param" || words.size() < 2 || (words[1] != "set" && words[1] != "set-default")) return true;
  const bool imported = words.size() >= 3 && std::regex_match(words[2], kImportedName);
  if (words.size() != 4 && (imported || words.size() < 3)) {
    *error = where + ": " + (words.size() >= 3 ? words[2] + ": " : std::string()) + "expected \"param " + words[1] +
             " NAME VALUE\"";
    return false;
  }
  *setting = {words[2], words.size() == 4 ? words[3] : "", true, words[1] == "set-default"};
  *is_setting = true;
  return true;
}

bool ReadValue(const Setting& setting, const std::string& where, double* value, std::string* error) {
  const std::string prefix = where + ": " + setting.name + ": ";
  char* end = nullptr;
  errno = 0;
  *value = std::strtod(setting.value.c_str(), &end);
  if (setting.value.empty() || end != setting.value.c_str() + setting.value.size()) {
    *error = prefix + "\"" + setting.value + "\" is not a number";
    return false;
  }
  if (!std::isfinite(*value)) {
    *error = prefix + "\"" + setting.value + "\" is not a finite number";
    return false;
  }
  if (std::regex_match(setting.name, kIntegerName) && *value != std::floor(*value)) {
    *error = prefix + "\"" + setting.value + "\" must be an integer";
    return false;
  }
  return true;
}

std::string Number(double value) {
  std::ostringstream text;
  text.precision(12);
  text << value;
  return text.str();
}

// `param set` and export lines beat `param set-default`; otherwise the last setting wins.
void Store(const std::string& name, const Px4Parameter& parameter, const std::string& source, Px4Parameters* out,
           std::vector<std::string>* warnings) {
  auto [it, inserted] = out->emplace(name, parameter);
  if (inserted) return;
  Px4Parameter& held = it->second;
  const std::string where = source + ":" + std::to_string(parameter.line) + ": " + name + ": ";
  if (parameter.is_default && !held.is_default) {
    if (parameter.value != held.value && warnings) {
      warnings->push_back(where + "param set-default " + Number(parameter.value) + " ignored: line " +
                          std::to_string(held.line) + " sets " + Number(held.value));
    }
    return;
  }
  if (parameter.value != held.value && warnings) {
    warnings->push_back(where + Number(parameter.value) + " replaces " + Number(held.value) + " from line " +
                        std::to_string(held.line) + " (the last setting wins)");
  }
  held = parameter;
}

}  // namespace

bool ReadPx4Parameters(const std::string& text, const std::string& source, Px4Parameters* out,
                       std::string* error, std::vector<std::string>* warnings) {
  out->clear();
  std::istringstream stream(text);
  std::string line;
  int content_lines = 0, setting_lines = 0;
  for (int number = 1; std::getline(stream, line); ++number) {
    line = Trim(line.substr(0, line.find('#')));
    if (line.empty()) continue;
    ++content_lines;
    const std::string where = source + ":" + std::to_string(number);
    Setting setting;
    bool is_setting = false;
    if (!ReadLine(line, where, &setting, &is_setting, error)) return false;
    if (!is_setting) continue;
    ++setting_lines;
    if (!std::regex_match(setting.name, kImportedName)) continue;
    Px4Parameter parameter{0.0, number, setting.from_script, setting.is_default};
    if (!ReadValue(setting, where, &parameter.value, error)) return false;
    Store(setting.name, parameter, source, out, warnings);
  }
  if (content_lines == 0) {
    *error = source + ": empty: no parameters";
    return false;
  }
  if (setting_lines == 0) {
    *error = source + ": neither a QGroundControl parameter file (Vehicle-Id Component-Id Name Value Type) "
             "nor a PX4 airframe script (param set NAME VALUE): no parameter lines";
    return false;
  }
  return true;
}

}  // namespace ftalloc::reference
