// The one JSON form of numbers, vectors and matrices, and the checked reads (core/json_eigen.hpp).
#include "core/json_eigen.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "support/errors.hpp"
#include "fzlmi/core/error.hpp"

namespace fzlmi::internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string ErrorOf(const std::function<void()>& f) { return testing::InputErrorOf(f, "(no error)"); }

TEST(JsonEigen, NonFiniteNumbersAreNullAndMatricesAreListsOfRows) {
  EXPECT_EQ(Number(1.5).dump(), "1.5");
  EXPECT_TRUE(Number(kInf).is_null());
  EXPECT_TRUE(Number(std::nan("")).is_null());
  Eigen::MatrixXd m(2, 3);
  m << 1, 2, 3, 4, -kInf, 6;
  EXPECT_EQ(Matrix(m).dump(), "[[1.0,2.0,3.0],[4.0,null,6.0]]");
  EXPECT_EQ(Vector(Eigen::Vector2d(0.5, kInf)).dump(), "[0.5,null]");
  // The ordered form (reports) writes the same values.
  EXPECT_EQ(Matrix<nlohmann::ordered_json>(m).dump(), Matrix(m).dump());
  EXPECT_EQ(Matrix(Eigen::MatrixXd(0, 0)).dump(), "[]");
}

TEST(JsonEigen, MatricesReadBackExactly) {
  Eigen::MatrixXd m(2, 2);
  m << 0.1, 1.0 / 3.0, -2e-300, 1e300;
  const json doc = {{"P", Matrix(m)}, {"v", Vector(Eigen::Vector3d(1, 2, 3))}};
  const json back = json::parse(doc.dump());
  EXPECT_EQ(GetMatrix(back, "P", "doc", 2, 2), m);
  EXPECT_EQ(GetVector(back, "v", "doc", 3), Eigen::Vector3d(1, 2, 3));
}

TEST(JsonEigen, ReadsNameTheDocumentAndTheKey) {
  const json j = json::parse(R"({"a": "x", "b": 1.5, "n": null, "m": [[1, 2], [3]], "i": 2.5, "t": true})");
  EXPECT_EQ(ErrorOf([&] { GetNumber(j, "a", "cert.json"); }), "cert.json: key 'a': expected a number");
  EXPECT_EQ(ErrorOf([&] { GetNumber(j, "z", "cert.json"); }), "cert.json: key 'z': missing");
  EXPECT_EQ(GetNumber(j, "b", "w"), 1.5);
  EXPECT_EQ(GetNumberOrInf(j, "n", "w"), kInf);
  EXPECT_NE(ErrorOf([&] { GetNumber(j, "n", "w"); }), "(no error)");
  EXPECT_EQ(ErrorOf([&] { GetString(j, "b", "w"); }), "w: key 'b': expected a string");
  EXPECT_EQ(ErrorOf([&] { GetInt(j, "i", "w"); }), "w: key 'i': expected an integer");
  EXPECT_TRUE(GetBool(j, "t", "w"));
  EXPECT_NE(ErrorOf([&] { GetMatrix(j, "m", "w"); }).find("w: key 'm'"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { GetMatrix(j, "b", "w"); }), "(no error)");
  EXPECT_NE(ErrorOf([&] { GetVector(json::parse(R"({"v": [1, 2]})"), "v", "w", 3); }), "(no error)");
  EXPECT_EQ(ErrorOf([&] { GetNumber(json::array(), "a", "w"); }), "w: key 'a': the enclosing value is not an object");
}

}  // namespace
}  // namespace fzlmi::internal
