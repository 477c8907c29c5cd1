#pragma once
// The JSON form of Eigen types and checked reads of JSON values (internal: nlohmann-json is
// a private dependency). A matrix is a list of rows, a vector a list; a non-finite number
// is written as null and read back as an error naming the key.

#include <Eigen/Core>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

namespace fzlmi::internal {

using json = nlohmann::json;

/// A finite number, or null when it is not finite (JSON has no inf or NaN). `Json` is
/// nlohmann::json or nlohmann::ordered_json (reports that keep their keys in writing order).
template <class Json = json>
Json Number(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}
/// A list of numbers (non-finite entries null).
template <class Json = json>
Json Vector(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(Number<Json>(v(i)));
  return a;
}
/// A list of rows (non-finite entries null).
template <class Json = json>
Json Matrix(const Eigen::MatrixXd& m) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    Json r = Json::array();
    for (Eigen::Index k = 0; k < m.cols(); ++k) r.push_back(Number<Json>(m(i, k)));
    a.push_back(std::move(r));
  }
  return a;
}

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

}  // namespace fzlmi::internal
