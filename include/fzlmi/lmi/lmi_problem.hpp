#pragma once
/// @file
/// A many-block LMI problem written with affine expressions, compiled to the SDPA
/// exchange form SdpProblem:
///
///   LmiProblem prob;
///   auto P = prob.NewSymmetricMatrix(4, "P");
///   auto t = prob.NewScalar("t");
///   prob.AddLmi(P - t * I4 >= 0, "P - tI");
///   prob.AddLmi(I4 - P >= 0, "I - P");
///   prob.MaximiseMargin(t);
///   SdpProblem sdp = prob.Compile();
///   ... solve ...; Eigen::MatrixXd Pv = P.Value(result.x);
///
/// Variables are numbered in the order they are created (x[0..num_vars-1]); the
/// SdpProblem uses the same numbering (its coefficient var = index + 1, var 0 = F_0).

#include <string>
#include <vector>

#include "fzlmi/lmi/affine_expression.hpp"
#include "fzlmi/lmi/sdp_problem.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::lmi {

/// The objective a problem asks for.
enum class ObjectiveSense {
  kFeasibility,     ///< no objective: c = 0
  kMinimise,        ///< minimise a linear form
  kMaximiseMargin,  ///< maximise a scalar variable t (c = -e_t); t* says how feasible
};

class LmiProblem {
 public:
  /// A new symmetric size x size matrix variable (size(size+1)/2 scalars).
  SymmetricMatrixVariable NewSymmetricMatrix(int size, const std::string& name);
  /// A new scalar variable.
  ScalarVariable NewScalar(const std::string& name);

  /// Adds the LMI `c` as one block (its expression must be square and symmetric to
  /// 1e-12 relative; use Sym() otherwise). Coefficient matrices that are exactly zero on
  /// the block are not stored. Returns the block index. Throws InputError.
  int AddLmi(const LmiConstraint& c, const std::string& label = "");
  /// Adds a scalar inequality (a 1 x 1 LMI) to the problem's single diagonal (LP) block;
  /// returns its row in that block.
  int AddScalarInequality(const LmiConstraint& c);

  /// minimise the 1 x 1 expression `objective` (its constant is reported as an offset).
  void Minimise(const AffineExpression& objective);
  /// maximise the 1 x 1 expression `objective`.
  void Maximise(const AffineExpression& objective);
  /// maximise t: c = -e_t; the solver's margin mode reads t* and reports "marginal"
  /// when t* is within tolerance of zero.
  void MaximiseMargin(const ScalarVariable& t);

  int num_vars() const { return num_vars_; }
  int num_blocks() const { return static_cast<int>(blocks_.size()) + (lp_rows_.empty() ? 0 : 1); }
  ObjectiveSense sense() const { return sense_; }
  /// Index into x of the margin variable (kMaximiseMargin), else -1.
  int margin_var() const { return margin_var_; }
  /// Constant of the objective (the SdpProblem minimises c^T x; the objective is
  /// sign * c^T x + offset, sign = -1 for Maximise).
  double objective_offset() const { return objective_offset_; }
  /// The names of the variables, in creation order, with their first index into x.
  struct VariableInfo {
    std::string name;
    int offset = 0;
    int count = 0;  ///< scalars
    int size = 0;   ///< matrix size (1 for a scalar variable)
    bool matrix = false;
  };
  const std::vector<VariableInfo>& variables() const { return variables_; }

  /// The SDPA-form problem (blocks in the order added, then the LP block if any).
  SdpProblem Compile() const&;
  /// The same, moving the blocks out (`std::move(prob).Compile()`: no copy of the
  /// coefficients; the LmiProblem keeps its variables but no longer its blocks).
  SdpProblem Compile() &&;

 private:
  int num_vars_ = 0;
  std::vector<VariableInfo> variables_;
  std::vector<SdpBlock> blocks_;
  std::vector<AffineExpression> lp_rows_;  // 1 x 1, each >= 0
  ObjectiveSense sense_ = ObjectiveSense::kFeasibility;
  std::vector<std::pair<int, double>> objective_;  // c entries
  double objective_offset_ = 0.0;
  int margin_var_ = -1;
};

}  // namespace fzlmi::lmi

FZLMI_PUBLIC_END
