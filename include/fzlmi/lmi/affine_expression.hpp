#pragma once
/// @file
/// Affine matrix expressions F(x) = F0 + sum_i x_i F_i in the scalar decision
/// variables x, built from Eigen matrices and decision variables:
///
///   AffineExpression e = -Ac.transpose() * P - P * Ac + P * B * Z - t * I;
///   AffineExpression blk = Block({{Sym(e), P * B}, {(P * B).transpose(), I_n}});
///
/// A symmetric matrix variable P (s x s) owns s(s+1)/2 scalar variables, the entries of
/// its upper triangle in row-major order (../shared/bench/SPEC.md's SDPA convention).
/// Variables are created by an LmiProblem (lmi_problem.hpp), which numbers them.

#include <Eigen/Core>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::lmi {

class AffineExpression;

/// A scalar decision variable x_index (0-based index into x).
class ScalarVariable {
 public:
  ScalarVariable() = default;
  ScalarVariable(int index, std::string name) : index_(index), name_(std::move(name)) {}
  int index() const { return index_; }
  const std::string& name() const { return name_; }
  /// Its value in a solution vector x.
  double Value(const Eigen::VectorXd& x) const;

 private:
  int index_ = -1;
  std::string name_;
};

/// A symmetric size x size matrix variable: x[offset + k], k = 0..size(size+1)/2-1, are
/// its upper-triangle entries in row-major order (P(0,0), P(0,1), ..., P(1,1), ...).
class SymmetricMatrixVariable {
 public:
  SymmetricMatrixVariable() = default;
  SymmetricMatrixVariable(int offset, int size, std::string name)
      : offset_(offset), size_(size), name_(std::move(name)) {}
  int offset() const { return offset_; }
  int size() const { return size_; }
  /// Number of scalar variables, size(size+1)/2.
  int num_scalars() const { return size_ * (size_ + 1) / 2; }
  const std::string& name() const { return name_; }
  /// Index into x of entry (i, j) (either triangle).
  int IndexOf(int i, int j) const;
  /// The matrix this variable takes in a solution vector x.
  Eigen::MatrixXd Value(const Eigen::VectorXd& x) const;

 private:
  int offset_ = 0;
  int size_ = 0;
  std::string name_;
};

/// F(x) = constant + sum_k x_{var(k)} * coefficient(k), a rows x cols matrix affine in x.
/// Terms are kept sorted by var, each var at most once; their coefficients are stored
/// contiguously (one allocation per expression, whatever its number of terms).
class AffineExpression {
 public:
  AffineExpression() = default;
  /// The zero expression of the given size.
  AffineExpression(int rows, int cols);
  /// A constant expression (implicit, so that Eigen matrices mix with expressions).
  template <typename Derived>
  AffineExpression(const Eigen::MatrixBase<Derived>& constant)  // NOLINT(runtime/explicit)
      : constant_(constant) {}
  /// A matrix variable as an expression.
  AffineExpression(const SymmetricMatrixVariable& v);  // NOLINT(runtime/explicit)
  /// A scalar variable as a 1 x 1 expression.
  AffineExpression(const ScalarVariable& v);  // NOLINT(runtime/explicit)

  int rows() const { return static_cast<int>(constant_.rows()); }
  int cols() const { return static_cast<int>(constant_.cols()); }
  const Eigen::MatrixXd& constant() const { return constant_; }
  /// Number of variables with a (possibly zero) coefficient.
  int num_terms() const { return static_cast<int>(vars_.size()); }
  /// The 0-based index into x of term k.
  int var(int k) const { return vars_[k]; }
  const std::vector<int>& vars() const { return vars_; }
  /// The coefficient matrix of term k.
  Eigen::Map<const Eigen::MatrixXd> coefficient(int k) const {
    return Eigen::Map<const Eigen::MatrixXd>(coef_.data() + std::size_t(k) * Stride(), rows(), cols());
  }
  /// The coefficient of variable `var` (zero if absent).
  Eigen::MatrixXd CoefficientOf(int var) const;

  /// Adds x_var * coefficient (merging with an existing term in var).
  void AddTerm(int var, const Eigen::MatrixXd& coefficient);
  /// The value at x.
  Eigen::MatrixXd Evaluate(const Eigen::VectorXd& x) const;
  AffineExpression transpose() const;
  /// Whether constant and every coefficient are symmetric to within `tol` (relative to
  /// their largest entry).
  bool IsSymmetric(double tol = 1e-12) const;

  AffineExpression& operator+=(const AffineExpression& other);
  AffineExpression& operator-=(const AffineExpression& other);
  AffineExpression& operator*=(double s);

 private:
  friend struct ExpressionAccess;
  std::size_t Stride() const { return std::size_t(constant_.rows()) * std::size_t(constant_.cols()); }
  void Merge(const AffineExpression& other, double sign);

  Eigen::MatrixXd constant_;
  std::vector<int> vars_;
  std::vector<double> coef_;  ///< num_terms coefficient matrices, column-major, one after another
};

// Operands taken by value so that chains of temporaries move instead of copying.
AffineExpression operator+(AffineExpression a, const AffineExpression& b);
AffineExpression operator-(AffineExpression a, const AffineExpression& b);
AffineExpression operator-(AffineExpression a);
AffineExpression operator*(double s, AffineExpression a);
AffineExpression operator*(AffineExpression a, double s);

namespace internal {
AffineExpression LeftMultiply(const Eigen::MatrixXd& m, const AffineExpression& a);
AffineExpression RightMultiply(const AffineExpression& a, const Eigen::MatrixXd& m);
AffineExpression ScaleMatrix(const AffineExpression& scalar, const Eigen::MatrixXd& m);
}  // namespace internal

/// Constant matrix times expression (a 1 x 1 expression, such as -t, scales the matrix).
template <typename Derived>
AffineExpression operator*(const Eigen::MatrixBase<Derived>& m, const AffineExpression& a) {
  return internal::LeftMultiply(m, a);
}
/// Expression times constant matrix.
template <typename Derived>
AffineExpression operator*(const AffineExpression& a, const Eigen::MatrixBase<Derived>& m) {
  return internal::RightMultiply(a, m);
}
/// Matrix-variable products with constants (so that `A.transpose() * P` works).
template <typename Derived>
AffineExpression operator*(const Eigen::MatrixBase<Derived>& m, const SymmetricMatrixVariable& v) {
  return internal::LeftMultiply(m, AffineExpression(v));
}
template <typename Derived>
AffineExpression operator*(const SymmetricMatrixVariable& v, const Eigen::MatrixBase<Derived>& m) {
  return internal::RightMultiply(AffineExpression(v), m);
}
/// A scalar variable times a constant matrix: `t * I`.
template <typename Derived>
AffineExpression operator*(const ScalarVariable& t, const Eigen::MatrixBase<Derived>& m) {
  return internal::ScaleMatrix(AffineExpression(t), m);
}
template <typename Derived>
AffineExpression operator*(const Eigen::MatrixBase<Derived>& m, const ScalarVariable& t) {
  return internal::ScaleMatrix(AffineExpression(t), m);
}
/// A 1 x 1 expression (a scalar affine form) times a constant matrix.
template <typename Derived>
AffineExpression ScalarTimes(const AffineExpression& scalar, const Eigen::MatrixBase<Derived>& m) {
  return internal::ScaleMatrix(scalar, m);
}

/// (E + E^T) / 2.
AffineExpression Sym(const AffineExpression& e);

/// A block matrix of expressions, rows of blocks; block sizes must agree along each row
/// (rows) and each block column (cols). Throws InputError otherwise.
AffineExpression Block(std::initializer_list<std::initializer_list<AffineExpression>> rows);
AffineExpression Block(const std::vector<std::vector<AffineExpression>>& rows);

/// blkdiag(e_1, ..., e_k).
AffineExpression BlockDiagonal(const std::vector<AffineExpression>& blocks);

/// The constraint "expression is positive semidefinite" (expression must be symmetric).
struct LmiConstraint {
  AffineExpression expression;
};

/// `a >= b` is the LMI a - b >= 0.
LmiConstraint operator>=(AffineExpression a, const AffineExpression& b);
/// `a >= s` is a - s I >= 0 (so `a >= 0` is a >= 0).
LmiConstraint operator>=(AffineExpression a, double s);
/// `a <= b` is b - a >= 0.
LmiConstraint operator<=(const AffineExpression& a, AffineExpression b);
LmiConstraint operator<=(const AffineExpression& a, double s);

}  // namespace fzlmi::lmi

FZLMI_PUBLIC_END
