#pragma once
// The JSON form of Eigen types and checked reads of JSON values (internal: nlohmann-json is
// a private dependency). A matrix is a list of rows, a vector a list; a non-finite number
// is written as null and read back as an error naming the key.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>

namespace fzlmi::io::internal {

using json = nlohmann::json;

/// A finite number, or null when it is not finite (JSON has no inf or NaN).
json Number(double v);
json Matrix(const Eigen::MatrixXd& m);
json Vector(const Eigen::VectorXd& v);

/// Checked reads: `where` names the document and key path in errors
/// ("certificate.json: key 'invariant.P': expected a list of rows").
double GetNumber(const json& j, const std::string& key, const std::string& where);
/// A number that may also be null (read as +inf): bounds that are not proved.
double GetNumberOrInf(const json& j, const std::string& key, const std::string& where);
std::string GetString(const json& j, const std::string& key, const std::string& where);
bool GetBool(const json& j, const std::string& key, const std::string& where);
int GetInt(const json& j, const std::string& key, const std::string& where);
/// `rows` x `cols` (negative: any) matrix; at most 10^6 entries.
Eigen::MatrixXd GetMatrix(const json& j, const std::string& key, const std::string& where, int rows = -1,
                          int cols = -1);
Eigen::VectorXd GetVector(const json& j, const std::string& key, const std::string& where, int size = -1);
const json& GetObject(const json& j, const std::string& key, const std::string& where);
const json& GetArray(const json& j, const std::string& key, const std::string& where);

}  // namespace fzlmi::io::internal
