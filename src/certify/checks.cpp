#include "fzlmi/certify/checks.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

namespace fzlmi::certify {

const char* ToString(CheckKind k) {
  switch (k) {
    case CheckKind::kErrorUltimate: return "e_ultimate";
    case CheckKind::kStateUltimate: return "z_ultimate";
    case CheckKind::kInputBound: return "u_bound";
    case CheckKind::kThetaF: return "theta_f";
    case CheckKind::kThetaG: return "theta_g";
    case CheckKind::kLyapunovRate: return "lyapunov_rate";
  }
  return "?";
}

CheckKind CheckFromIndex(int i) { return static_cast<CheckKind>(i); }

bool CertifiedClaims::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  auto fin = [](double v) { return std::isfinite(v); };
  if (!fin(e_bound) || e_bound < 0 || !fin(u_bound) || u_bound < 0) return fail("bounds on |e| and |u| must be finite and >= 0");
  if (observer && (!fin(z_bound) || z_bound < 0)) return fail("bound on |z| must be finite and >= 0");
  if (!fin(f_M) || f_M <= 0 || !fin(g_m) || !fin(g_M) || !(0 < g_m && g_m <= g_M))
    return fail("projection bounds need f_M > 0 and 0 < g_m <= g_M");
  if (!theta_g_elementwise && !(g_m < g_M)) return fail("the Frobenius reading needs g_m < g_M");
  if (g_m_joint.size() != g_M_joint.size()) return fail("g_m_joint and g_M_joint need the same size");
  for (Eigen::Index i = 0; i < g_m_joint.size(); ++i)
    if (!fin(g_m_joint(i)) || !fin(g_M_joint(i)) || !(g_m <= g_m_joint(i) && g_m_joint(i) <= g_M_joint(i) &&
                                                      g_M_joint(i) <= g_M))
      return fail("per-joint projection bounds need g_m <= g_m,i <= g_M,i <= g_M for every joint");
  if (!theta_g_elementwise && g_m_joint.size() != 0 &&
      (g_m_joint.minCoeff() != g_m || g_m_joint.maxCoeff() != g_m || g_M_joint.minCoeff() != g_M ||
       g_M_joint.maxCoeff() != g_M))
    return fail("the Frobenius reading has one set for every joint: per-joint bounds must all be [g_m, g_M]");
  if (!fin(rate_a) || rate_a <= 0 || !fin(rate_b) || rate_b < 0 || !fin(rate_c) || rate_c < 0)
    return fail("decrease inequality needs a > 0, b >= 0, c >= 0");
  if (P_z.rows() == 0 || P_z.rows() != P_z.cols() || !P_z.allFinite()) return fail("P_z must be a finite square matrix");
  if (!fin(v_theta_max) || v_theta_max < 0) return fail("V_theta,max must be finite and >= 0");
  if (!fin(kappa) || kappa <= 0) return fail("kappa must be > 0");
  if (!fin(tolerance) || tolerance < 0) return fail("tolerance must be >= 0");
  return true;
}

double CertifiedClaims::DecreaseRadius() const {
  return (rate_b + std::sqrt(rate_b * rate_b + 4.0 * rate_a * rate_c)) / (2.0 * rate_a);
}

double CertifiedClaims::TransientTime(const Eigen::VectorXd& z0) const {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (P_z + P_z.transpose()), Eigen::EigenvaluesOnly);
  const double lmax = es.eigenvalues().maxCoeff();
  const double r = DecreaseRadius();
  const double rho = (1.0 + kappa) * r;
  const double delta = rate_a * rho * rho - rate_b * rho - rate_c;
  const double vz0 = 0.5 * z0.dot(P_z * z0);
  const double excess = vz0 - 0.5 * lmax * rho * rho;
  if (excess <= 0.0) return 0.0;
  if (!(delta > 0.0)) return std::numeric_limits<double>::infinity();
  return excess / delta;
}

double Ratio(double observed, double bound) {
  if (std::isnan(observed)) return observed;  // stays NaN: Record counts it as a violation
  if (bound > 0.0) return observed / bound;
  return observed > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
}

RunChecker::RunChecker(const CertifiedClaims& claims, const Eigen::VectorXd& z0)
    : claims_(claims), transient_(claims.TransientTime(z0)) {
  last_.fill(std::numeric_limits<double>::quiet_NaN());
}

void RunChecker::Record(CheckKind k, double ratio, double t) {
  auto& w = worst_[static_cast<size_t>(k)];
  ++w.samples;
  // A NaN sample (a state that is no number) does not satisfy the bound: a violation, as in
  // EnvelopeRunChecker::Record.
  if (!(ratio <= 1.0 + claims_.tolerance)) ++w.violations;
  // Strictly greater: the first time the worst ratio is reached is kept.
  if (ratio > w.ratio) {
    w.ratio = ratio;
    w.time = t;
  }
  last_[static_cast<size_t>(k)] = ratio;
}

void RunChecker::Observe(const CheckSample& s) {
  last_.fill(std::numeric_limits<double>::quiet_NaN());
  if (s.t >= transient_) {
    Record(CheckKind::kErrorUltimate, Ratio(s.e_norm, claims_.e_bound), s.t);
    if (claims_.observer) Record(CheckKind::kStateUltimate, Ratio(s.z_norm, claims_.z_bound), s.t);
    Record(CheckKind::kInputBound, Ratio(s.u_norm, claims_.u_bound), s.t);
  }
  Record(CheckKind::kThetaF, Ratio(s.theta_f_norm, claims_.f_M), s.t);
  // Theta_g: the largest of the ratios of each side of its set (lower side as g_m / min),
  // joint by joint under the element-wise reading when the sample has the joints' ranges.
  double rg;
  const Eigen::Index nj = s.theta_g_min_joint.size();
  if (claims_.theta_g_elementwise && nj > 0) {
    if (s.theta_g_max_joint.size() != nj || (claims_.g_m_joint.size() != 0 && claims_.g_m_joint.size() != nj))
      throw std::invalid_argument("theta_g check: the sample's joint count differs from the claims'");
    rg = Ratio(s.theta_g_max_joint(0), claims_.GUpper(0));
    rg = std::max(rg, Ratio(claims_.GLower(0), s.theta_g_min_joint(0)));
    for (Eigen::Index i = 1; i < nj; ++i) {
      const int j = static_cast<int>(i);
      rg = std::max(rg, Ratio(s.theta_g_max_joint(i), claims_.GUpper(j)));
      rg = std::max(rg, Ratio(claims_.GLower(j), s.theta_g_min_joint(i)));
    }
  } else {
    rg = Ratio(claims_.theta_g_elementwise ? s.theta_g_max : s.theta_g_norm, claims_.g_M);
    rg = std::max(rg, Ratio(claims_.g_m, s.theta_g_min));
  }
  Record(CheckKind::kThetaG, rg, s.t);
  if (s.has_dvdt) {
    const double z = s.z_norm;
    const double rhs_pos = claims_.rate_b * z + claims_.rate_c;  // what may make V grow
    const double lhs = s.dvdt + claims_.rate_a * z * z;          // must stay below it
    last_margin_ = rhs_pos - lhs;
    double ratio;
    if (rhs_pos > 0.0) {
      ratio = lhs / rhs_pos;
    } else {
      ratio = lhs > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
    }
    Record(CheckKind::kLyapunovRate, ratio, s.t);
  }
}

bool RunChecker::violated() const {
  for (const auto& w : worst_)
    if (w.violations > 0) return true;
  return false;
}

}  // namespace fzlmi::certify
