#include "fzlmi/design/envelope_certificate.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/ball.hpp"
#include "design/envelope_internal.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/core/version.hpp"
#include "fzlmi/linalg/lyapunov.hpp"
#include "fzlmi/linalg/verified_pd.hpp"
#include "fzlmi/lmi/barrier_solver.hpp"
#include "fzlmi/lmi/sdpa_io.hpp"
#include "fzlmi/core/word_list.hpp"

namespace fzlmi::design {

using fzlmi::internal::Ball;
using linalg::internal::AddUp;
using linalg::internal::MulUp;

const char* ToString(Verdict v) {
  switch (v) {
    case Verdict::kCertified: return "certified";
    case Verdict::kNotCertified: return "not_certified";
    case Verdict::kScaledDiagnostic: return "scaled_diagnostic";
  }
  return "?";
}

Verdict ParseVerdict(const std::string& text, const std::string& what) {
  if (text == "certified") return Verdict::kCertified;
  if (text == "not_certified") return Verdict::kNotCertified;
  if (text == "scaled_diagnostic") return Verdict::kScaledDiagnostic;
  throw InputError(what + ": " + fzlmi::internal::ExpectedWords({"certified", "not_certified", "scaled_diagnostic"}, text));
}

const char* ToString(EnvelopeLoop l) { return l == EnvelopeLoop::kObserver ? "observer" : "state_feedback"; }
const char* ConditionName(EnvelopeLoop l) { return l == EnvelopeLoop::kObserver ? "ob_envelope" : "sf_envelope"; }
bool ParseEnvelopeCondition(const std::string& text, EnvelopeLoop* loop) {
  if (text == "ob_envelope") {
    *loop = EnvelopeLoop::kObserver;
    return true;
  }
  if (text == "sf_envelope") {
    *loop = EnvelopeLoop::kStateFeedback;
    return true;
  }
  return false;
}

const char* ToString(PremiseSource s) {
  switch (s) {
    case PremiseSource::kEnclosed: return "enclosed";
    case PremiseSource::kDerived: return "derived";
    case PremiseSource::kGuaranteed: return "guaranteed";
  }
  return "?";
}

PremiseSource ParsePremiseSource(const std::string& text) {
  if (text == "enclosed") return PremiseSource::kEnclosed;
  if (text == "derived") return PremiseSource::kDerived;
  if (text == "guaranteed") return PremiseSource::kGuaranteed;
  throw InputError("premise source '" + text + "': expected enclosed, derived or guaranteed");
}

bool EnvelopeCertifyOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (!(scale >= 0) || !std::isfinite(scale)) os << "scale must be finite and >= 0";
  else if (!(alpha_min > 0 && alpha_max > alpha_min && std::isfinite(alpha_max))) os << "need 0 < alpha_min < alpha_max";
  else if (alpha_grid < 2 || alpha_grid > 200) os << "alpha_grid must be in [2, 200]";
  else if (alpha_refine < 0 || alpha_refine > 100) os << "alpha_refine must be in [0, 100]";
  else if (!(lmi_margin >= 0 && lmi_margin < 0.1)) os << "lmi_margin must be in [0, 0.1)";
  else if (margin_bisections < 0 || margin_bisections > 50) os << "margin_bisections must be in [0, 50]";
  else if (!(margin_max_factor > 1 && std::isfinite(margin_max_factor))) os << "margin_max_factor must be > 1";
  else if (s_star_bisections < 0 || s_star_bisections > 50) os << "s_star_bisections must be in [0, 50]";
  else if (!(s_star_max_factor > 1 && s_star_max_factor <= 1e6)) os << "s_star_max_factor must be in (1, 1e6]";
  else if (max_iterations < 1 || max_iterations > 10000) os << "max_iterations must be in [1, 10000]";
  else {
    std::string w;
    if (!enclosure.IsValid(&w)) os << w;
  }
  if (os.str().empty()) return true;
  if (why) *why = os.str();
  return false;
}

namespace internal {

std::vector<EnvelopeVertex> VertexSet(const std::vector<robot::InputMatrixCell>& cells, const Eigen::VectorXd& d_min,
                                      const Eigen::VectorXd& d_max) {
  const int n = static_cast<int>(d_min.size());
  // Coordinates: G_ij for i <= j (row-major), then d_i; each at its two ends (one if the
  // interval is a point).
  std::vector<EnvelopeVertex> out;
  for (const auto& cell : cells) {
    std::vector<std::pair<double, double>> ends;
    for (int i = 0; i < n; ++i)
      for (int j = i; j < n; ++j) ends.emplace_back(cell.G[i][j].lo, cell.G[i][j].hi);
    for (int i = 0; i < n; ++i) ends.emplace_back(d_min(i), d_max(i));
    std::vector<int> free;
    for (int k = 0; k < static_cast<int>(ends.size()); ++k)
      if (ends[k].first != ends[k].second) free.push_back(k);
    const long long count = 1LL << free.size();
    for (long long mask = 0; mask < count; ++mask) {
      std::vector<double> v(ends.size());
      for (size_t k = 0; k < ends.size(); ++k) v[k] = ends[k].first;
      for (size_t f = 0; f < free.size(); ++f)
        if (mask >> f & 1) v[static_cast<size_t>(free[f])] = ends[static_cast<size_t>(free[f])].second;
      EnvelopeVertex vx;
      vx.G.resize(n, n);
      int k = 0;
      for (int i = 0; i < n; ++i)
        for (int j = i; j < n; ++j) {
          vx.G(i, j) = v[static_cast<size_t>(k)];
          vx.G(j, i) = v[static_cast<size_t>(k)];
          ++k;
        }
      vx.d.resize(n);
      for (int i = 0; i < n; ++i) vx.d(i) = v[static_cast<size_t>(k++)];
      out.push_back(std::move(vx));
    }
  }
  return out;
}

ErrorDynamics ErrorDynamics::Make(EnvelopeLoop loop, const Gains& gains) {
  ErrorDynamics d;
  d.loop = loop;
  d.m = LoopMatrices::From(gains);
  d.n = d.m.n;
  const int n = d.n;
  d.size = loop == EnvelopeLoop::kObserver ? 4 * n : 2 * n;
  d.Ba = Eigen::MatrixXd::Zero(d.size, n);
  d.Br = Eigen::MatrixXd::Zero(d.size, n);
  d.Ce = Eigen::MatrixXd::Zero(2 * n, d.size);
  d.Ku = Eigen::MatrixXd::Zero(n, d.size);
  if (loop == EnvelopeLoop::kObserver) {
    // x-bar-dot = A0 x-bar + B K e + B E K e-hat + B a;  e-dot = Ac e - B K x-bar - B E K e-hat - B a + B r.
    d.Ba.topRows(2 * n) = d.m.B;
    d.Ba.bottomRows(2 * n) = -d.m.B;
    d.Br.bottomRows(2 * n) = d.m.B;
    d.Ce.rightCols(2 * n).setIdentity();
    d.Ku.leftCols(2 * n) = d.m.K;  // e-hat = x-bar + e
    d.Ku.rightCols(2 * n) = d.m.K;
  } else {
    d.Ba = -d.m.B;
    d.Br = d.m.B;
    d.Ce.setIdentity();
    d.Ku = d.m.K;
  }
  return d;
}

Eigen::MatrixXd ErrorDynamics::Closed(const Eigen::MatrixXd& E) const {
  const Eigen::MatrixXd BEK = m.B * E * m.K;
  if (loop == EnvelopeLoop::kStateFeedback) return m.Ac - BEK;
  const Eigen::MatrixXd BK = m.B * m.K;
  Eigen::MatrixXd A(size, size);
  A << m.A0 + BEK, BK + BEK, -BK - BEK, m.Ac - BEK;
  return A;
}

std::vector<EnvelopeVertex> ScaledParts(const std::vector<EnvelopeVertex>& vertices, double s_coupling,
                                        double s_input_gain) {
  std::vector<EnvelopeVertex> out = vertices;
  for (EnvelopeVertex& v : out) {
    const int n = static_cast<int>(v.d.size());
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        v.G(i, j) = i == j ? (1.0 + s_input_gain * (v.G(i, i) * v.d(i) - 1.0)) / v.d(i) : s_coupling * v.G(i, j);
  }
  return out;
}

Eigen::MatrixXd InputGainError(const EnvelopeVertex& v, double scale) {
  const int n = static_cast<int>(v.d.size());
  return scale * (v.G * v.d.asDiagonal() - Eigen::MatrixXd::Identity(n, n));
}

namespace {

using BallMat = std::vector<std::vector<Ball>>;

BallMat ToBall(const Eigen::MatrixXd& a) {
  BallMat b(static_cast<size_t>(a.rows()), std::vector<Ball>(static_cast<size_t>(a.cols())));
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < a.cols(); ++j) b[static_cast<size_t>(i)][static_cast<size_t>(j)] = Ball(a(i, j));
  return b;
}

BallMat Mul(const BallMat& a, const BallMat& b) {
  const size_t r = a.size(), k = b.size(), c = b.empty() ? 0 : b[0].size();
  BallMat o(r, std::vector<Ball>(c, Ball(0.0)));
  for (size_t i = 0; i < r; ++i)
    for (size_t l = 0; l < k; ++l) {
      const Ball& x = a[i][l];
      if (x.IsExact() && x.Mid() == 0.0) continue;
      for (size_t j = 0; j < c; ++j) o[i][j] += x * b[l][j];
    }
  return o;
}

void MidRad(const Ball& b, double* mid, double* rad) {
  const double lo = b.Lower(), hi = b.Upper();
  const double m = 0.5 * lo + 0.5 * hi;
  *mid = m;
  *rad = std::max(AddUp(hi, -m), AddUp(m, -lo));
}

}  // namespace

void DecreaseBlock(const ErrorDynamics& dyn, const EnvelopeVertex& v, double scale, const Eigen::MatrixXd& P,
                   double alpha, double beta_a, double beta_r, double a0, double q0, Eigen::MatrixXd* mid,
                   Eigen::MatrixXd* radius) {
  const int n = dyn.n, N = dyn.size;
  const bool with_r = q0 > 0;
  // E = s (G D - I) exactly from the vertex data, then A_cl(E) in balls.
  BallMat E(static_cast<size_t>(n), std::vector<Ball>(static_cast<size_t>(n)));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      E[static_cast<size_t>(i)][static_cast<size_t>(j)] = Ball(scale) * (Ball(v.G(i, j)) * Ball(v.d(j)) - Ball(i == j ? 1.0 : 0.0));
  const BallMat B = ToBall(dyn.m.B), K = ToBall(dyn.m.K);
  const BallMat BEK = Mul(Mul(B, E), K);
  BallMat A = ToBall(dyn.loop == EnvelopeLoop::kObserver ? dyn.Closed(Eigen::MatrixXd::Zero(n, n)) : dyn.m.Ac);
  const int tn = 2 * n;
  for (int i = 0; i < tn; ++i)
    for (int j = 0; j < tn; ++j) {
      const Ball& x = BEK[static_cast<size_t>(i)][static_cast<size_t>(j)];
      if (dyn.loop == EnvelopeLoop::kStateFeedback) {
        A[static_cast<size_t>(i)][static_cast<size_t>(j)] -= x;
      } else {
        A[static_cast<size_t>(i)][static_cast<size_t>(j)] += x;
        A[static_cast<size_t>(i)][static_cast<size_t>(j + tn)] += x;
        A[static_cast<size_t>(i + tn)][static_cast<size_t>(j)] -= x;
        A[static_cast<size_t>(i + tn)][static_cast<size_t>(j + tn)] -= x;
      }
    }
  const BallMat Pb = ToBall(P);
  const BallMat PA = Mul(Pb, A);
  const BallMat PBa = Mul(Pb, ToBall(dyn.Ba));
  const BallMat PBr = Mul(Pb, ToBall(dyn.Br));
  const int S = N + n + (with_r ? n : 0);
  mid->setZero(S, S);
  radius->setZero(S, S);
  const Ball al(alpha), ba(a0), bq(q0);
  for (int i = 0; i < N; ++i)
    for (int j = i; j < N; ++j) {
      // -(A^T P + P A + alpha P)_ij = -(PA_ji + PA_ij + alpha P_ij)
      const Ball x = -(PA[static_cast<size_t>(j)][static_cast<size_t>(i)] + PA[static_cast<size_t>(i)][static_cast<size_t>(j)] +
                       al * Pb[static_cast<size_t>(i)][static_cast<size_t>(j)]);
      MidRad(x, &(*mid)(i, j), &(*radius)(i, j));
    }
  for (int i = 0; i < N; ++i)
    for (int k = 0; k < n; ++k) {
      MidRad(-(ba * PBa[static_cast<size_t>(i)][static_cast<size_t>(k)]), &(*mid)(i, N + k), &(*radius)(i, N + k));
      if (with_r)
        MidRad(-(bq * PBr[static_cast<size_t>(i)][static_cast<size_t>(k)]), &(*mid)(i, N + n + k),
               &(*radius)(i, N + n + k));
    }
  for (int k = 0; k < n; ++k) {
    (*mid)(N + k, N + k) = beta_a;
    if (with_r) (*mid)(N + n + k, N + n + k) = beta_r;
  }
  // Symmetric: copy the upper triangle down (VerifiedLambdaMin reads the upper one).
  *mid = mid->selfadjointView<Eigen::Upper>();
  *radius = radius->selfadjointView<Eigen::Upper>();
}

double VerifyDecrease(const ErrorDynamics& dyn, const std::vector<EnvelopeVertex>& vertices, double scale,
                      const EllipsoidClaim& claim, double a0, double q0, int* blocks) {
  double worst = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd mid, rad;
  int count = 0;
  for (const auto& v : vertices) {
    DecreaseBlock(dyn, v, scale, claim.P, claim.alpha, claim.beta_a, claim.beta_r, a0, q0, &mid, &rad);
    const linalg::VerifiedPdResult r = linalg::VerifiedLambdaMin(mid, rad);
    ++count;
    const double b = r.has_bound ? r.bound : -std::numeric_limits<double>::infinity();
    worst = std::min(worst, b);
  }
  if (blocks) *blocks = count;
  return worst;
}

double ProvedReach(const Eigen::MatrixXd& P, const Eigen::MatrixXd& C) {
  const int k = static_cast<int>(C.rows()), N = static_cast<int>(P.rows());
  Eigen::LLT<Eigen::MatrixXd> llt(P);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd X = llt.solve(C.transpose());
  const Eigen::MatrixXd S = C * X;  // C P^-1 C^T
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S, Eigen::EigenvaluesOnly);
  double b2 = std::max(es.eigenvalues().maxCoeff(), 0.0) * (1.0 + 1e-9) + 1e-300;
  Eigen::MatrixXd M(k + N, k + N);
  for (int attempt = 0; attempt < 8; ++attempt) {
    M.setZero();
    M.topLeftCorner(k, k) = b2 * Eigen::MatrixXd::Identity(k, k);
    M.topRightCorner(k, N) = C;
    M.bottomLeftCorner(N, k) = C.transpose();
    M.bottomRightCorner(N, N) = P;
    if (linalg::VerifiedLambdaMin(M).proved_pd) return std::nextafter(std::sqrt(b2), std::numeric_limits<double>::infinity());
    b2 *= 1.0 + std::pow(10.0, attempt - 7);
  }
  return std::numeric_limits<double>::infinity();
}

double MaxOverBoxVertices(const Eigen::MatrixXd& P, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  const int N = static_cast<int>(P.rows());
  std::vector<int> free;
  for (int i = 0; i < N; ++i)
    if (lo(i) != hi(i)) free.push_back(i);
  if (free.size() > 24) throw InputError("envelope.initial: too many free coordinates for the vertex check");
  double worst = 0.0;
  const long long count = 1LL << free.size();
  std::vector<Ball> z(static_cast<size_t>(N));
  for (long long mask = 0; mask < count; ++mask) {
    for (int i = 0; i < N; ++i) z[static_cast<size_t>(i)] = Ball(lo(i));
    for (size_t f = 0; f < free.size(); ++f)
      if (mask >> f & 1) z[static_cast<size_t>(free[f])] = Ball(hi(free[f]));
    Ball v(0.0);
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) v += Ball(P(i, j)) * z[static_cast<size_t>(i)] * z[static_cast<size_t>(j)];
    worst = std::max(worst, v.Upper());
  }
  return worst;
}

}  // namespace internal

namespace {

using internal::EnvelopeVertex;
using internal::ErrorDynamics;

std::string Vec(const Eigen::VectorXd& v) {
  std::ostringstream s;
  s.precision(4);
  s << "(";
  for (int i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v(i);
  s << ")";
  return s.str();
}

/// Room between the reference's range and the envelope, per coordinate of e.
Eigen::VectorXd Room(const OperatingEnvelope& e) {
  Eigen::VectorXd room(2 * e.n);
  for (int i = 0; i < e.n; ++i) {
    room(2 * i) = std::min(e.r_min(i) - e.q_min(i), e.q_max(i) - e.r_max(i));
    room(2 * i + 1) = e.qd_max(i) - e.rd_max(i);
  }
  return room;
}

/// The premises and the vertex set over the envelope.
struct EnclosedPremises {
  std::vector<robot::InputMatrixCell> cells;
  robot::DriftBound drift;
  Eigen::VectorXd d_min, d_max;
  double gd_norm = 0.0;  ///< rigorous bound on |G D|_2 over the cells and the D box
  double q0 = 0.0, a0 = 0.0;
  std::vector<Premise> list;
  std::vector<std::string> findings;
};

double UpperSqrt(double x) { return std::nextafter(std::sqrt(x), std::numeric_limits<double>::infinity()); }

EnclosedPremises EnclosePremises(const OperatingEnvelope& env, const ControllerBounds& ctl,
                                 const robot::EnclosureOptions& eo) {
  EnclosedPremises p;
  const int n = env.n;
  robot::Interval qbox[2];
  for (int i = 0; i < 2; ++i) qbox[i] = {env.q_min(i), env.q_max(i)};
  p.cells = robot::CellEnclosures(env.parameters, qbox, eo);
  robot::StateBox sb;
  for (int i = 0; i < 2; ++i) {
    sb.q[i] = qbox[i];
    sb.qd[i] = {-env.qd_max(i), env.qd_max(i)};
  }
  p.drift = robot::EncloseDriftNorm(env.parameters, sb, eo);
  // D = diag(1/g-hat_i), g-hat_i in [g_m,i, g_M,i] (projection and clamp), rounded outward.
  p.d_min.resize(n);
  p.d_max.resize(n);
  for (int i = 0; i < n; ++i) {
    p.d_min(i) = (Ball(1.0) / Ball(ctl.g_M(i))).Lower();
    p.d_max(i) = (Ball(1.0) / Ball(ctl.g_m(i))).Upper();
  }
  // |G D|_2 <= |G D|_F over each cell (upward rounding).
  robot::Interval hull[2][2];
  robot::HullOfCells(p.cells, hull);
  for (const auto& c : p.cells) {
    double s = 0.0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double g = std::max(std::fabs(c.G[i][j].lo), std::fabs(c.G[i][j].hi));
        const double x = MulUp(g, p.d_max(j));
        s = AddUp(s, MulUp(x, x));
      }
    p.gd_norm = std::max(p.gd_norm, UpperSqrt(s));
  }
  double q2 = 0.0;
  for (int i = 0; i < n; ++i) q2 = AddUp(q2, MulUp(env.rdd_max(i), env.rdd_max(i)));
  p.q0 = q2 > 0 ? UpperSqrt(q2) : 0.0;
  // |a| = |F + d + G D (qdd_r - f-hat)| <= sup|F + d| + |G D| (q0 + f_M)   (|f-hat| <= |Theta_f| <= f_M).
  p.a0 = AddUp(p.drift.upper, MulUp(p.gd_norm, AddUp(p.q0, ctl.f_M)));

  // What the controller's boxes do to the input-gain error E_ii = g_ii / g-hat_i - 1.
  for (int i = 0; i < n; ++i) {
    const robot::Interval g = hull[i][i];
    std::ostringstream os;
    os.precision(4);
    os << "joint " << i + 1 << ": g_" << i + 1 << i + 1 << " ranges over [" << g.lo << ", " << g.hi
       << "] in the envelope and g-hat_" << i + 1 << " over [" << ctl.g_m(i) << ", " << ctl.g_M(i)
       << "], so E_" << i + 1 << i + 1 << " = g_ii/g-hat_i - 1 spans [" << g.lo / ctl.g_M(i) - 1 << ", "
       << g.hi / ctl.g_m(i) - 1 << "]; the narrowest span, [" << std::sqrt(g.lo / g.hi) - 1 << ", "
       << std::sqrt(g.hi / g.lo) - 1 << "], is reached with g_m,i = g_M,i = " << std::sqrt(g.lo * g.hi);
    p.findings.push_back(os.str());
  }
  auto cellname = [](const robot::InputMatrixCell& c) {
    std::ostringstream s;
    s.precision(4);
    s << "q1 in [" << c.q[0].lo << ", " << c.q[0].hi << "], q2 in [" << c.q[1].lo << ", " << c.q[1].hi << "]";
    return s.str();
  };
  // Where each entry of G reaches its extremes.
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j) {
      const robot::InputMatrixCell* lo_cell = &p.cells.front();
      const robot::InputMatrixCell* hi_cell = &p.cells.front();
      for (const auto& c : p.cells) {
        if (c.G[i][j].lo < lo_cell->G[i][j].lo) lo_cell = &c;
        if (c.G[i][j].hi > hi_cell->G[i][j].hi) hi_cell = &c;
      }
      Premise pr;
      std::ostringstream nm, sym, det;
      nm << "G" << i + 1 << j + 1;
      sym << "[M^-1(q)]_" << i + 1 << j + 1 << " in [" << hull[i][j].lo << ", " << hull[i][j].hi << "]";
      pr.name = nm.str();
      pr.symbol = sym.str();
      pr.value = hull[i][j].MaxAbs();
      pr.witness = 0.0;
      pr.source = PremiseSource::kEnclosed;
      pr.binds = "low end: " + cellname(*lo_cell) + "; high end: " + cellname(*hi_cell);
      det << p.cells.size() << " cells of the position box, each enclosed over the parameter box (ball arithmetic)";
      pr.detail = det.str();
      p.list.push_back(pr);
    }
  {
    Premise pr;
    pr.name = "drift";
    pr.symbol = "sup |F + d| = sup |M^-1 (c + g + tau_c + tau_d)|";
    pr.value = p.drift.upper;
    pr.witness = p.drift.lower;
    pr.source = PremiseSource::kEnclosed;
    pr.binds = "witness (q1, qd1, q2, qd2) = " + Vec(p.drift.witness);
    std::ostringstream det;
    det << "branch and bound over the state box and the parameter box, " << p.drift.boxes << " boxes, gap "
        << (p.drift.upper > 0 ? (p.drift.upper - p.drift.lower) / p.drift.upper : 0.0)
        << (p.drift.converged ? "" : " (budget reached: the bound is rigorous but loose)");
    pr.detail = det.str();
    p.list.push_back(pr);
  }
  {
    Premise pr;
    pr.name = "input_gain_norm";
    pr.symbol = "sup |G D|_2, D = diag(1/g-hat_i), g-hat_i in [g_m,i, g_M,i]";
    pr.value = p.gd_norm;
    pr.source = PremiseSource::kDerived;
    pr.binds = "Frobenius bound over the cells";
    pr.detail = "g-hat_i is kept in [g_m,i, g_M,i] by the projection and the clamp of (9)/(37)";
    p.list.push_back(pr);
  }
  {
    Premise pr;
    pr.name = "reference_acceleration";
    pr.symbol = "q0 >= |qdd_r|";
    pr.value = p.q0;
    pr.source = PremiseSource::kDerived;
    pr.binds = std::string("reference class ") + ToString(env.reference);
    pr.detail = "the Euclidean norm of the per-joint bounds of envelope.reference.acceleration";
    p.list.push_back(pr);
  }
  {
    Premise pr;
    pr.name = "fuzzy_estimate";
    pr.symbol = "|f-hat| <= |Theta_f| <= f_M";
    pr.value = ctl.f_M;
    pr.source = PremiseSource::kGuaranteed;
    pr.binds = "every t (projection (11))";
    pr.detail = ctl.normalized_basis ? "normalised basis: |phi_i| <= 1" : "NOT normalised: |phi_i| may exceed 1";
    p.list.push_back(pr);
  }
  {
    Premise pr;
    pr.name = "disturbance";
    pr.symbol = "a0 >= |a|, a = F + d + G D (qdd_r - f-hat)";
    pr.value = p.a0;
    pr.source = PremiseSource::kDerived;
    pr.binds = "sup |F + d| + |G D| (q0 + f_M)";
    pr.detail = "the forcing of the error dynamics (docs/derivation.md, (E2))";
    p.list.push_back(pr);
  }
  return p;
}

/// The outcome of one LMI solve at a fixed alpha.
struct AlphaSolve {
  bool ok = false;
  double objective = std::numeric_limits<double>::infinity();
  EllipsoidClaim claim;
};

/// Relative slack kept in the decrease condition so that the claimed (alpha, beta) hold
/// strictly: the LMI is solved at alpha (1 + eta) with beta_a + beta_r <= alpha (1 - eta),
/// the claim is (alpha, beta + alpha eta / channels).
constexpr double kEta = 1e-6;

struct ProblemSpec {
  const ErrorDynamics* dyn = nullptr;
  const std::vector<EnvelopeVertex>* vertices = nullptr;
  double scale = 1.0, a0 = 0.0, q0 = 0.0;
  bool invariant = true;  // true: min rho (initial set + invariance); false: min tau (|e| bound)
  Eigen::VectorXd z0_lo, z0_hi;
  Eigen::VectorXd room;  // per coordinate of e (<= 0: not constrained; the verdict fails on it)
  int max_iterations = 200;
  /// Diagonal scaling z = T z-hat (powers of two, so that P = T^-1 P-hat T^-1 is exact):
  /// the solver sees coordinates of comparable size (velocities and observer errors differ
  /// from positions by the gains, up to 10^6).
  Eigen::VectorXd T;
  double sigma = 0.0;  ///< smallest stability margin over the vertices
  Eigen::VectorXd xbar_cap;  ///< observer loop: a cap on each x-bar reach (position, velocity per joint)
  /// A warm start shared by the solves of one certification (issue 16): the decrease blocks
  /// that carried the dual of the last solve, which seed the next one's block generation.
  /// Only the first relaxation changes; every answer is still checked on every block.
  std::vector<int>* warm = nullptr;
};

/// Powers of two near the size each coordinate of z takes under a unit forcing a: the
/// observer errors x-bar_q ~ 1/l2, x-bar_qd ~ 1/l1 (the observer's response to an
/// unmodelled acceleration), the tracking errors e_q ~ 1/kp, e_qd ~ 1/kd (the PD loop's).
/// The solver then sees coordinates of comparable size; the pilot solve refines it.
Eigen::VectorXd BalancingScale(const ErrorDynamics& dyn) {
  Eigen::VectorXd T = Eigen::VectorXd::Ones(dyn.size);
  const int n = dyn.n;
  auto p2 = [](double x) { return std::exp2(std::round(std::log2(x))); };
  for (int i = 0; i < n; ++i) {
    const int e = dyn.ErrorIndex(2 * i);
    T(e) = p2(1.0 / dyn.m.K(i, 2 * i));
    T(e + 1) = p2(1.0 / dyn.m.K(i, 2 * i + 1));
    if (dyn.loop == EnvelopeLoop::kObserver) {
      T(2 * i) = p2(1.0 / dyn.m.L(2 * i + 1, i));
      T(2 * i + 1) = p2(1.0 / dyn.m.L(2 * i, i));
    }
  }
  return T / T.maxCoeff();
}

/// The smallest stability margin over the vertices: min_k -max Re lambda(A_k) (<= 0: some
/// vertex is not Hurwitz, and no alpha > 0 can satisfy the decrease LMI there).
double StabilityMargin(const ErrorDynamics& dyn, const std::vector<EnvelopeVertex>& vertices, double scale, int* worst) {
  double m = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < vertices.size(); ++k) {
    const Eigen::MatrixXd A = dyn.Closed(internal::InputGainError(vertices[k], scale));
    const double r = -Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues().real().maxCoeff();
    if (r < m) {
      m = r;
      if (worst) *worst = static_cast<int>(k);
    }
  }
  return m;
}

/// A decrease block seeds the next solve when its dual trace exceeds this fraction of the
/// largest (interior-point duals of inactive blocks are O(mu), not zero).
constexpr double kWarmDualFraction = 1e-4;

AlphaSolve SolveAtAlpha(const ProblemSpec& spec, double alpha) {
  const auto tstart = std::chrono::steady_clock::now();
  const ErrorDynamics& dyn = *spec.dyn;
  const int n = dyn.n, N = dyn.size;
  const bool with_r = spec.q0 > 0;
  lmi::LmiProblem prob;
  const lmi::SymmetricMatrixVariable P = prob.NewSymmetricMatrix(N, "P");
  const lmi::ScalarVariable ba = prob.NewScalar("beta_a");
  lmi::ScalarVariable br;
  if (with_r) br = prob.NewScalar("beta_r");
  const lmi::ScalarVariable obj = prob.NewScalar(spec.invariant ? "rho" : "tau");
  const double alpha_s = alpha * (1.0 + kEta);
  const Eigen::MatrixXd In = Eigen::MatrixXd::Identity(n, n);
  const Eigen::VectorXd& T = spec.T;
  const Eigen::VectorXd Ti = T.cwiseInverse();
  const Eigen::MatrixXd Ba = Ti.asDiagonal() * dyn.Ba, Br = Ti.asDiagonal() * dyn.Br;
  for (const auto& v : *spec.vertices) {
    const Eigen::MatrixXd A = Ti.asDiagonal() * dyn.Closed(internal::InputGainError(v, spec.scale)) * T.asDiagonal();
    const lmi::AffineExpression X11 = -(A.transpose() * P + P * A + alpha_s * lmi::AffineExpression(P));
    const lmi::AffineExpression X12 = -(spec.a0 * (P * Ba));
    if (with_r) {
      const lmi::AffineExpression X13 = -(spec.q0 * (P * Br));
      prob.AddLmi(lmi::Block({{X11, X12, X13},
                              {X12.transpose(), ba * In, Eigen::MatrixXd::Zero(n, n)},
                              {X13.transpose(), Eigen::MatrixXd::Zero(n, n), br * In}}) >= 0,
                  "decrease");
    } else {
      prob.AddLmi(lmi::Block({{X11, X12}, {X12.transpose(), ba * In}}) >= 0, "decrease");
    }
  }
  {
    lmi::AffineExpression sum = lmi::AffineExpression(ba);
    if (with_r) sum += lmi::AffineExpression(br);
    prob.AddScalarInequality(Eigen::MatrixXd::Constant(1, 1, alpha * (1.0 - kEta)) - sum >= 0);
  }
  const Eigen::MatrixXd In2 = Eigen::MatrixXd::Identity(2 * n, 2 * n);
  if (spec.invariant) {
    // The initial set inside {z^T P z <= 1}: at every vertex of the box (exact for a convex V).
    std::vector<int> free;
    for (int i = 0; i < N; ++i)
      if (spec.z0_lo(i) != spec.z0_hi(i)) free.push_back(i);
    const long long count = 1LL << free.size();
    for (long long mask = 0; mask < count; ++mask) {
      Eigen::VectorXd z = spec.z0_lo;
      for (size_t f = 0; f < free.size(); ++f)
        if (mask >> f & 1) z(free[f]) = spec.z0_hi(free[f]);
      if (z.squaredNorm() == 0) continue;
      z = Ti.cwiseProduct(z);
      const lmi::AffineExpression q = z.transpose() * lmi::AffineExpression(P) * z;
      prob.AddScalarInequality(Eigen::MatrixXd::Constant(1, 1, 1.0) - q >= 0);
    }
    // Invariance: the reach of every coordinate of e below rho * room.
    for (int c = 0; c < 2 * n; ++c) {
      if (!(spec.room(c) > 0)) continue;
      Eigen::MatrixXd sel = Eigen::MatrixXd::Zero(1, N);
      sel(0, dyn.ErrorIndex(c)) = 1.0;
      const double r2 = spec.room(c) * spec.room(c) / (T(dyn.ErrorIndex(c)) * T(dyn.ErrorIndex(c)));
      prob.AddLmi(lmi::Block({{r2 * lmi::AffineExpression(obj), sel}, {sel.transpose(), P}}) >= 0, "invariance");
    }
  } else {
    const Eigen::MatrixXd CeT = dyn.Ce * T.asDiagonal();
    prob.AddLmi(lmi::Block({{obj * In2, CeT}, {CeT.transpose(), P}}) >= 0, "error bound");
  }
  // The observer errors are bounded by nothing else (their reach does not enter the claims),
  // which leaves the problem without a bounded optimal face in those directions: cap each
  // observer-error reach at the envelope's own scale (x-bar cannot usefully exceed it), which
  // regularises the problem without touching what is claimed.
  if (dyn.loop == EnvelopeLoop::kObserver && spec.xbar_cap.size() == 2 * n) {
    for (int c = 0; c < 2 * n; ++c) {
      Eigen::MatrixXd sel = Eigen::MatrixXd::Zero(1, N);
      sel(0, c) = 1.0;
      const double r2 = spec.xbar_cap(c) * spec.xbar_cap(c) / (T(c) * T(c));
      prob.AddLmi(lmi::Block({{Eigen::MatrixXd::Constant(1, 1, r2), sel}, {sel.transpose(), P}}) >= 0, "observer reach");
    }
  }
  prob.Minimise(lmi::AffineExpression(obj));
  lmi::BarrierSolverOptions bo;
  bo.max_iterations = spec.max_iterations;
  bo.block_generation_max_rounds = 12;
  // A solve that block generation cannot finish is a point of the search that is not found
  // (the certificate only uses solves it verifies); the whole 4,608-block problem near
  // infeasibility costs seconds and ends numerical_failure anyway.
  bo.block_generation_whole_fallback = false;
  if (spec.warm && !spec.warm->empty()) bo.block_generation_seed_blocks = *spec.warm;
  const lmi::BarrierSolver solver(bo);
  lmi::SdpProblem sdp = std::move(prob).Compile();
  const auto t1 = std::chrono::steady_clock::now();
  if (const char* dump = std::getenv("FZLMI_ENVELOPE_DUMP")) lmi::WriteSdpaFile(sdp, std::string(dump) + "_" + std::to_string(alpha) + ".dat-s");
  const lmi::BarrierSolverResult r = solver.Solve(sdp, lmi::SolveMode::kMinimiseObjective);
  if (std::getenv("FZLMI_ENVELOPE_DEBUG"))
    std::fprintf(stderr, "alpha %g: build+compile %.3f s, solve %.3f s, %d iterations, status %s, rounds %d, active %d\n", alpha,
                 std::chrono::duration<double>(t1 - tstart).count(), std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(),
                 r.summary.iterations, lmi::ToString(r.summary.status), r.summary.block_generation_rounds, r.summary.active_blocks);
  AlphaSolve out;
  if (r.summary.status != lmi::SolverStatus::kOptimal && r.summary.status != lmi::SolverStatus::kOptimalInaccurate)
    return out;
  out.ok = true;
  out.objective = obj.Value(r.x);
  if (spec.warm) {
    // The decrease blocks (the first ones compiled) whose dual is not negligible: the ones
    // that bind here, and most likely at a nearby alpha or envelope.
    const int nv = static_cast<int>(spec.vertices->size());
    double top = 0.0;
    for (int b = 0; b < nv; ++b)
      if (r.dual[std::size_t(b)].size()) top = std::max(top, r.dual[std::size_t(b)].trace());
    spec.warm->clear();
    for (int b = 0; b < nv; ++b)
      if (r.dual[std::size_t(b)].size() && r.dual[std::size_t(b)].trace() > kWarmDualFraction * top)
        spec.warm->push_back(b);
  }
  EllipsoidClaim& c = out.claim;
  c.P = Ti.asDiagonal() * P.Value(r.x) * Ti.asDiagonal();  // exact: T holds powers of two
  c.alpha = alpha;
  const double channels = with_r ? 2.0 : 1.0;
  c.beta_a = ba.Value(r.x) + alpha * kEta / channels;
  c.beta_r = with_r ? br.Value(r.x) + alpha * kEta / channels : 0.0;
  return out;
}

/// The best alpha for the problem: a log grid, then golden-section refinement around the
/// best grid point. Returns the best solve (ok = false when none is feasible).
AlphaSolve SearchAlpha(const ProblemSpec& spec, const EnvelopeCertifyOptions& o,
                       std::vector<std::pair<double, double>>* history, int* solves) {
  AlphaSolve best;
  int best_k = -1;
  std::vector<double> grid(static_cast<size_t>(o.alpha_grid));
  // dV/dt <= -alpha V needs alpha < 2 sigma at every vertex (sigma its stability margin).
  const double hi = std::min(o.alpha_max, 1.98 * spec.sigma), lo = std::max(o.alpha_min * spec.sigma, 1e-12);
  if (!(hi > lo)) return best;
  const double la = std::log(lo), lb = std::log(hi);
  // A pilot solve sets the scaling from the ellipsoid itself: T_jj = 2^round(log2 of the
  // ellipsoid's reach in coordinate j), so that the solver's P-hat = T P T is near the
  // identity in every later solve (the balancing scale of the nominal loop is only a start).
  ProblemSpec scaled = spec;
  {
    AlphaSolve pilot = SolveAtAlpha(scaled, std::exp(la + 0.5 * (lb - la)));
    ++*solves;
    for (int tries = 0; tries < 3 && !pilot.ok; ++tries) {
      pilot = SolveAtAlpha(scaled, std::exp(la + (0.3 - 0.1 * tries) * (lb - la)));
      ++*solves;
    }
    if (pilot.ok) {
      Eigen::LLT<Eigen::MatrixXd> llt(pilot.claim.P);
      if (llt.info() == Eigen::Success) {
        const Eigen::MatrixXd Pi = llt.solve(Eigen::MatrixXd::Identity(pilot.claim.P.rows(), pilot.claim.P.cols()));
        for (int j = 0; j < Pi.rows(); ++j)
          if (Pi(j, j) > 0 && std::isfinite(Pi(j, j))) scaled.T(j) = std::exp2(std::round(0.5 * std::log2(Pi(j, j))));
      }
    }
  }
  const ProblemSpec& sp = scaled;
  auto eval = [&](double alpha) {
    AlphaSolve s = SolveAtAlpha(sp, alpha);
    ++*solves;
    history->emplace_back(alpha, s.ok ? s.objective : std::numeric_limits<double>::infinity());
    return s;
  };
  // From the top down: small alphas are the ones that approach infeasibility (beta_a + beta_r
  // <= alpha), where interior-point solves are slowest and least reliable, so they come last.
  for (int k = 0; k < o.alpha_grid; ++k) grid[static_cast<size_t>(k)] = std::exp(la + (lb - la) * k / (o.alpha_grid - 1));
  for (int k = o.alpha_grid - 1; k >= 0; --k) {
    AlphaSolve s = eval(grid[static_cast<size_t>(k)]);
    if (s.ok && s.objective < best.objective) {
      best = s;
      best_k = k;
    }
    // Feasible alphas form an interval: past the first failure after a success, none is.
    if (!s.ok && best_k >= 0) break;
  }
  if (best_k < 0) return best;
  // Golden section on log alpha in the bracket of the best grid point.
  double a = std::log(grid[static_cast<size_t>(std::max(best_k - 1, 0))]);
  double b = std::log(grid[static_cast<size_t>(std::min(best_k + 1, o.alpha_grid - 1))]);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  AlphaSolve s1 = eval(std::exp(x1)), s2 = eval(std::exp(x2));
  for (int it = 0; it < o.alpha_refine; ++it) {
    if (s1.objective <= s2.objective) {
      b = x2;
      x2 = x1;
      s2 = s1;
      x1 = b - g * (b - a);
      s1 = eval(std::exp(x1));
    } else {
      a = x1;
      x1 = x2;
      s1 = s2;
      x2 = a + g * (b - a);
      s2 = eval(std::exp(x2));
    }
  }
  for (AlphaSolve* s : {&s1, &s2})
    if (s->ok && s->objective < best.objective) best = *s;
  return best;
}

/// Fills the claim's bounds (rigorous) and verifies its decrease blocks.
void CompleteClaim(const ErrorDynamics& dyn, const std::vector<EnvelopeVertex>& vertices, double scale, double a0,
                   double q0, const ControllerBounds& ctl, EllipsoidClaim* c) {
  const int n = dyn.n, N = dyn.size;
  c->verified_min_eigenvalue = internal::VerifyDecrease(dyn, vertices, scale, *c, a0, q0, &c->blocks);
  c->verified = c->verified_min_eigenvalue > 0 && c->beta_a >= 0 && c->beta_r >= 0 &&
                AddUp(c->beta_a, c->beta_r) <= c->alpha;
  c->e_bound = internal::ProvedReach(c->P, dyn.Ce);
  c->z_bound = internal::ProvedReach(c->P, Eigen::MatrixXd::Identity(N, N));
  c->e_q_reach.resize(n);
  c->e_qd_reach.resize(n);
  for (int i = 0; i < n; ++i) {
    Eigen::MatrixXd sel = Eigen::MatrixXd::Zero(1, N);
    sel(0, dyn.ErrorIndex(2 * i)) = 1.0;
    c->e_q_reach(i) = internal::ProvedReach(c->P, sel);
    sel.setZero();
    sel(0, dyn.ErrorIndex(2 * i + 1)) = 1.0;
    c->e_qd_reach(i) = internal::ProvedReach(c->P, sel);
  }
  // |u| = |D (qdd_r - f-hat + K e-hat)| <= max_i d_i (q0 + f_M + |K e-hat|).
  const double k_reach = internal::ProvedReach(c->P, dyn.Ku);
  double dmax = 0.0;
  for (int i = 0; i < n; ++i) dmax = std::max(dmax, (Ball(1.0) / Ball(ctl.g_m(i))).Upper());
  c->k_reach = k_reach;
  c->d_max = dmax;
  c->u_bound = MulUp(dmax, AddUp(AddUp(q0, ctl.f_M), k_reach));
}

}  // namespace

Verdict DecideVerdict(const EnvelopeCertificate& c, std::vector<std::string>* reasons) {
  std::vector<std::string> r;
  std::ostringstream os;
  if (c.scale != 1.0) {
    os << "scale " << c.scale << " != 1: E = G D - I was scaled, which describes no real plant";
    r.push_back(os.str());
    os.str("");
  }
  if (!c.controller.normalized_basis)
    r.push_back("fuzzy.normalized is false: |f-hat| <= f_M needs the normalised basis (paper-notes 2)");
  for (int i = 0; i < c.room.size(); ++i)
    if (!(c.room(i) > 0)) {
      os << "no room for the " << (i % 2 ? "velocity" : "position") << " error of joint " << i / 2 + 1
         << ": the reference reaches the envelope's bound (room " << c.room(i) << ")";
      r.push_back(os.str());
      os.str("");
    }
  if (!c.invariant.verified) {
    if (c.invariant.P.size() == 0) {
      bool unstable = false;
      for (const auto& f : c.findings) unstable |= f.find("not stable at vertex") != std::string::npos;
      r.push_back(unstable ? "no invariant ellipsoid: the error dynamics are not stable at some vertex of the enclosed (G, D) set (findings)"
                           : "no invariant ellipsoid: the decrease LMIs with the initial set and the invariance constraints have no solution (infeasible or a numerical failure of the solver) at any alpha searched");
    } else {
      os << "the invariant ellipsoid's decrease blocks are not proved negative definite (verified smallest eigenvalue "
         << c.invariant.verified_min_eigenvalue << ")";
      r.push_back(os.str());
      os.str("");
    }
  }
  if (c.invariant.P.size() && !c.initial_set_contained) r.push_back("the initial set is not inside the invariant ellipsoid");
  if (c.invariant.P.size() && !c.invariance_closes) {
    os << "invariance does not close: the invariant ellipsoid reaches " << c.invariance_ratio
       << " of the room (needs < 1) between the reference class and the envelope's bounds";
    r.push_back(os.str());
    os.str("");
  }
  if (!c.ultimate.verified) r.push_back("the ultimate-bound ellipsoid is not verified");
  if (reasons) *reasons = r;
  if (c.scale != 1.0) return Verdict::kScaledDiagnostic;
  return r.empty() ? Verdict::kCertified : Verdict::kNotCertified;
}

namespace {

/// The problem data every solve over (envelope, premises) shares: all but the vertex set's
/// stability margin, the ellipsoid kind and the warm start.
ProblemSpec BaseSpec(const OperatingEnvelope& envelope, const EnvelopeCertifyOptions& o, double a0, double q0,
                     const ErrorDynamics& dyn, const std::vector<EnvelopeVertex>& vertices, const Eigen::VectorXd& room) {
  const int n = envelope.n, N = dyn.size;
  ProblemSpec spec;
  spec.dyn = &dyn;
  spec.vertices = &vertices;
  spec.scale = o.scale;
  spec.a0 = a0;
  spec.q0 = q0;
  spec.max_iterations = o.max_iterations;
  spec.room = room;
  spec.T = BalancingScale(dyn);
  if (o.loop == EnvelopeLoop::kObserver) {
    spec.xbar_cap.resize(2 * n);
    for (int i = 0; i < n; ++i) {
      spec.xbar_cap(2 * i) = envelope.q_max(i) - envelope.q_min(i);
      spec.xbar_cap(2 * i + 1) = 2.0 * envelope.qd_max(i);
    }
  }
  spec.z0_lo.resize(N);
  spec.z0_hi.resize(N);
  if (o.loop == EnvelopeLoop::kObserver) {
    spec.z0_lo << envelope.xbar0_min, envelope.e0_min;
    spec.z0_hi << envelope.xbar0_max, envelope.e0_max;
  } else {
    spec.z0_lo = envelope.e0_min;
    spec.z0_hi = envelope.e0_max;
  }
  return spec;
}

/// Whether the invariant claim (verified) holds: the initial set inside, and every error
/// coordinate's reach below its room. Returns the invariance ratio in *ratio.
bool InvarianceHolds(const EllipsoidClaim& claim, const ProblemSpec& spec, const Eigen::VectorXd& room, int n,
                     bool* contained, double* ratio_out) {
  *contained = internal::MaxOverBoxVertices(claim.P, spec.z0_lo, spec.z0_hi) <= 1.0;
  double ratio = 0.0;
  const double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    ratio = std::max(ratio, room(2 * i) > 0 ? claim.e_q_reach(i) / room(2 * i) : inf);
    ratio = std::max(ratio, room(2 * i + 1) > 0 ? claim.e_qd_reach(i) / room(2 * i + 1) : inf);
  }
  *ratio_out = ratio * ratio;
  return *contained && ratio < 1.0;
}

/// Certification without margins (the unit the margin bisections repeat).
/// `fixed_alpha` > 0: no alpha search, one solve per ellipsoid at (fixed_alpha,
/// fixed_alpha_ultimate) (the margin bisections: a certificate found at a fixed alpha is a
/// certificate, so the margins are lower bounds); `skip_ultimate` keeps `reuse_ultimate`.
EnvelopeCertificate CertifyOnce(const OperatingEnvelope& envelope, const ControllerBounds& ctl,
                                const EnvelopeCertifyOptions& o, const EnclosedPremises* reuse,
                                double fixed_alpha = 0.0, double fixed_alpha_ultimate = 0.0,
                                const EllipsoidClaim* reuse_ultimate = nullptr,
                                const EnvelopeCertificate* claimed = nullptr, std::vector<int>* warm_start = nullptr) {
  std::string why;
  if (!envelope.IsValid(&why)) throw InputError(why);
  if (!o.IsValid(&why)) throw InputError("certify options: " + why);
  const int n = envelope.n;
  if (ctl.g_m.size() != n || ctl.g_M.size() != n) throw InputError("controller: g_m and g_M need one value per joint");
  for (int i = 0; i < n; ++i)
    if (!(ctl.g_m(i) > 0 && ctl.g_m(i) <= ctl.g_M(i))) throw InputError("controller: need 0 < g_m,i <= g_M,i");
  EnvelopeCertificate c;
  c.loop = o.loop;
  c.envelope = envelope;
  c.controller = ctl;
  c.scale = o.scale;
  c.fzlmi_version = Version();
  const auto t_start = std::chrono::steady_clock::now();
  const EnclosedPremises prem = reuse ? *reuse : EnclosePremises(envelope, ctl, o.enclosure);
  if (std::getenv("FZLMI_ENVELOPE_DEBUG"))
    std::fprintf(stderr, "enclosures %.3f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
  c.premises = prem.list;
  c.cells = prem.cells;
  c.d_min = prem.d_min;
  c.d_max = prem.d_max;
  c.a0 = prem.a0;
  c.q0 = prem.q0;
  c.findings = prem.findings;
  c.room = Room(envelope);

  const ErrorDynamics dyn = ErrorDynamics::Make(o.loop, ctl.gains);
  const std::vector<EnvelopeVertex> vertices = internal::VertexSet(prem.cells, prem.d_min, prem.d_max);
  ProblemSpec spec = BaseSpec(envelope, o, prem.a0, prem.q0, dyn, vertices, c.room);
  std::vector<int> warm;
  spec.warm = warm_start ? warm_start : &warm;
  int worst_vertex = -1;
  spec.sigma = StabilityMargin(dyn, vertices, o.scale, &worst_vertex);
  if (!(spec.sigma > 0)) {
    std::ostringstream os;
    os << "the error dynamics are not stable at vertex " << worst_vertex << " of the enclosed (G, D) set (largest real part of an eigenvalue "
       << -spec.sigma << "): no ellipsoid can be invariant";
    c.findings.push_back(os.str());
  }
  const int N = dyn.size;

  // The invariant ellipsoid.
  spec.invariant = true;
  auto solve = [&](double fixed) {
    if (fixed > 0) {
      ++c.lmi_solves;
      AlphaSolve s = SolveAtAlpha(spec, fixed);
      c.alpha_history.emplace_back(fixed, s.ok ? s.objective : std::numeric_limits<double>::infinity());
      return s;
    }
    return SearchAlpha(spec, o, &c.alpha_history, &c.lmi_solves);
  };
  // A claimed certificate (CheckEnvelopeCertificate): its ellipsoids are verified, never solved for.
  auto given = [](const EllipsoidClaim& g) {
    AlphaSolve s;
    s.ok = g.P.size() > 0;
    s.claim.P = g.P;
    s.claim.alpha = g.alpha;
    s.claim.beta_a = g.beta_a;
    s.claim.beta_r = g.beta_r;
    return s;
  };
  AlphaSolve inv = claimed ? given(claimed->invariant) : solve(fixed_alpha);
  if (inv.ok && inv.claim.P.rows() != N) inv.ok = false;
  if (inv.ok) {
    c.invariant = inv.claim;
    const auto tv = std::chrono::steady_clock::now();
    CompleteClaim(dyn, vertices, o.scale, prem.a0, prem.q0, ctl, &c.invariant);
    if (std::getenv("FZLMI_ENVELOPE_DEBUG"))
      std::fprintf(stderr, "verification %.3f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - tv).count());
    InvarianceHolds(c.invariant, spec, c.room, n, &c.initial_set_contained, &c.invariance_ratio);
    c.invariance_closes = c.invariance_ratio < 1.0;
  } else {
    c.invariance_ratio = std::numeric_limits<double>::infinity();
  }
  // The ultimate-bound ellipsoid.
  if (reuse_ultimate) {
    c.ultimate = *reuse_ultimate;
  } else {
    spec.invariant = false;
    AlphaSolve ult = claimed ? given(claimed->ultimate) : solve(fixed_alpha_ultimate);
    if (ult.ok && ult.claim.P.rows() != N) ult.ok = false;
    if (ult.ok) {
      c.ultimate = ult.claim;
      CompleteClaim(dyn, vertices, o.scale, prem.a0, prem.q0, ctl, &c.ultimate);
    }
  }
  c.verdict = DecideVerdict(c, &c.reasons);
  return c;
}

}  // namespace

namespace internal {

EnvelopeCertificate ReverifyClaims(const EnvelopeCertificate& claimed, const OperatingEnvelope& envelope,
                                   const ControllerBounds& controller, const EnvelopeCertifyOptions& options) {
  EnvelopeCertifyOptions o = options;
  o.loop = claimed.loop;
  o.scale = claimed.scale;
  return CertifyOnce(envelope, controller, o, nullptr, 0.0, 0.0, nullptr, &claimed);
}

bool MarginCertifies(const EnvelopeCertificate& base, const std::string& quantity, double factor,
                     const EnvelopeCertifyOptions& options) {
  const OperatingEnvelope e = base.envelope.Scaled(quantity, factor);
  std::string w;
  if (!e.IsValid(&w)) return false;
  EnvelopeCertifyOptions o = options;
  o.loop = base.loop;
  try {
    const EnclosedPremises p = EnclosePremises(e, base.controller, o.enclosure);
    const bool same = quantity == "reference" || quantity == "initial_error";
    return CertifyOnce(e, base.controller, o, &p, base.invariant.alpha, base.ultimate.alpha, same ? &base.ultimate : nullptr)
               .verdict == Verdict::kCertified;
  } catch (const NumericalError&) {
    return false;
  }
}

bool UncertaintyScaleHoldsFrom(const EnvelopeCertificate& base, const std::string& part, double factor,
                               const EnvelopeCertifyOptions& options, std::vector<int>* warm) {
  if (part != "coupling" && part != "input_gain")
    throw InputError("s_star: unknown part '" + part + "' (expected coupling or input_gain)");
  if (!(factor >= 0) || !std::isfinite(factor)) return false;
  if (base.invariant.P.size() == 0 || !(base.invariant.alpha > 0)) return false;
  EnvelopeCertifyOptions o = options;
  o.loop = base.loop;
  o.scale = 1.0;
  const ErrorDynamics dyn = ErrorDynamics::Make(base.loop, base.controller.gains);
  const std::vector<EnvelopeVertex> vertices =
      ScaledParts(VertexSet(base.cells, base.d_min, base.d_max), part == "coupling" ? factor : 1.0,
                  part == "input_gain" ? factor : 1.0);
  ProblemSpec spec = BaseSpec(base.envelope, o, base.a0, base.q0, dyn, vertices, base.room);
  spec.warm = warm;
  spec.invariant = true;
  spec.sigma = StabilityMargin(dyn, vertices, 1.0, nullptr);
  if (!(spec.sigma > 0) || !(base.invariant.alpha < 2.0 * spec.sigma)) return false;
  AlphaSolve s = SolveAtAlpha(spec, base.invariant.alpha);
  if (!s.ok || s.claim.P.rows() != dyn.size) return false;
  CompleteClaim(dyn, vertices, 1.0, base.a0, base.q0, base.controller, &s.claim);
  bool contained = false;
  double ratio = 0.0;
  return s.claim.verified && InvarianceHolds(s.claim, spec, base.room, base.envelope.n, &contained, &ratio);
}

bool UncertaintyScaleHolds(const EnvelopeCertificate& base, const std::string& part, double factor,
                           const EnvelopeCertifyOptions& options) {
  return UncertaintyScaleHoldsFrom(base, part, factor, options, nullptr);
}

}  // namespace internal

EnvelopeCertificate CertifyEnvelope(const OperatingEnvelope& envelope, const ControllerBounds& controller,
                                    const EnvelopeCertifyOptions& options) {
  std::string why;
  if (!envelope.IsValid(&why)) throw InputError(why);
  if (!options.IsValid(&why)) throw InputError("certify options: " + why);
  const EnclosedPremises premises = EnclosePremises(envelope, controller, options.enclosure);
  std::vector<int> warm;
  EnvelopeCertificate c = CertifyOnce(envelope, controller, options, &premises, 0.0, 0.0, nullptr, nullptr, &warm);
  if (c.scale != 1.0) return c;
  const bool ok = c.verdict == Verdict::kCertified;
  // Physical margins: the largest factor on one envelope quantity that still certifies.
  for (const std::string& q : options.margin_quantities) {
    PhysicalMargin m;
    m.quantity = q;
    if (q == "payload" && envelope.parameters.payload.hi == 0.0) continue;
    auto certifies = [&](double f) {
      ++m.certifications;
      EnvelopeCertifyOptions o = options;
      o.margin_quantities.clear();
      const OperatingEnvelope e = envelope.Scaled(q, f);
      std::string w;
      if (!e.IsValid(&w)) return false;
      // The reference box and the initial errors do not enter the premises or the ultimate
      // ellipsoid: only the invariant one is solved again (at the certificate's alpha).
      const bool same_premises = q == "reference" || q == "initial_error";
      // Each bisection step starts from the base certification's binding blocks (a copy, so
      // that no step depends on the one before).
      std::vector<int> seed = warm;
      try {
        if (same_premises)
          return CertifyOnce(e, controller, o, &premises, c.invariant.alpha, 0.0, &c.ultimate, nullptr, &seed).verdict ==
                 Verdict::kCertified;
        const EnclosedPremises p = EnclosePremises(e, controller, o.enclosure);
        return CertifyOnce(e, controller, o, &p, c.invariant.alpha, c.ultimate.alpha, nullptr, nullptr, &seed).verdict ==
               Verdict::kCertified;
      } catch (const NumericalError&) {
        return false;
      }
    };
    double lo = ok ? 1.0 : 0.0, hi = ok ? options.margin_max_factor : 1.0;
    if (ok && certifies(hi)) {
      m.factor = hi;
      m.failing = 0.0;
    } else {
      for (int k = 0; k < options.margin_bisections; ++k) {
        const double mid = 0.5 * (lo + hi);
        if (certifies(mid)) lo = mid;
        else hi = mid;
      }
      m.factor = lo;
      m.failing = hi;
    }
    c.margins.push_back(m);
  }
  // s*, per part of E (a diagnostic: which part of the model error limits the certificate).
  const bool inv_holds = c.invariant.verified && c.initial_set_contained && c.invariance_closes;
  if (options.s_star_bisections > 0 && c.invariant.P.size() > 0) {
    for (const char* part : kUncertaintyParts) {
      UncertaintyScale u;
      u.part = part;
      auto holds = [&](double f) {
        ++u.solves;
        std::vector<int> seed = warm;
        try {
          return internal::UncertaintyScaleHoldsFrom(c, part, f, options, &seed);
        } catch (const NumericalError&) {
          return false;
        }
      };
      double lo = inv_holds ? 1.0 : 0.0, hi = inv_holds ? options.s_star_max_factor : 1.0;
      if (inv_holds && holds(hi)) {
        u.factor = hi;
        u.failing = 0.0;
      } else {
        for (int k = 0; k < options.s_star_bisections; ++k) {
          // Above 1 the factor is a ratio: bisect its logarithm (3 % steps on [1, 8] after 6).
          const double mid = lo >= 1.0 ? std::sqrt(lo * hi) : 0.5 * (lo + hi);
          if (holds(mid)) lo = mid;
          else hi = mid;
        }
        u.factor = lo;
        u.failing = hi;
      }
      c.s_star.push_back(u);
    }
  }
  return c;
}

}  // namespace fzlmi::design
