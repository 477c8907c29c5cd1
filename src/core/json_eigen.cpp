#include "core/json_eigen.hpp"

#include <cmath>
#include <limits>

#include "fzlmi/core/error.hpp"

namespace fzlmi::internal {

namespace {

[[noreturn]] void Bad(const std::string& where, const std::string& key, const std::string& what) {
  throw InputError(where + ": key '" + key + "': " + what);
}

const json& At(const json& j, const std::string& key, const std::string& where) {
  if (!j.is_object()) Bad(where, key, "the enclosing value is not an object");
  const auto it = j.find(key);
  if (it == j.end()) Bad(where, key, "missing");
  return *it;
}

}  // namespace

double GetNumber(const json& j, const std::string& key, const std::string& where) {
  const json& v = At(j, key, where);
  if (!v.is_number()) Bad(where, key, "expected a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) Bad(where, key, "expected a finite number");
  return x;
}

double GetNumberOrInf(const json& j, const std::string& key, const std::string& where) {
  const json& v = At(j, key, where);
  if (v.is_null()) return std::numeric_limits<double>::infinity();
  return GetNumber(j, key, where);
}

std::string GetString(const json& j, const std::string& key, const std::string& where) {
  const json& v = At(j, key, where);
  if (!v.is_string()) Bad(where, key, "expected a string");
  return v.get<std::string>();
}

bool GetBool(const json& j, const std::string& key, const std::string& where) {
  const json& v = At(j, key, where);
  if (!v.is_boolean()) Bad(where, key, "expected true or false");
  return v.get<bool>();
}

int GetInt(const json& j, const std::string& key, const std::string& where) {
  const json& v = At(j, key, where);
  if (!v.is_number_integer()) Bad(where, key, "expected an integer");
  const long long x = v.get<long long>();
  if (x < -1000000000LL || x > 1000000000LL) Bad(where, key, "integer out of range");
  return static_cast<int>(x);
}

Eigen::MatrixXd GetMatrix(const json& j, const std::string& key, const std::string& where, int rows, int cols) {
  const json& v = At(j, key, where);
  if (!v.is_array()) Bad(where, key, "expected a list of rows");
  const int r = static_cast<int>(v.size());
  if (r > 1000 || (rows >= 0 && r != rows)) Bad(where, key, "wrong number of rows");
  if (r == 0) return Eigen::MatrixXd(0, cols > 0 ? cols : 0);
  if (!v[0].is_array()) Bad(where, key, "expected a list of rows");
  const int c = static_cast<int>(v[0].size());
  if (c > 1000 || (cols >= 0 && c != cols)) Bad(where, key, "wrong number of columns");
  Eigen::MatrixXd m(r, c);
  for (int i = 0; i < r; ++i) {
    if (!v[i].is_array() || static_cast<int>(v[i].size()) != c) Bad(where, key, "rows of different lengths");
    for (int k = 0; k < c; ++k) {
      if (!v[i][k].is_number()) Bad(where, key, "expected numbers");
      m(i, k) = v[i][k].get<double>();
      if (!std::isfinite(m(i, k))) Bad(where, key, "expected finite numbers");
    }
  }
  return m;
}

Eigen::VectorXd GetVector(const json& j, const std::string& key, const std::string& where, int size) {
  const json& v = At(j, key, where);
  if (!v.is_array()) Bad(where, key, "expected a list of numbers");
  const int n = static_cast<int>(v.size());
  if (n > 1000000 || (size >= 0 && n != size)) Bad(where, key, "wrong number of values");
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) {
    if (!v[i].is_number()) Bad(where, key, "expected numbers");
    x(i) = v[i].get<double>();
    if (!std::isfinite(x(i))) Bad(where, key, "expected finite numbers");
  }
  return x;
}

const json& GetObject(const json& j, const std::string& key, const std::string& where) {
  const json& v = At(j, key, where);
  if (!v.is_object()) Bad(where, key, "expected an object");
  return v;
}

const json& GetArray(const json& j, const std::string& key, const std::string& where) {
  const json& v = At(j, key, where);
  if (!v.is_array()) Bad(where, key, "expected a list");
  return v;
}

}  // namespace fzlmi::internal
