#include "fzlmi/design/uncertainty_config.hpp"

#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "fzlmi/core/error.hpp"

namespace fzlmi::design {

const char* ToString(CouplingSource s) { return s == CouplingSource::kModel ? "model" : "bounds"; }

namespace {

// Built with += (GCC 12's -Wrestrict misfires on "literal" + std::string&&).
std::string Label(const char* stem, int a, int b = -1) {
  std::string s(stem);
  s += std::to_string(a);
  if (b >= 0) s += std::to_string(b);
  return s;
}

int CountKey(const io::ConfigNode& node, const std::string& key, long long fallback, long long lo, long long hi) {
  const long long v = node.Integer(key, fallback);
  if (v < lo || v > hi) {
    const auto child = node.Find(key);
    const std::string msg = "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (child) child->Fail(msg);
    node.Fail(key + " " + msg);
  }
  return static_cast<int>(v);
}

}  // namespace

UncertaintySetConfig ReadUncertaintySetConfig(const io::ConfigNode& node, int n) {
  UncertaintySetConfig c;
  // Not written: the caller's default (vertex for the multi-affine sf and obd, certify_setup).
  if (node.Has("mode"))
    c.mode = node.Choice("mode", {"grid", "vertex"}) == "vertex" ? UncertaintyMode::kVertex : UncertaintyMode::kGrid;
  const io::ConfigNode coupling = node["coupling"];
  c.coupling_source =
      coupling.Choice("source", {"model", "bounds"}) == "model" ? CouplingSource::kModel : CouplingSource::kBounds;
  if (c.coupling_source == CouplingSource::kModel) {
    c.q_min = coupling.Vector("q_min", n);
    c.q_max = coupling.Vector("q_max", n);
    for (int i = 0; i < n; ++i)
      if (c.q_min(i) > c.q_max(i)) coupling["q_max"].Fail("q_max must be >= q_min for every joint");
    c.coupling_samples = CountKey(coupling, "samples", 9, 1, 10000);
  } else {
    c.h_min = coupling.Number("h_min");
    c.h_max = coupling.Number("h_max");
    if (c.h_min > c.h_max) coupling["h_max"].Fail("h_max must be >= h_min");
    c.coupling_samples = CountKey(coupling, "samples", 3, 1, 10000);
  }
  const io::ConfigNode approx = node["approximation_error"];
  c.eps_source = approx.Choice("source", {"given", "fitted"}, "given") == "fitted" ? ApproximationSource::kFitted
                                                                               : ApproximationSource::kGiven;
  if (c.eps_source == ApproximationSource::kGiven) {
    c.eps0 = approx.Vector("eps0", n);
    for (int i = 0; i < n; ++i)
      if (c.eps0(i) < 0.0) approx["eps0"].Fail("every eps0 must be >= 0");
  } else {
    // eps0 is what the fit computes: a given one as well would be ambiguous.
    if (const auto e = approx.Find("eps0")) e->Fail("eps0 is computed when source is fitted: remove it or use source: given");
    const io::ConfigNode region = approx["region"];
    c.fit_q_min = region.Vector("q_min", n);
    c.fit_q_max = region.Vector("q_max", n);
    for (int i = 0; i < n; ++i)
      if (c.fit_q_min(i) > c.fit_q_max(i)) region["q_max"].Fail("q_max must be >= q_min for every joint");
    c.fit_samples = CountKey(region, "samples", 17, 2, 1000);
    c.fit_recheck_refine = CountKey(approx, "recheck_refine", 4, 1, 64);
  }
  c.eps_samples = CountKey(approx, "samples", 3, 1, 1000);
  c.d_samples = CountKey(node, "inverse_gain_samples", 3, 1, 1000);
  if (const auto r = node.Find("recheck")) {
    c.refine = CountKey(*r, "refine", 2, 1, 16);
    c.random_samples = CountKey(*r, "random_samples", 1000, 0, 10'000'000);
    c.seed = static_cast<unsigned>(CountKey(*r, "seed", 1, 0, 2'000'000'000));
  }
  // Bounded up front: the grid is a product, so a few samples keys can ask for more points
  // than memory holds (10,000 samples per joint: 1e8 points, 4.7 GB before anything else).
  for (const int refine : {1, c.refine}) {
    const long double points = ConfiguredSetPointCount(c, n, refine);
    if (points > kMaxConfiguredSetPoints) {
      std::ostringstream os;
      os << "the uncertainty set would have " << static_cast<double>(points) << " points"
         << (refine > 1 ? " in its re-check (recheck.refine = " + std::to_string(refine) + ")" : std::string())
         << ", more than " << static_cast<double>(kMaxConfiguredSetPoints)
         << ": it is the product of coupling.samples (per moving joint), approximation_error.samples and "
            "inverse_gain_samples (per joint); lower them";
      const auto at = coupling.Find("samples");
      if (at) at->Fail(os.str());
      node.Fail(os.str());
    }
  }
  return c;
}

long double ConfiguredSetPointCount(const UncertaintySetConfig& c, int n, int refine) {
  auto refined = [refine](int k) { return static_cast<long double>(k <= 1 ? 1 : refine * (k - 1) + 1); };
  long double points = 1.0L;
  if (c.coupling_source == CouplingSource::kModel) {
    for (int i = 0; i < n && i < c.q_min.size() && i < c.q_max.size(); ++i)
      if (c.q_min(i) != c.q_max(i)) points *= refined(c.coupling_samples);
  } else {
    points *= std::pow(refined(c.coupling_samples), static_cast<long double>(n * (n - 1) / 2));
    points *= std::pow(refined(c.d_samples), static_cast<long double>(n));  // g*_i
  }
  points *= std::pow(refined(c.eps_samples), static_cast<long double>(n));
  points *= std::pow(refined(c.d_samples), static_cast<long double>(n));
  return points;
}

namespace {

int Refined(int k, int r) { return k <= 1 ? 1 : r * (k - 1) + 1; }

// The q samples of the region (product, joint 1 slowest).
std::vector<Eigen::VectorXd> RegionSamples(const UncertaintySetConfig& cfg, int refine) {
  return RegionGrid(cfg.q_min, cfg.q_max, Refined(cfg.coupling_samples, refine));
}

// Cartesian product of per-coordinate value lists, last coordinate fastest.
template <typename F>
void ForEachProduct(const std::vector<std::vector<double>>& axes, F&& f) {
  const size_t p = axes.size();
  std::vector<size_t> idx(p, 0);
  Eigen::VectorXd v(static_cast<Eigen::Index>(p));
  if (p == 0) {
    f(v);
    return;
  }
  while (true) {
    for (size_t i = 0; i < p; ++i) v(static_cast<Eigen::Index>(i)) = axes[i][idx[i]];
    f(v);
    int j = static_cast<int>(p) - 1;
    while (j >= 0 && ++idx[j] == axes[j].size()) idx[j--] = 0;
    if (j < 0) break;
  }
}

std::string VecText(const Eigen::VectorXd& v) {
  std::ostringstream s;
  s.precision(4);
  s << "(";
  for (int i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v(i);
  s << ")";
  return s.str();
}

Eigen::MatrixXd InverseInertia(const robot::Manipulator& model, const Eigen::VectorXd& q) {
  Eigen::MatrixXd M(q.size(), q.size());
  model.Inertia(q, &M);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
  if (!lu.isInvertible()) throw NumericalError("the inertia matrix is singular at q = " + VecText(q));
  return lu.inverse();
}

// True when every joint has the same box.
bool IsUniform(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  for (Eigen::Index i = 1; i < lo.size(); ++i)
    if (lo(i) != lo(0) || hi(i) != hi(0)) return false;
  return true;
}

// Joint i's d_i = 1/g-hat_i axis in [1/g_M,i, 1/g_m,i] (one point for a fixed estimate).
std::vector<double> InverseGainAxis(double g_lo, double g_hi, int samples) {
  if (g_lo == g_hi) return {1.0 / g_lo};
  return UniformGrid(1.0 / g_hi, 1.0 / g_lo, samples);
}

void CheckBounds(int n, const Eigen::VectorXd& g_lower, const Eigen::VectorXd& g_upper) {
  if (g_lower.size() != n || g_upper.size() != n)
    throw InputError("uncertainty set: the bounds g_m, g_M need one entry per joint");
  for (int i = 0; i < n; ++i)
    if (!(g_lower(i) > 0.0 && g_upper(i) >= g_lower(i) && std::isfinite(g_upper(i))))
      throw InputError("uncertainty set: joint " + std::to_string(i + 1) + " needs 0 < g_m,i <= g_M,i");
}

std::string InverseGainText(const Eigen::VectorXd& g_lower, const Eigen::VectorXd& g_upper) {
  if (IsUniform(g_lower, g_upper)) return "d in [1/g_M, 1/g_m]";
  std::ostringstream s;
  s.precision(4);
  for (Eigen::Index i = 0; i < g_lower.size(); ++i)
    s << (i ? ", " : "") << "d_" << i + 1 << " in [" << 1.0 / g_upper(i) << ", " << 1.0 / g_lower(i) << "]";
  return s.str();
}

void CheckModel(const std::vector<Eigen::VectorXd>& qs, const std::vector<Eigen::MatrixXd>& Gs,
                const Eigen::VectorXd& g_lower, const Eigen::VectorXd& g_upper, ModelCheck* check) {
  if (!check) return;
  const int n = static_cast<int>(Gs.front().rows());
  check->g_min = Gs.front();
  check->g_max = Gs.front();
  for (const auto& G : Gs) {
    check->g_min = check->g_min.cwiseMin(G);
    check->g_max = check->g_max.cwiseMax(G);
  }
  check->g_diag_min = check->g_min.diagonal();
  check->g_diag_max = check->g_max.diagonal();
  const bool per_joint = !IsUniform(g_lower, g_upper);
  for (int i = 0; i < n; ++i) {
    // The worst sample on each side, once per joint.
    size_t kmin = 0, kmax = 0;
    for (size_t k = 0; k < Gs.size(); ++k) {
      if (Gs[k](i, i) < Gs[kmin](i, i)) kmin = k;
      if (Gs[k](i, i) > Gs[kmax](i, i)) kmax = k;
    }
    std::ostringstream s;
    s.precision(6);
    // Joint i's own bounds (named g_m,i / g_M,i when the joints' boxes differ).
    const double g_m = g_lower(i), g_M = g_upper(i);
    const std::string sub = per_joint ? "," + std::to_string(i + 1) : "";
    // A relative 1e-9 keeps rounding of M^-1 from flagging a bound met exactly.
    if (Gs[kmin](i, i) < g_m * (1.0 - 1e-9)) {
      s << "g_" << i + 1 << i + 1 << "(q) = " << Gs[kmin](i, i) << " < g_m" << sub << " = " << g_m << " at q = "
        << VecText(qs[kmin]) << " (Assumption 2 violated)";
      check->violations.push_back(s.str());
      s.str("");
    }
    if (Gs[kmax](i, i) > g_M * (1.0 + 1e-9)) {
      s << "g_" << i + 1 << i + 1 << "(q) = " << Gs[kmax](i, i) << " > g_M" << sub << " = " << g_M << " at q = "
        << VecText(qs[kmax]) << " (Assumption 2 violated)";
      check->violations.push_back(s.str());
    }
  }
}

void NameCoordinates(LambdaSet* set, const UncertaintySetConfig& cfg, int n) {
  if (cfg.coupling_source == CouplingSource::kModel) {
    for (int i = 0; i < n; ++i) set->coordinate_names.push_back(Label("q", i + 1));
  } else {
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) set->coordinate_names.push_back(Label("H", i + 1, j + 1));
  }
  for (int i = 0; i < n; ++i) set->coordinate_names.push_back(Label("eps", i + 1));
  for (int i = 0; i < n; ++i) set->coordinate_names.push_back(Label("d", i + 1));
  if (cfg.coupling_source == CouplingSource::kBounds)
    for (int i = 0; i < n; ++i) set->coordinate_names.push_back(Label("gstar", i + 1));
}

}  // namespace

LambdaSet BuildConfiguredSet(const UncertaintySetConfig& cfg, int n, const robot::Manipulator* model, double g_m,
                             double g_M, int refine, ModelCheck* check) {
  if (!(g_m > 0.0 && g_M > g_m)) throw InputError("uncertainty set: need 0 < g_m < g_M");
  return BuildConfiguredSet(cfg, n, model, Eigen::VectorXd::Constant(n, g_m), Eigen::VectorXd::Constant(n, g_M), refine,
                            check);
}

LambdaSet BuildConfiguredSet(const UncertaintySetConfig& cfg, int n, const robot::Manipulator* model,
                             const Eigen::VectorXd& g_lower, const Eigen::VectorXd& g_upper, int refine,
                             ModelCheck* check) {
  CheckBounds(n, g_lower, g_upper);
  if (cfg.eps0.size() != n) throw InputError("uncertainty set: eps0 must have one entry per joint");
  LambdaSet set;
  set.n = n;
  set.mode = UncertaintyMode::kGrid;
  NameCoordinates(&set, cfg, n);
  std::vector<std::vector<double>> axes;
  for (int i = 0; i < n; ++i) axes.push_back(UniformGrid(-cfg.eps0(i), cfg.eps0(i), Refined(cfg.eps_samples, refine)));
  for (int i = 0; i < n; ++i) axes.push_back(InverseGainAxis(g_lower(i), g_upper(i), Refined(cfg.d_samples, refine)));
  std::ostringstream desc;
  if (cfg.coupling_source == CouplingSource::kModel) {
    if (!model) throw InputError("uncertainty_set.coupling.source: model needs a robot model");
    if (model->dof() != n) throw InputError("uncertainty set: the robot has " + std::to_string(model->dof()) + " joints");
    const std::vector<Eigen::VectorXd> qs = RegionSamples(cfg, refine);
    std::vector<Eigen::MatrixXd> Gs;
    Gs.reserve(qs.size());
    for (const auto& q : qs) Gs.push_back(InverseInertia(*model, q));
    CheckModel(qs, Gs, g_lower, g_upper, check);
    for (size_t k = 0; k < qs.size(); ++k) {
      const Eigen::MatrixXd& G = Gs[k];
      ForEachProduct(axes, [&](const Eigen::VectorXd& v) {
        UncertaintyPoint p;
        p.H = G;
        for (int i = 0; i < n; ++i) p.H(i, i) = v(i);
        p.d = v.segment(n, n);
        p.g_star = G.diagonal() - v.head(n);
        p.coords.resize(3 * n);
        p.coords << qs[k], v;
        set.points.push_back(std::move(p));
      });
    }
    desc << "model " << model->name() << ", " << qs.size() << " region samples";
  } else {
    std::vector<std::vector<double>> all;
    const int off = n * (n - 1) / 2;
    for (int k = 0; k < off; ++k) all.push_back(UniformGrid(cfg.h_min, cfg.h_max, Refined(cfg.coupling_samples, refine)));
    for (const auto& a : axes) all.push_back(a);
    for (int i = 0; i < n; ++i)  // g*_i in joint i's box (one point for a fixed estimate)
      all.push_back(g_lower(i) == g_upper(i) ? std::vector<double>{g_lower(i)}
                                             : UniformGrid(g_lower(i), g_upper(i), Refined(cfg.d_samples, refine)));
    ForEachProduct(all, [&](const Eigen::VectorXd& v) {
      UncertaintyPoint p;
      p.H = Eigen::MatrixXd::Zero(n, n);
      int idx = 0;
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j, ++idx) p.H(i, j) = p.H(j, i) = v(idx);
      for (int i = 0; i < n; ++i) p.H(i, i) = v(off + i);
      p.d = v.segment(off + n, n);
      p.g_star = v.segment(off + 2 * n, n);
      p.coords = v;
      set.points.push_back(std::move(p));
    });
    if (check) {
      check->g_min = Eigen::MatrixXd::Constant(n, n, cfg.h_min);
      check->g_max = Eigen::MatrixXd::Constant(n, n, cfg.h_max);
      check->g_diag_min = g_lower;
      check->g_diag_max = g_upper;
    }
    desc << "coupling bounds [" << cfg.h_min << ", " << cfg.h_max << "]";
  }
  desc << ", eps0 = " << VecText(cfg.eps0) << ", " << InverseGainText(g_lower, g_upper) << "; " << set.points.size()
       << " points";
  if (refine > 1) desc << " (refined x" << refine << ")";
  set.description = desc.str();
  if (set.points.size() > 20'000'000) throw InputError("uncertainty set: more than 2e7 points");
  return set;
}

LambdaSet RandomConfiguredSet(const UncertaintySetConfig& cfg, int n, const robot::Manipulator* model, double g_m,
                              double g_M, int count, unsigned seed) {
  return RandomConfiguredSet(cfg, n, model, Eigen::VectorXd::Constant(n, g_m), Eigen::VectorXd::Constant(n, g_M), count,
                             seed);
}

LambdaSet RandomConfiguredSet(const UncertaintySetConfig& cfg, int n, const robot::Manipulator* model,
                              const Eigen::VectorXd& g_lower, const Eigen::VectorXd& g_upper, int count,
                              unsigned seed) {
  CheckBounds(n, g_lower, g_upper);
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  LambdaSet set;
  set.n = n;
  set.mode = UncertaintyMode::kRandom;
  NameCoordinates(&set, cfg, n);
  const int off = n * (n - 1) / 2;
  for (int k = 0; k < count; ++k) {
    UncertaintyPoint p;
    Eigen::VectorXd eps(n), d(n);
    for (int i = 0; i < n; ++i) eps(i) = -cfg.eps0(i) + 2.0 * cfg.eps0(i) * U(gen);
    for (int i = 0; i < n; ++i) d(i) = 1.0 / g_upper(i) + (1.0 / g_lower(i) - 1.0 / g_upper(i)) * U(gen);
    if (cfg.coupling_source == CouplingSource::kModel) {
      Eigen::VectorXd q(n);
      for (int i = 0; i < n; ++i) q(i) = cfg.q_min(i) + (cfg.q_max(i) - cfg.q_min(i)) * U(gen);
      const Eigen::MatrixXd G = InverseInertia(*model, q);
      p.H = G;
      p.H.diagonal() = eps;
      p.g_star = G.diagonal() - eps;
      p.coords.resize(3 * n);
      p.coords << q, eps, d;
    } else {
      p.H = Eigen::MatrixXd::Zero(n, n);
      Eigen::VectorXd c(off + 3 * n);
      int idx = 0;
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j, ++idx) c(idx) = p.H(i, j) = p.H(j, i) = cfg.h_min + (cfg.h_max - cfg.h_min) * U(gen);
      p.H.diagonal() = eps;
      p.g_star.resize(n);
      for (int i = 0; i < n; ++i) p.g_star(i) = g_lower(i) + (g_upper(i) - g_lower(i)) * U(gen);
      c.segment(off, n) = eps;
      c.segment(off + n, n) = d;
      c.segment(off + 2 * n, n) = p.g_star;
      p.coords = c;
    }
    p.d = d;
    set.points.push_back(std::move(p));
  }
  set.description = std::to_string(count) + " random samples (seed " + std::to_string(seed) + ")";
  return set;
}

LambdaSet RefineSpecGrid(const GridSpec& spec) {
  GridSpec g = spec;
  if (g.kind == GridSpec::Kind::kPaper) {
    g = ParseGridSpec("paper:" + std::to_string(Refined(spec.nd, 2)) + "," + std::to_string(Refined(spec.ne, 2)) + "," +
                      std::to_string(Refined(spec.ndd, 2)));
  } else {
    g = ParseGridSpec("halton:" + std::to_string(spec.joints) + "," + std::to_string(4 * spec.count));
  }
  return MakeSpecGrid(g);
}

LambdaSet RandomSpecSamples(const GridSpec& spec, int count, unsigned seed) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  if (spec.kind == GridSpec::Kind::kHalton) {
    // Uniform samples of the Halton grid's box (SPEC's ranges plus g*).
    LambdaSet base = MakeSpecGrid(ParseGridSpec("halton:" + std::to_string(spec.joints) + ",1"));
    const int n = spec.joints;
    const double h0 = n > 1 ? 1.0 / (n - 1) : 0.0;
    LambdaSet set;
    set.n = n;
    set.mode = UncertaintyMode::kRandom;
    set.coordinate_names = base.coordinate_names;
    for (int k = 0; k < count; ++k) {
      UncertaintyPoint p;
      p.H = Eigen::MatrixXd::Zero(n, n);
      p.d.resize(n);
      p.g_star.resize(n);
      std::vector<double> c;
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
          c.push_back(p.H(i, j) = p.H(j, i) = -h0 + 2 * h0 * U(gen));
        }
      for (int i = 0; i < n; ++i) c.push_back(p.H(i, i) = -0.1 + 0.2 * U(gen));
      for (int i = 0; i < n; ++i) c.push_back(p.d(i) = 0.4 + 1.6 * U(gen));
      for (int i = 0; i < n; ++i) c.push_back(p.g_star(i) = 0.5 + 2.0 * U(gen));
      p.coords = Eigen::Map<Eigen::VectorXd>(c.data(), static_cast<Eigen::Index>(c.size()));
      set.points.push_back(std::move(p));
    }
    set.description = std::to_string(count) + " random samples of the halton box (seed " + std::to_string(seed) + ")";
    return set;
  }
  LambdaSet set;
  set.n = 2;
  set.mode = UncertaintyMode::kRandom;
  set.coordinate_names = {"delta", "eps1", "eps2", "d1", "d2"};
  for (int k = 0; k < count; ++k) {
    const double delta = std::numbers::pi * U(gen);
    const double e1 = -0.1 + 0.2 * U(gen), e2 = -0.1 + 0.2 * U(gen);
    const double d1 = 0.4 + 1.6 * U(gen), d2 = 0.4 + 1.6 * U(gen);
    const double M12 = std::cos(delta), det = 2.0 - M12 * M12;
    UncertaintyPoint p;
    p.H.resize(2, 2);
    p.H << e1, -M12 / det, -M12 / det, e2;
    p.d = Eigen::Vector2d(d1, d2);
    p.g_star = Eigen::Vector2d(1.0 / det - e1, 2.0 / det - e2);
    p.coords.resize(5);
    p.coords << delta, e1, e2, d1, d2;
    set.points.push_back(std::move(p));
  }
  set.description = std::to_string(count) + " random samples of the paper grid's ranges (seed " + std::to_string(seed) + ")";
  return set;
}

LambdaSet BoundingBoxVertices(const LambdaSet& set, Condition c) {
  if (set.points.empty()) throw InputError("vertex mode: the set has no points");
  const int n = set.n;
  bool symmetric = true;
  for (const auto& p : set.points) symmetric = symmetric && p.H.isApprox(p.H.transpose(), 0.0);
  struct Coord {
    std::string name;
    int kind;  // 0: H(i,j) (and H(j,i) when symmetric), 1: d_i, 2: g*_i
    int i, j;
    double lo, hi;
  };
  std::vector<Coord> coords;
  for (int i = 0; i < n; ++i)
    for (int j = symmetric ? i : 0; j < n; ++j)
      coords.push_back({Label("H", i + 1, j + 1), 0, i, j, 0, 0});
  for (int i = 0; i < n; ++i) coords.push_back({Label("d", i + 1), 1, i, i, 0, 0});
  if (c == Condition::kObd)
    for (int i = 0; i < n; ++i) coords.push_back({Label("gstar", i + 1), 2, i, i, 0, 0});
  auto value = [](const UncertaintyPoint& p, const Coord& k) {
    return k.kind == 0 ? p.H(k.i, k.j) : (k.kind == 1 ? p.d(k.i) : p.g_star(k.i));
  };
  for (auto& k : coords) {
    k.lo = k.hi = value(set.points[0], k);
    for (const auto& p : set.points) {
      k.lo = std::min(k.lo, value(p, k));
      k.hi = std::max(k.hi, value(p, k));
    }
  }
  // Degenerate coordinates (lo == hi) give one value, not two identical vertices.
  std::vector<std::vector<double>> axes;
  LambdaSet out;
  out.n = n;
  out.mode = UncertaintyMode::kVertex;
  for (const auto& k : coords) {
    axes.push_back(k.lo == k.hi ? std::vector<double>{k.lo} : std::vector<double>{k.lo, k.hi});
    out.coordinate_names.push_back(k.name);
  }
  double count = 1;
  for (const auto& a : axes) count *= static_cast<double>(a.size());
  if (count > static_cast<double>(1 << 20))
    throw InputError("vertex mode: the box has " + std::to_string(static_cast<long long>(count)) +
                     " vertices (more than 2^20); use mode grid");
  ForEachProduct(axes, [&](const Eigen::VectorXd& v) {
    UncertaintyPoint p;
    p.H = Eigen::MatrixXd::Zero(n, n);
    p.d = Eigen::VectorXd::Zero(n);
    p.g_star = Eigen::VectorXd::Zero(n);
    for (size_t a = 0; a < coords.size(); ++a) {
      const Coord& k = coords[a];
      const double x = v(static_cast<Eigen::Index>(a));
      if (k.kind == 0) {
        p.H(k.i, k.j) = x;
        if (symmetric) p.H(k.j, k.i) = x;
      } else if (k.kind == 1) {
        p.d(k.i) = x;
      } else {
        p.g_star(k.i) = x;
      }
    }
    if (c != Condition::kObd) p.g_star = set.points[0].g_star;  // unused by sf / ob57
    p.coords = v;
    out.points.push_back(std::move(p));
  });
  std::ostringstream d;
  d << "vertices of the box bounding " << coords.size() << " entries of (" << set.description << "): "
    << out.points.size() << " vertices";
  out.description = d.str();
  return out;
}

}  // namespace fzlmi::design
