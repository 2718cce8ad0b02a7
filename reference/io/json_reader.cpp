#include "ftalloc/reference/json_reader.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <vector>

namespace ftalloc::reference {
namespace {

std::string TypeName(const nlohmann::json& value) { return value.type_name(); }

struct DuplicateKey {
  std::string path;
};

// nlohmann keeps the last of two equal keys; this parser callback refuses the second instead,
// naming it by its path ("problems[2].tau"). Its frames outlive a parse error, so the error
// can say where the parser was.
class DuplicateKeyCheck {
 public:
  bool operator()(int /*depth*/, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    std::vector<Frame>& frames = *frames_;
    switch (event) {
      case Event::key: {
        Frame& object = frames.back();
        object.key = parsed.get<std::string>();
        if (!object.keys.insert(object.key).second) throw DuplicateKey{ChildPath(false)};
        break;
      }
      case Event::object_start:
      case Event::array_start: {
        Frame frame;
        frame.object = event == Event::object_start;
        if (!frames.empty()) frame.path = ChildPath(true);
        frames.push_back(std::move(frame));
        break;
      }
      case Event::object_end:
      case Event::array_end:
        frames.pop_back();
        break;
      case Event::value:
        if (!frames.empty()) ChildPath(true);
        break;
    }
    return true;
  }

  // The path of the value being read when parsing stopped ("" at the top level).
  std::string Where() const { return frames_->empty() ? "" : ChildPath(false); }

 private:
  struct Frame {
    bool object = false;
    std::string path;
    std::set<std::string> keys;
    std::string key;       // the current key of an object
    std::size_t next = 0;  // the next index of an array
  };
  // The path of the value that starts now in the innermost container (`advance`: an array
  // counts it).
  std::string ChildPath(bool advance) const {
    Frame& parent = frames_->back();
    if (parent.object) return parent.path.empty() ? parent.key : parent.path + "." + parent.key;
    return parent.path + "[" + std::to_string(advance ? parent.next++ : parent.next) + "]";
  }
  std::shared_ptr<std::vector<Frame>> frames_ = std::make_shared<std::vector<Frame>>();
};

}  // namespace

bool ReadNumber(const nlohmann::json& value, const std::string& path, double* out, std::string* error) {
  if (!value.is_number()) {
    *error = path + ": expected a number, got " + TypeName(value);
    return false;
  }
  *out = value.get<double>();
  return true;
}

bool ReadVector(const nlohmann::json& value, const std::string& path, Eigen::VectorXd* out,
                std::string* error) {
  if (!value.is_array()) {
    *error = path + ": expected an array of numbers, got " + TypeName(value);
    return false;
  }
  out->resize(static_cast<Eigen::Index>(value.size()));
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (!ReadNumber(value[i], path + "[" + std::to_string(i) + "]", &(*out)[static_cast<Eigen::Index>(i)],
                    error)) {
      return false;
    }
  }
  return true;
}

bool ReadMatrix(const nlohmann::json& value, const std::string& path, Eigen::MatrixXd* out,
                std::string* error) {
  if (!value.is_array()) {
    *error = path + ": expected an array of rows, got " + TypeName(value);
    return false;
  }
  const std::size_t rows = value.size();
  const std::size_t cols = rows > 0 && value[0].is_array() ? value[0].size() : 0;
  out->resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  for (std::size_t i = 0; i < rows; ++i) {
    const std::string row_path = path + "[" + std::to_string(i) + "]";
    Eigen::VectorXd row;
    if (!ReadVector(value[i], row_path, &row, error)) return false;
    if (static_cast<std::size_t>(row.size()) != cols) {
      *error = row_path + ": has " + std::to_string(row.size()) + " entries, row 0 has " +
               std::to_string(cols);
      return false;
    }
    out->row(static_cast<Eigen::Index>(i)) = row.transpose();
  }
  return true;
}

bool ReadString(const nlohmann::json& value, const std::string& path, std::string* out,
                std::string* error) {
  if (!value.is_string()) {
    *error = path + ": expected a string, got " + TypeName(value);
    return false;
  }
  *out = value.get<std::string>();
  return true;
}

bool ParseJsonText(const std::string& text, const std::string& source_name, nlohmann::json* out,
                   std::string* error) {
  const DuplicateKeyCheck check;
  try {
    *out = nlohmann::json::parse(text, check);
  } catch (const DuplicateKey& duplicate) {
    *error = source_name + ": " + duplicate.path + ": key given twice in one object";
    return false;
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for a number beyond double ("1e999", found by
    // fuzz/json_loaders_fuzzer: it escaped and terminated the program).
    const std::string where = check.Where();
    *error = source_name + ": " + (where.empty() ? "" : where + ": ") + "malformed JSON: " + e.what();
    return false;
  }
  return true;
}

bool LoadJsonFile(const std::string& path, nlohmann::json* out, std::string* error) {
  std::stringstream text;
  if (path == "-") {
    text << std::cin.rdbuf();
  } else {
    std::error_code fs_error;
    if (std::filesystem::is_directory(path, fs_error)) {
      *error = path + ": is a directory, not a JSON file";
      return false;
    }
    std::ifstream file(path);
    if (!file) {
      *error = path + ": cannot open";
      return false;
    }
    text << file.rdbuf();
  }
  return ParseJsonText(text.str(), path == "-" ? "<stdin>" : path, out, error);
}

nlohmann::json ToJson(const Eigen::VectorXd& v) {
  nlohmann::json array = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) array.push_back(v[i]);
  return array;
}

nlohmann::json ToJson(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) rows.push_back(ToJson(Eigen::VectorXd(m.row(i).transpose())));
  return rows;
}

}  // namespace ftalloc::reference
