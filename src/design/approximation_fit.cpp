#include "fzlmi/design/approximation_fit.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "fzlmi/core/error.hpp"
#include "fzlmi/design/uncertainty_set.hpp"
#include "minimax_fit.hpp"

namespace fzlmi::design {

namespace {

// g_ii(q) for every joint and psi_i(q) for every joint at one sample.
struct Sample {
  Eigen::VectorXd g;                 // diagonal of M^-1(q)
  std::vector<Eigen::VectorXd> psi;  // per joint
};

Sample Evaluate(const robot::Manipulator& model, const fuzzy::FuzzyRuleBases& bases, const Eigen::VectorXd& q,
                fuzzy::FuzzyRuleBases::Values* values) {
  const int n = static_cast<int>(q.size());
  Eigen::MatrixXd M(n, n);
  model.Inertia(q, &M);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
  if (!lu.isInvertible()) throw NumericalError("approximation fit: the inertia matrix is singular in the region");
  Sample s;
  s.g = lu.inverse().diagonal();
  // The g systems read positions only (FuzzyRuleBases::Options::g_inputs).
  Eigen::VectorXd z = Eigen::VectorXd::Zero(2 * n);
  z.head(n) = q;
  bases.Evaluate(z.data(), values);
  const auto& off = bases.g_offsets();
  for (int i = 0; i < n; ++i) s.psi.push_back(values->psi.segment(off[i], off[i + 1] - off[i]));
  return s;
}

using internal::AddDiagonalEntry;  // (minimax_fit.hpp: one copy of the LP-row helpers)
using internal::SortCoefficients;

struct FitProblem {
  // Which joints the problem holds, the offset of each one's theta in x, and e's index.
  std::vector<int> joints;
  std::vector<int> offset;
  int e_var = 0;
  lmi::SdpProblem sdp;
};

// minimise e s.t. |g_i(q_k) - theta_i^T psi_i(q_k)| <= e for the joints in `joints`, and
// theta in Omega_g (`constrained`). SDPA form: sum x_j F_j - F_0 >= 0, variables 1-based.
FitProblem BuildFit(const std::vector<Sample>& samples, const std::vector<int>& joints, bool constrained,
                    const ApproximationFitOptions& o) {
  FitProblem f;
  f.joints = joints;
  int m = 0;
  for (int i : joints) {
    f.offset.push_back(m);
    m += static_cast<int>(samples.front().psi[i].size());
  }
  f.e_var = m;
  f.sdp.num_vars = m + 1;
  f.sdp.c = Eigen::VectorXd::Zero(m + 1);
  f.sdp.c(m) = 1.0;
  lmi::SdpBlock lp;
  lp.diagonal = true;
  lp.label = "|g_ii - theta^T psi| <= e at every sample";
  int row = 0;
  for (const Sample& s : samples) {
    for (size_t a = 0; a < joints.size(); ++a) {
      const int i = joints[a];
      for (int sign : {+1, -1}) {
        // sign (theta^T psi - g) + e >= 0
        AddDiagonalEntry(&lp, f.e_var + 1, row, 1.0);
        for (int r = 0; r < s.psi[i].size(); ++r) AddDiagonalEntry(&lp, f.offset[a] + r + 1, row, sign * s.psi[i](r));
        AddDiagonalEntry(&lp, 0, row, sign * s.g(i));
        ++row;
      }
    }
  }
  if (constrained) {
    for (size_t a = 0; a < joints.size(); ++a) {
      // Joint i's box (the Frobenius reading has one g_m for every joint).
      const int i = joints[a];
      const int end = a + 1 < joints.size() ? f.offset[a + 1] : m;
      for (int x = f.offset[a]; x < end; ++x) {
        AddDiagonalEntry(&lp, x + 1, row, 1.0);  // theta >= g_m,i
        AddDiagonalEntry(&lp, 0, row, o.GLower(i));
        ++row;
        if (o.theta_g_bound == control::ThetaGBound::kElementwise) {
          AddDiagonalEntry(&lp, x + 1, row, -1.0);  // theta <= g_M,i
          AddDiagonalEntry(&lp, 0, row, -o.GUpper(i));
          ++row;
        }
      }
    }
  }
  lp.size = row;
  SortCoefficients(&lp);
  f.sdp.blocks.push_back(std::move(lp));
  if (constrained && o.theta_g_bound == control::ThetaGBound::kFrobenius) {
    // |theta| <= g_M as [[g_M I, theta], [theta^T, g_M]] >= 0.
    lmi::SdpBlock soc = internal::BallBlock(m, 0, o.g_M, "|Theta_g| <= g_M");
    f.sdp.blocks.push_back(std::move(soc));
  } else if (!constrained) {
    // Bounded without Omega_g: |theta| <= a radius far beyond any useful fit (100 times
    // the largest g_ii sampled per rule), so the LP has an optimum; reported if active.
    double gmax = 0.0;
    for (const Sample& s : samples) gmax = std::max(gmax, s.g.cwiseAbs().maxCoeff());
    lmi::SdpBlock box;
    box.diagonal = true;
    box.label = "|theta| <= 100 max g_ii";
    int r = 0;
    for (int x = 0; x < m; ++x) {
      for (int sign : {+1, -1}) {
        AddDiagonalEntry(&box, x + 1, r, sign);
        AddDiagonalEntry(&box, 0, r, -100.0 * std::max(gmax, 1.0));
        ++r;
      }
    }
    box.size = r;
    SortCoefficients(&box);
    f.sdp.blocks.push_back(std::move(box));
  }
  return f;
}

// The fitted theta of every joint in the problem, brought inside Omega_g exactly (an
// interior-point answer is inside to rounding; this makes it inside in floating point).
std::vector<Eigen::VectorXd> Thetas(const FitProblem& f, const Eigen::VectorXd& x, const std::vector<Sample>& samples,
                                    bool constrained, const ApproximationFitOptions& o) {
  std::vector<Eigen::VectorXd> out;
  for (size_t a = 0; a < f.joints.size(); ++a) {
    const int R = static_cast<int>(samples.front().psi[f.joints[a]].size());
    Eigen::VectorXd t = x.segment(f.offset[a], R);
    if (constrained) t = t.cwiseMax(o.GLower(f.joints[a]));
    if (constrained && o.theta_g_bound == control::ThetaGBound::kElementwise) t = t.cwiseMin(o.GUpper(f.joints[a]));
    out.push_back(t);
  }
  if (constrained && o.theta_g_bound == control::ThetaGBound::kFrobenius) {
    double sq = 0.0;
    for (const auto& t : out) sq += t.squaredNorm();
    if (sq > o.g_M * o.g_M)
      for (auto& t : out) t *= o.g_M / std::sqrt(sq) * (1.0 - 1e-15);
  }
  return out;
}

double MaxError(const std::vector<Sample>& samples, int joint, const Eigen::VectorXd& theta, int* where) {
  double worst = -1.0;
  for (size_t k = 0; k < samples.size(); ++k) {
    const double e = std::abs(samples[k].g(joint) - theta.dot(samples[k].psi[joint]));
    if (e > worst) {
      worst = e;
      if (where) *where = static_cast<int>(k);
    }
  }
  return worst;
}

lmi::BarrierSolver::Result SolveFit(const FitProblem& f, const ApproximationFitOptions& o, const char* what) {
  const lmi::BarrierSolver solver(o.solver);
  lmi::BarrierSolver::Result r = solver.Solve(f.sdp, lmi::SolveMode::kMinimiseObjective);
  const lmi::SolverStatus st = r.summary.status;
  if (st == lmi::SolverStatus::kInfeasible)
    throw NumericalError(std::string("approximation fit (") + what +
                         "): the projection set of theta_g is empty (|Theta_g| <= g_M with every element >= g_m)");
  // A fit that stopped short is still a valid theta: eps0 is re-measured from it below, so
  // only a failure without a usable x is an error.
  if (st != lmi::SolverStatus::kOptimal && st != lmi::SolverStatus::kOptimalInaccurate &&
      st != lmi::SolverStatus::kIterationLimit && st != lmi::SolverStatus::kNumericalFailure)
    throw NumericalError(std::string("approximation fit (") + what + "): the LMI core ended " + lmi::ToString(st));
  if (r.x.size() != f.sdp.num_vars || !r.x.allFinite())
    throw NumericalError(std::string("approximation fit (") + what + "): the LMI core returned no solution");
  return r;
}

}  // namespace

bool ApproximationFitOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (q_min.size() == 0 || q_min.size() != q_max.size()) return fail("q_min and q_max need one entry per joint");
  for (int i = 0; i < q_min.size(); ++i)
    if (!std::isfinite(q_min(i)) || !std::isfinite(q_max(i)) || q_min(i) > q_max(i))
      return fail("q_max must be >= q_min (finite) for every joint");
  if (samples < 2 || samples > 1000) return fail("samples must be in [2, 1000]");
  if (recheck_refine < 1 || recheck_refine > 64) return fail("recheck_refine must be in [1, 64]");
  const bool frob = theta_g_bound == control::ThetaGBound::kFrobenius;
  if (!(g_m > 0.0 && g_M >= g_m && std::isfinite(g_M))) return fail("need 0 < g_m <= g_M");
  if (frob && !(g_M > g_m)) return fail("the Frobenius reading needs g_m < g_M");
  if (g_m_joint.size() != g_M_joint.size() || (g_m_joint.size() != 0 && g_m_joint.size() != q_min.size()))
    return fail("g_m_joint and g_M_joint must both be empty or have one entry per joint");
  for (Eigen::Index i = 0; i < g_m_joint.size(); ++i) {
    if (!(g_m_joint(i) > 0.0 && g_M_joint(i) >= g_m_joint(i) && std::isfinite(g_M_joint(i))))
      return fail("joint " + std::to_string(i + 1) + ": need 0 < g_m,i <= g_M,i");
    if (frob && (g_m_joint(i) != g_m || g_M_joint(i) != g_M))
      return fail("the Frobenius reading has one set for every joint: per-joint bounds must all be [g_m, g_M]");
  }
  std::string e;
  if (!solver.IsValid(&e)) return fail("solver: " + e);
  return true;
}

double ApproximationError(const robot::Manipulator& model, const fuzzy::FuzzyRuleBases& bases, int joint,
                          const Eigen::VectorXd& theta, const Eigen::VectorXd& q) {
  auto values = bases.MakeValues();
  const Sample s = Evaluate(model, bases, q, &values);
  if (theta.size() != s.psi[joint].size()) throw InputError("approximation error: theta has the wrong size");
  return s.g(joint) - theta.dot(s.psi[joint]);
}

ApproximationErrorReport FitApproximationError(const robot::Manipulator& model, const fuzzy::FuzzyRuleBases& bases,
                                               const ApproximationFitOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError("approximation fit: " + why);
  const int n = model.dof();
  if (bases.joints() != n || o.q_min.size() != n)
    throw InputError("approximation fit: the robot has " + std::to_string(n) + " joints, the region or the rule bases " +
                     std::to_string(o.q_min.size()) + " / " + std::to_string(bases.joints()));
  if (o.theta_g_bound == control::ThetaGBound::kFrobenius &&
      bases.total_g_rules() * o.g_m * o.g_m >= o.g_M * o.g_M)
    throw InputError("approximation fit: the projection set of Theta_g is empty or a point under the Frobenius reading "
                     "(" + std::to_string(bases.total_g_rules()) + " elements >= g_m with |Theta_g| <= g_M)");
  const std::vector<Eigen::VectorXd> fit_q = RegionGrid(o.q_min, o.q_max, o.samples);
  const std::vector<Eigen::VectorXd> re_q = RegionGrid(o.q_min, o.q_max, o.recheck_refine * (o.samples - 1) + 1);
  auto values = bases.MakeValues();
  std::vector<Sample> fit, re;
  for (const auto& q : fit_q) fit.push_back(Evaluate(model, bases, q, &values));
  for (const auto& q : re_q) re.push_back(Evaluate(model, bases, q, &values));

  ApproximationErrorReport rep;
  rep.source = ApproximationSource::kFitted;
  const bool frob = o.theta_g_bound == control::ThetaGBound::kFrobenius;
  rep.theta_g_bound = frob ? "frobenius" : "elementwise";
  rep.q_min = o.q_min;
  rep.q_max = o.q_max;
  rep.fit_points = static_cast<int>(fit.size());
  rep.recheck_points = static_cast<int>(re.size());
  rep.eps_fit.resize(n);
  rep.eps_recheck.resize(n);
  rep.eps_unconstrained.resize(n);
  rep.theta.resize(n);
  rep.worst_q.resize(n);
  // Elementwise: one independent LP per joint. Frobenius: the norm couples the joints, so
  // one problem minimises the largest error of all joints.
  std::vector<std::vector<int>> groups;
  if (frob) {
    groups.emplace_back();
    for (int i = 0; i < n; ++i) groups.back().push_back(i);
  } else {
    for (int i = 0; i < n; ++i) groups.push_back({i});
  }
  std::vector<lmi::SolverStatus> statuses;
  for (const auto& g : groups) {
    std::vector<Eigen::VectorXd> th;
    if (!frob && o.GLower(g[0]) == o.GUpper(g[0])) {
      // A fixed estimate: Omega_g of the joint is the one point g_m,i 1, nothing to fit.
      th.push_back(Eigen::VectorXd::Constant(fit.front().psi[g[0]].size(), o.GLower(g[0])));
    } else {
      const FitProblem fc = BuildFit(fit, g, true, o);
      const auto rc = SolveFit(fc, o, "constrained");
      statuses.push_back(rc.summary.status);
      rep.iterations += rc.summary.iterations;
      th = Thetas(fc, rc.x, fit, true, o);
    }
    const FitProblem fu = BuildFit(fit, g, false, o);
    const auto ru = SolveFit(fu, o, "unconstrained");
    rep.iterations += ru.summary.iterations;
    const auto thu = Thetas(fu, ru.x, fit, false, o);
    for (size_t a = 0; a < g.size(); ++a) {
      const int i = g[a];
      rep.theta[i] = th[a];
      rep.eps_fit(i) = MaxError(fit, i, th[a], nullptr);
      int where = 0;
      rep.eps_recheck(i) = MaxError(re, i, th[a], &where);
      rep.worst_q[i] = re_q[static_cast<size_t>(where)];
      rep.eps_unconstrained(i) = MaxError(fit, i, thu[a], nullptr);
    }
  }
  // The re-measure grid contains the fit grid, so eps_recheck >= eps_fit.
  rep.eps0 = rep.eps_recheck.cwiseMax(rep.eps_fit);
  lmi::SolverStatus worst = lmi::SolverStatus::kOptimal;
  for (auto s : statuses)
    if (s != lmi::SolverStatus::kOptimal) worst = s;
  rep.solver_status = lmi::ToString(worst);
  std::ostringstream m;
  bool per_joint = false, fixed = false;
  for (int i = 0; i < n; ++i) {
    per_joint |= o.GLower(i) != o.g_m || o.GUpper(i) != o.g_M;
    fixed |= !frob && o.GLower(i) == o.GUpper(i);
  }
  m << "minimax fit of theta_i^T psi_i(q) to g_ii(q) = [M^-1(q)]_ii on " << rep.fit_points
    << " region samples (an LP" << (frob ? "/SOCP" : "") << " solved by the LMI core, theta in the projection set, "
    << rep.theta_g_bound << (per_joint ? " with per-joint bounds" : "")
    << (fixed ? "; a joint with g_m,i = g_M,i has its one theta, no fit" : "") << "), the error re-measured on "
    << rep.recheck_points << " samples";
  rep.method = m.str();
  return rep;
}

}  // namespace fzlmi::design
