// Reading JSON into ftalloc's types with errors that name the field ("problems[2].lower[3]").
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>

namespace ftalloc::reference {

// Each reader returns false and sets *error to "<path>: <reason>" on failure.
bool ReadNumber(const nlohmann::json& value, const std::string& path, double* out, std::string* error);
bool ReadVector(const nlohmann::json& value, const std::string& path, Eigen::VectorXd* out,
                std::string* error);
// An array of rows, all of the same length.
bool ReadMatrix(const nlohmann::json& value, const std::string& path, Eigen::MatrixXd* out,
                std::string* error);
bool ReadString(const nlohmann::json& value, const std::string& path, std::string* out,
                std::string* error);

// Parses text; on a syntax error, the message says where.
bool ParseJsonText(const std::string& text, const std::string& source_name, nlohmann::json* out,
                   std::string* error);
// Reads a whole file ("-" is standard input) and parses it.
bool LoadJsonFile(const std::string& path, nlohmann::json* out, std::string* error);

nlohmann::json ToJson(const Eigen::VectorXd& v);
nlohmann::json ToJson(const Eigen::MatrixXd& m);  // array of rows

}  // namespace ftalloc::reference
