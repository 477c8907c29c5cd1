#include "fzlmi/design/condition.hpp"

#include "fzlmi/core/error.hpp"
#include "fzlmi/core/word_list.hpp"

namespace fzlmi::design {

std::string ConditionName(Condition c) {
  switch (c) {
    case Condition::kSf: return "sf";
    case Condition::kOb57: return "ob57";
    case Condition::kObd: return "obd";
  }
  return "?";
}

Condition ParseCondition(const std::string& text, const std::string& what) {
  if (text == "sf") return Condition::kSf;
  if (text == "ob57") return Condition::kOb57;
  if (text == "obd") return Condition::kObd;
  throw InputError(what + ": " + fzlmi::internal::ExpectedWords({"sf", "ob57", "obd"}, text));
}

bool UsesObserver(Condition c) { return c != Condition::kSf; }

int ConditionBlockSize(Condition c, int n) { return c == Condition::kSf ? 3 * n : 4 * n; }

Eigen::MatrixXd MarginMatrix(Condition c, int n) {
  const int s = ConditionBlockSize(c, n);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(s, s);
  J.topLeftCorner(c == Condition::kSf ? 2 * n : s, c == Condition::kSf ? 2 * n : s).setIdentity();
  return J;
}

Eigen::MatrixXd ConditionForm::Evaluate(const Eigen::MatrixXd& P, const Eigen::MatrixXd& P0) const {
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(size, size);
  for (const Term& t : terms) T.noalias() += t.U * (t.var == 0 ? P : P0) * t.V;
  Eigen::MatrixXd M = T + T.transpose();
  M += constant;
  return M;
}

Eigen::MatrixXd ConditionForm::Coefficient(int var, int i, int j) const {
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(size, size);
  for (const Term& t : terms) {
    if (t.var != var) continue;
    T.noalias() += t.U.col(i) * t.V.row(j);
    if (i != j) T.noalias() += t.U.col(j) * t.V.row(i);
  }
  return T + T.transpose();
}

namespace {

// Selectors of the first / second 2n-row block of a 4n matrix.
Eigen::MatrixXd Sel(int n, int which) {
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(4 * n, 2 * n);
  S.block(2 * n * which, 0, 2 * n, 2 * n).setIdentity();
  return S;
}

Eigen::MatrixXd HCat(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  Eigen::MatrixXd r(a.rows(), a.cols() + b.cols());
  r << a, b;
  return r;
}

}  // namespace

ConditionForm MakeConditionForm(Condition c, const LoopMatrices& m, const Eigen::MatrixXd& Lambda,
                                const Eigen::MatrixXd& Delta) {
  const int n = m.n;
  const int nn = 2 * n;
  if (Lambda.rows() != n || Lambda.cols() != n) throw InputError("condition: Lambda must be n x n");
  ConditionForm f;
  f.size = ConditionBlockSize(c, n);
  f.constant = Eigen::MatrixXd::Zero(f.size, f.size);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd Z = Lambda * m.K;  // zeta1 = Lambda1 K
  const Eigen::MatrixXd BLK = m.B * Z;
  switch (c) {
    case Condition::kSf: {
      // T = S1 P [-Ac + B Z, B], constant blkdiag(0, I_n).
      Eigen::MatrixXd S1 = Eigen::MatrixXd::Zero(3 * n, nn);
      S1.topRows(nn).setIdentity();
      f.terms.push_back({S1, 0, HCat(-m.Ac + BLK, m.B)});
      f.constant.bottomRightCorner(n, n).setIdentity();
      break;
    }
    case Condition::kOb57: {
      // (57) as printed, M57; the form is T = M57 / 2 so that T + T^T = sym(M57) * 2 / 2.
      const Eigen::MatrixXd S1 = Sel(n, 0), S2 = Sel(n, 1);
      const Eigen::MatrixXd Znn = Eigen::MatrixXd::Zero(nn, nn);
      const Eigen::MatrixXd BLmIK = m.B * (Lambda - I) * m.K;
      const Eigen::MatrixXd BLpIK = m.B * (Lambda + I) * m.K;
      // 11: -A0^T P0 - P0 A0 - (2 P0 + P) B Lambda K
      f.terms.push_back({S1 * (-m.A0.transpose()), 1, S1.transpose()});
      f.terms.push_back({S1, 1, HCat(-m.A0 - 2.0 * BLK, Znn)});
      // 11: - P B Lambda K ; 12: - P B (Lambda - I) K
      f.terms.push_back({S1, 0, HCat(-BLK, -BLmIK)});
      // 21: -(2 P0 B (Lambda + I) + P B Lambda) K
      f.terms.push_back({S2, 1, HCat(-2.0 * BLpIK, Znn)});
      // 21: - P B Lambda K (continued); 22: -Ac^T P - P Ac + P B Lambda K
      f.terms.push_back({S2, 0, HCat(-BLK, -m.Ac + BLK)});
      f.terms.push_back({S2 * (-m.Ac.transpose()), 0, S2.transpose()});
      for (auto& t : f.terms) t.V *= 0.5;
      break;
    }
    case Condition::kObd: {
      if (Delta.rows() != n || Delta.cols() != n) throw InputError("condition: Delta must be n x n");
      const Eigen::MatrixXd S1 = Sel(n, 0), S2 = Sel(n, 1);
      const Eigen::MatrixXd BDK = m.B * Delta * m.K;
      const Eigen::MatrixXd Znn = Eigen::MatrixXd::Zero(nn, nn);
      // T11 = -P0 A0 - P0 B Lambda K - (P + P0) B Delta K
      // T12 = -P0 B (I + Lambda + Delta) K - P B Delta K + K^T (I + Lambda)^T B^T P
      // T22 = -P Ac + P B Lambda K
      f.terms.push_back({S1, 1, HCat(-m.A0 - BLK - BDK, -m.B * (I + Lambda + Delta) * m.K)});
      f.terms.push_back({S1, 0, HCat(-BDK, -BDK)});
      f.terms.push_back({S1 * (m.K.transpose() * (I + Lambda).transpose() * m.B.transpose()), 0, S2.transpose()});
      f.terms.push_back({S2, 0, HCat(Znn, -m.Ac + BLK)});
      break;
    }
  }
  return f;
}

Eigen::MatrixXd StateFeedbackQ1(const LoopMatrices& m, const Eigen::MatrixXd& P, const Eigen::MatrixXd& Lambda) {
  const Eigen::MatrixXd PBZ = P * m.B * Lambda * m.K;
  const Eigen::MatrixXd PB = P * m.B;
  return -m.Ac.transpose() * P - P * m.Ac + PBZ + PBZ.transpose() - PB * PB.transpose();
}

Eigen::VectorXd ObserverLinearTerm(const LoopMatrices& m, const Eigen::MatrixXd& P, const Eigen::MatrixXd& P0,
                                   const Eigen::MatrixXd& Lambda, const Eigen::MatrixXd& Delta,
                                   const Eigen::VectorXd& qdd_r, const Eigen::VectorXd& w,
                                   const Eigen::VectorXd& zeta, const Eigen::VectorXd& r_f) {
  const int nn = 2 * m.n;
  Eigen::VectorXd g(2 * nn);
  g.head(nn) = P0 * m.B * (qdd_r + Lambda * w + zeta) + (P + P0) * m.B * (r_f + Delta * w);
  g.tail(nn) = -P * m.B * (Lambda * w + zeta);
  return g;
}

}  // namespace fzlmi::design
