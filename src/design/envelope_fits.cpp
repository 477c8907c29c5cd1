#include "fzlmi/design/envelope_fits.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <exception>
#include <thread>
#include <cmath>
#include <sstream>

#include "abs_max_search.hpp"
#include "core/ball.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/design/envelope_certificate.hpp"
#include "fzlmi/design/uncertainty_set.hpp"
#include "core/number_text.hpp"
#include "minimax_fit.hpp"
#include "robot/two_link_terms.hpp"

namespace fzlmi::design {

using fzlmi::internal::Ball;

namespace {

constexpr int kJoints = 2;
// The parameters a term depends on: m1, m2 + payload, l1, l2, then tau_c's coefficients
// (F of (2) holds tau_c: F = -M^-1 (c + g + tau_c); d = -M^-1 tau_d is not approximated).
constexpr int kMassLength = 4;
constexpr int kParams = 10;
const char* const kParamNames[kParams] = {"m1",         "m2+payload", "l1",           "l2",           "viscous[0]",
                                          "viscous[1]", "amplitude[0]", "amplitude[1]", "frequency[0]", "frequency[1]"};

bool IsF(const std::string& term) { return term == "f"; }

bool HasTauC(const OperatingEnvelope& env) { return robot::HasTauC(env.parameters.uncertainty); }

// The parameter box of a term, ends rounded outward. g depends on the masses and lengths
// only, f on tau_c's coefficients too when tau_c acts: the others are held at their centres
// (a point dimension, never split; the term does not depend on it).
void ParameterBox(const OperatingEnvelope& env, bool f, double lo[kParams], double hi[kParams]) {
  const auto& p = env.parameters;
  lo[0] = p.m1.lo, hi[0] = p.m1.hi;
  lo[1] = (Ball(p.m2.lo) + Ball(p.payload.lo)).Lower();
  hi[1] = (Ball(p.m2.hi) + Ball(p.payload.hi)).Upper();
  lo[2] = p.l1.lo, hi[2] = p.l1.hi;
  lo[3] = p.l2.lo, hi[3] = p.l2.hi;
  const robot::Interval* tau_c[6] = {&p.viscous[0],   &p.viscous[1],   &p.amplitude[0],
                                     &p.amplitude[1], &p.frequency[0], &p.frequency[1]};
  const bool acts = f && HasTauC(env);
  for (int d = 0; d < 6; ++d) {
    lo[kMassLength + d] = acts ? tau_c[d]->lo : tau_c[d]->Mid();
    hi[kMassLength + d] = acts ? tau_c[d]->hi : tau_c[d]->Mid();
  }
}

// The state box of a term: f over (q, qd), g over q (FuzzyRuleBases' variable order).
void StateBox(const OperatingEnvelope& env, bool f, std::vector<double>* lo, std::vector<double>* hi) {
  for (int i = 0; i < env.n; ++i) lo->push_back(env.q_min(i)), hi->push_back(env.q_max(i));
  if (f)
    for (int i = 0; i < env.n; ++i) lo->push_back(-env.qd_max(i)), hi->push_back(env.qd_max(i));
}

template <class S>
robot::internal::TwoLinkParams<S> Params(const OperatingEnvelope& env, bool f, const S p[kParams]) {
  robot::internal::TwoLinkParams<S> t;
  t.variant = env.parameters.variant;
  t.uncertainty = f && HasTauC(env) ? robot::UncertaintySelection::kTauC : robot::UncertaintySelection::kNone;
  t.gravity = env.parameters.gravity;
  t.m1 = p[0];
  t.m2 = p[1];
  t.payload = S(0.0);
  t.l1 = p[2];
  t.l2 = p[3];
  for (int i = 0; i < 2; ++i) {
    t.viscous[i] = p[kMassLength + i];
    t.amplitude[i] = p[kMassLength + 2 + i];
    t.frequency[i] = p[kMassLength + 4 + i];
  }
  return t;
}

// The model's term at a state (q, qd) and parameters, as S.
template <class S>
S ModelTerm(const OperatingEnvelope& env, bool f, int joint, const S* state, const S p[kParams]) {
  robot::internal::TwoLinkParams<S> t = Params(env, f, p);
  robot::internal::TwoLinkTerms<S> terms;
  if (f) {
    t.drift_only = true;  // with tau_d off, F + d of the terms is F
    robot::internal::EvaluateTerms(t, state, state + kJoints, &terms);
    return terms.drift[joint];
  }
  robot::internal::EvaluateInertia(t, state, &terms);
  return terms.G[joint][joint];
}

// Memberships of one variable over a ball, normalised as FuzzyRuleBases has them:
// n_k = 1 / sum_l exp(E_lk) with E_lk = a_k (z - c_k)^2 - a_l (z - c_l)^2, a = 1 / (2 s^2)
// (one occurrence of z when a_k = a_l: a (c_l - c_k)(2 z - c_k - c_l)); printed: exp(-a_k (z - c_k)^2).
std::vector<Ball> Memberships(const fuzzy::GaussianPartition& part, bool normalized, const Ball& z) {
  const int m = part.size();
  std::vector<Ball> a(static_cast<size_t>(m));
  for (int k = 0; k < m; ++k) a[k] = Ball(1.0) / (Ball(2.0) * Sqr(Ball(part.widths()(k))));
  std::vector<Ball> out(static_cast<size_t>(m));
  for (int k = 0; k < m; ++k) {
    const double ck = part.centers()(k);
    if (!normalized) {
      out[k] = Exp(-(a[k] * Sqr(z - ck)));
      continue;
    }
    Ball sum(1.0);
    for (int l = 0; l < m; ++l) {
      if (l == k) continue;
      const double cl = part.centers()(l);
      Ball e = part.widths()(k) == part.widths()(l) ? a[k] * ((cl - ck) * (Ball(2.0) * z - (Ball(ck) + Ball(cl))))
                                                    : a[k] * Sqr(z - ck) - a[l] * Sqr(z - cl);
      sum += Exp(e);
    }
    out[k] = Ball(1.0) / sum;
  }
  return out;
}

// theta^T b(z) of one system, the basis in rule order (the last input fastest).
Ball Approximation(const fuzzy::FuzzyRuleBases& bases, bool f, int joint, const Eigen::VectorXd& theta,
                   const std::vector<Ball>& z) {
  const auto& o = bases.options();
  const auto& inputs = f ? o.f_inputs[static_cast<size_t>(joint)] : o.g_inputs[static_cast<size_t>(joint)];
  std::vector<Ball> basis(1, Ball(1.0));
  for (int v : inputs) {
    const std::vector<Ball> mu = Memberships(o.partitions[static_cast<size_t>(v)], o.normalized, z[static_cast<size_t>(v)]);
    std::vector<Ball> next;
    next.reserve(basis.size() * mu.size());
    for (const Ball& b : basis)
      for (const Ball& m : mu) next.push_back(b * m);
    basis = std::move(next);
  }
  if (static_cast<Eigen::Index>(basis.size()) != theta.size())
    throw InputError("envelope fits: theta has " + std::to_string(theta.size()) + " entries, the basis " +
                     std::to_string(basis.size()));
  Ball s(0.0);
  for (size_t j = 0; j < basis.size(); ++j) s += theta(static_cast<Eigen::Index>(j)) * basis[j];
  return s;
}

// The error y_i - theta_i^T b_i over a box x = (state dims, then kParams parameters).
Ball FitError(const OperatingEnvelope& env, const fuzzy::FuzzyRuleBases& bases, bool f, int joint,
              const Eigen::VectorXd& theta, const std::vector<Ball>& x) {
  const size_t states = f ? 2 * kJoints : kJoints;
  // The basis reads z = (q, qd); g's variables are positions only (the velocities unused).
  std::vector<Ball> z(2 * kJoints);
  for (size_t v = 0; v < states; ++v) z[v] = x[v];
  const Ball* p = x.data() + states;
  const Ball y = ModelTerm<Ball>(env, f, joint, z.data(), p);
  return y - Approximation(bases, f, joint, theta, z);
}

// Parameter points of the fit: the box's centre and, for every dimension that is not a
// point, its two ends with the others at the centre (2 k + 1 points for k wide dimensions; the
// fit is a minimax on samples, the enclosure afterwards covers the whole box).
std::vector<std::array<double, kParams>> ParameterPoints(const OperatingEnvelope& env, bool f) {
  double lo[kParams], hi[kParams];
  ParameterBox(env, f, lo, hi);
  std::array<double, kParams> c{};
  for (int d = 0; d < kParams; ++d) c[d] = lo[d] == hi[d] ? lo[d] : 0.5 * (lo[d] + hi[d]);
  std::vector<std::array<double, kParams>> pts{c};
  for (int d = 0; d < kParams; ++d) {
    if (!(hi[d] > lo[d])) continue;
    for (double v : {lo[d], hi[d]}) {
      auto a = c;
      a[d] = v;
      pts.push_back(a);
    }
  }
  return pts;
}

// Samples of one term: every state of the grid at every parameter point; `points` gets each
// sample's point (the state, then the parameters), in the samples' order.
std::vector<internal::FitSamples> Samples(const OperatingEnvelope& env, const fuzzy::FuzzyRuleBases& bases, bool f,
                                          int count, std::vector<std::vector<double>>* points) {
  std::vector<double> lo, hi;
  StateBox(env, f, &lo, &hi);
  const Eigen::VectorXd slo = Eigen::Map<const Eigen::VectorXd>(lo.data(), static_cast<Eigen::Index>(lo.size()));
  const Eigen::VectorXd shi = Eigen::Map<const Eigen::VectorXd>(hi.data(), static_cast<Eigen::Index>(hi.size()));
  const std::vector<Eigen::VectorXd> states = RegionGrid(slo, shi, count);
  const auto params = ParameterPoints(env, f);
  const size_t total = states.size() * params.size();
  std::vector<internal::FitSamples> out(kJoints);
  const auto& off = f ? bases.f_offsets() : bases.g_offsets();
  for (int i = 0; i < kJoints; ++i) {
    out[i].y.resize(static_cast<Eigen::Index>(total));
    out[i].basis.resize(static_cast<Eigen::Index>(total), off[i + 1] - off[i]);
  }
  auto values = bases.MakeValues();
  Eigen::Index row = 0;
  for (const auto& s : states) {
    double z[2 * kJoints] = {0, 0, 0, 0};
    for (Eigen::Index v = 0; v < s.size(); ++v) z[v] = s(v);
    bases.Evaluate(z, &values);
    for (const auto& p : params) {
      std::vector<double> pt(s.data(), s.data() + s.size());
      pt.insert(pt.end(), p.begin(), p.end());
      points->push_back(std::move(pt));
      for (int i = 0; i < kJoints; ++i) {
        out[i].y(row) = ModelTerm<double>(env, f, i, z, p.data());
        const Eigen::VectorXd& b = f ? values.phi : values.psi;
        out[i].basis.row(row) = b.segment(off[i], off[i + 1] - off[i]).transpose();
      }
      ++row;
    }
  }
  return out;
}

FitErrorBound Enclose(const OperatingEnvelope& env, const fuzzy::FuzzyRuleBases& bases, bool f, int joint,
                      const Eigen::VectorXd& theta, const EnvelopeFitOptions& o,
                      const std::vector<std::vector<double>>& seeds) {
  std::vector<double> lo, hi;
  StateBox(env, f, &lo, &hi);
  std::vector<std::string> names;
  // (not "q" + to_string: GCC 12 warns falsely on that concatenation, -Wrestrict)
  for (int i = 0; i < env.n; ++i) names.push_back(std::string("q").append(std::to_string(i + 1)));
  if (f)
    for (int i = 0; i < env.n; ++i) names.push_back(std::string("qd").append(std::to_string(i + 1)));
  double plo[kParams], phi[kParams];
  ParameterBox(env, f, plo, phi);
  for (int d = 0; d < kParams; ++d) lo.push_back(plo[d]), hi.push_back(phi[d]), names.push_back(kParamNames[d]);
  const internal::AbsMaxResult r = internal::SupAbs(
      lo, hi, [&](const std::vector<Ball>& x) { return FitError(env, bases, f, joint, theta, x); }, o.relative_gap,
      o.max_boxes, names, seeds);
  FitErrorBound b;
  b.lower = r.lower;
  b.upper = r.upper;
  b.witness = Eigen::Map<const Eigen::VectorXd>(r.witness.data(), static_cast<Eigen::Index>(r.witness.size()));
  b.boxes = r.boxes;
  b.converged = r.converged;
  return b;
}

std::string Worst(const std::vector<lmi::SolverStatus>& s) {
  lmi::SolverStatus w = lmi::SolverStatus::kOptimal;
  for (auto x : s)
    if (x != lmi::SolverStatus::kOptimal) w = x;
  return lmi::ToString(w);
}

std::string Num(double v) { return fzlmi::internal::NumberText(v, 4); }

// One term's theta to measure: its samples (with their points) and theta per joint.
struct TermTheta {
  bool f = true;
  const std::vector<internal::FitSamples>* samples = nullptr;
  const std::vector<std::vector<double>>* points = nullptr;
  const std::vector<Eigen::VectorXd>* theta = nullptr;
};

// The errors of theta, for each term given: the largest on the samples, and the enclosure
// over the box seeded with the worst sample. FitOverEnvelope and ErrorsOfTheta both measure
// this way, so a certificate's claimed theta is measured exactly as certify measured it. The
// enclosures are independent: on up to `threads` threads, each into its own slot (the same
// numbers whatever the thread count; the first failure by index is rethrown).
std::vector<ThetaErrors> MeasureThetas(const OperatingEnvelope& env, const fuzzy::FuzzyRuleBases& bases,
                                       const EnvelopeFitOptions& o, const std::vector<TermTheta>& terms) {
  struct Job {
    size_t term;
    int joint;
    std::vector<std::vector<double>> seeds;
  };
  std::vector<ThetaErrors> out(terms.size());
  std::vector<Job> jobs;
  for (size_t t = 0; t < terms.size(); ++t) {
    out[t].eps_samples.resize(kJoints);
    for (int i = 0; i < kJoints; ++i) {
      int worst = 0;
      out[t].eps_samples(i) = internal::MaxSampleError((*terms[t].samples)[static_cast<size_t>(i)],
                                                       (*terms[t].theta)[static_cast<size_t>(i)], &worst);
      jobs.push_back({t, i, {(*terms[t].points)[static_cast<size_t>(worst)]}});
    }
    out[t].eps.resize(kJoints);
  }
  std::vector<std::exception_ptr> errors(jobs.size());
  const int threads = std::max(1, std::min<int>(static_cast<int>(jobs.size()),
                                                o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))));
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t k; (k = next.fetch_add(1)) < jobs.size();) {
      try {
        const Job& j = jobs[k];
        const TermTheta& tt = terms[j.term];
        out[j.term].eps[static_cast<size_t>(j.joint)] =
            Enclose(env, bases, tt.f, j.joint, (*tt.theta)[static_cast<size_t>(j.joint)], o, j.seeds);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
  };
  {
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  return out;
}

void ValidateInputs(const OperatingEnvelope& env, const fuzzy::FuzzyRuleBases& bases, const EnvelopeFitOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError("certify.fits: " + why);
  if (!env.IsValid(&why)) throw InputError(why);
  if (env.n != kJoints || bases.joints() != kJoints)
    throw InputError("envelope fits: the two-link arm needs rule bases for 2 joints (got " +
                     std::to_string(bases.joints()) + ")");
}

// One joint's minimax error without a projection set (theta bounded by 100 max |y|, so that
// the LP has an optimum), measured from the theta found; its status and iterations recorded.
double FreeMinimaxError(const internal::FitSamples& samples, const EnvelopeFitOptions& o,
                        std::vector<lmi::SolverStatus>* statuses, int* iterations) {
  internal::FitSetSpec free;
  free.set = internal::FitSet::kFree;
  free.free_bound = 100.0 * std::max(1.0, samples.y.cwiseAbs().maxCoeff());
  const auto u = internal::SolveMinimaxFit({samples}, free, o.solver);
  statuses->push_back(u.status);
  *iterations += u.iterations;
  return internal::MaxSampleError(samples, u.theta[0]);
}

}  // namespace

bool EnvelopeFitOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (samples < 2 || samples > 12) return fail("samples must be in [2, 12]");
  if (!(relative_gap > 0.0 && relative_gap < 1.0)) return fail("relative_gap must be in (0, 1)");
  if (max_boxes < 3 || max_boxes > 10000000) return fail("max_boxes must be in [3, 10^7]");
  if (!(tolerance >= 0.0 && tolerance < 1.0)) return fail("tolerance must be in [0, 1)");
  if (threads < 0 || threads > 256) return fail("threads must be in [0, 256]");
  std::string e;
  if (!solver.IsValid(&e)) return fail("solver: " + e);
  return true;
}

EnvelopeFits FitOverEnvelope(const OperatingEnvelope& env, const fuzzy::FuzzyRuleBases& bases,
                             const ControllerBounds& controller, const EnvelopeFitOptions& o) {
  ValidateInputs(env, bases, o);
  if (!(controller.f_M > 0.0) || controller.g_m.size() != kJoints || controller.g_M.size() != kJoints)
    throw InputError("envelope fits: the controller needs f_M > 0 and per-joint g_m, g_M");
  EnvelopeFits fits;
  std::vector<std::vector<double>> f_points, g_points;
  std::vector<internal::FitSamples> f_samples, g_samples;
  // f: one SOCP (|Theta_f|_F couples the joints), minimising the larger joint error.
  {
    TermFit& t = fits.f;
    t.term = "f";
    t.projection_set = "|Theta_f|_F <= f_M = " + Num(controller.f_M) + " (projection (11))";
    f_samples = Samples(env, bases, true, o.samples, &f_points);
    const auto& samples = f_samples;
    t.samples = static_cast<int>(samples[0].y.size());
    std::vector<lmi::SolverStatus> st;
    // Each joint's own minimax error first (the joints are separate without the ball).
    t.eps_unconstrained.resize(kJoints);
    for (int i = 0; i < kJoints; ++i) {
      t.eps_unconstrained(i) = FreeMinimaxError(samples[i], o, &st, &t.iterations);
    }
    // Inside the ball, the joints' errors relative to their own minimax, the larger minimised:
    // a ratio <= 1 + tolerance means the ball holds a Theta_f that reaches every joint's.
    const double floor = 1e-9 * std::max(1.0, t.eps_unconstrained.maxCoeff());
    const Eigen::VectorXd weight = t.eps_unconstrained.cwiseMax(floor);
    internal::FitSetSpec ball;
    ball.set = internal::FitSet::kBall;
    ball.radius = controller.f_M;
    const auto c = internal::SolveMinimaxFit(samples, ball, o.solver, weight);
    st.push_back(c.status);
    t.iterations += c.iterations;
    t.theta = c.theta;
    t.eps_samples.resize(kJoints);
    for (int i = 0; i < kJoints; ++i) t.eps_samples(i) = internal::MaxSampleError(samples[i], c.theta[i]);
    const Eigen::VectorXd cap = weight * (1.0 + o.tolerance);
    t.contains_minimax = (t.eps_samples.array() <= cap.array()).all();
    t.radius_needed = controller.f_M;
    if (!t.contains_minimax) {
      const auto need = internal::SolveSmallestSet(samples, cap, ball, o.solver);
      st.push_back(need.status);
      t.iterations += need.iterations;
      t.radius_needed = need.radius;
    }
    t.solver_status = Worst(st);
  }
  // g: one LP per joint (the element-wise boxes are separate).
  {
    TermFit& t = fits.g;
    t.term = "g";
    t.projection_set = "theta_g,i in [g_m,i, g_M,i] element-wise (projection (12), (14); paper-notes 8)";
    g_samples = Samples(env, bases, false, o.samples, &g_points);
    const auto& samples = g_samples;
    t.samples = static_cast<int>(samples[0].y.size());
    std::vector<lmi::SolverStatus> st;
    t.eps_samples.resize(kJoints);
    t.eps_unconstrained.resize(kJoints);
    t.lower_needed.resize(kJoints);
    t.upper_needed.resize(kJoints);
    t.contains_minimax = true;
    for (int i = 0; i < kJoints; ++i) {
      internal::FitSetSpec box;
      box.set = internal::FitSet::kBox;
      box.lo = Eigen::VectorXd::Constant(1, controller.g_m(i));
      box.hi = Eigen::VectorXd::Constant(1, controller.g_M(i));
      Eigen::VectorXd theta;
      if (controller.g_m(i) == controller.g_M(i)) {
        theta = Eigen::VectorXd::Constant(samples[i].basis.cols(), controller.g_m(i));  // the one point of the set
      } else {
        const auto c = internal::SolveMinimaxFit({samples[i]}, box, o.solver);
        st.push_back(c.status);
        t.iterations += c.iterations;
        theta = c.theta[0];
      }
      t.theta.push_back(theta);
      t.eps_samples(i) = internal::MaxSampleError(samples[i], theta);
      t.eps_unconstrained(i) = FreeMinimaxError(samples[i], o, &st, &t.iterations);
      const Eigen::VectorXd cap = Eigen::VectorXd::Constant(1, t.eps_unconstrained(i) * (1.0 + o.tolerance) + 1e-9);
      if (t.eps_samples(i) <= cap(0)) {
        t.lower_needed(i) = controller.g_m(i);
        t.upper_needed(i) = controller.g_M(i);
        continue;
      }
      const auto need = internal::SolveSmallestSet({samples[i]}, cap, box, o.solver);
      st.push_back(need.status);
      t.iterations += need.iterations;
      t.lower_needed(i) = need.lo(0);
      t.upper_needed(i) = need.hi(0);
      t.contains_minimax = false;
    }
    t.solver_status = Worst(st);
  }
  const auto measured = MeasureThetas(env, bases, o,
                                      {{true, &f_samples, &f_points, &fits.f.theta}, {false, &g_samples, &g_points, &fits.g.theta}});
  fits.f.eps = measured[0].eps;
  fits.g.eps = measured[1].eps;
  std::ostringstream m;
  m << "minimax fits on a grid of " << o.samples << " points per state variable times the parameter box's centre "
    << "and the ends of each of its axes (f: " << fits.f.samples << ", g: " << fits.g.samples << " samples per joint; LP/SOCP by the LMI core), "
    << "theta in the projection set; the error of the fitted theta enclosed over the whole envelope box (states and "
    << "parameters) by branch and bound in Arb ball arithmetic (relative gap " << o.relative_gap << ", at most "
    << o.max_boxes << " boxes per joint)";
  fits.method = m.str();
  return fits;
}

ThetaErrors ErrorsOfTheta(const OperatingEnvelope& env, const fuzzy::FuzzyRuleBases& bases, const std::string& term,
                          const std::vector<Eigen::VectorXd>& theta, const EnvelopeFitOptions& o) {
  ValidateInputs(env, bases, o);
  if (term != "f" && term != "g") throw InputError("envelope fits: the term is f or g, not '" + term + "'");
  const bool f = IsF(term);
  if (theta.size() != static_cast<size_t>(kJoints)) throw InputError(term + ": theta needs one vector per joint");
  for (int i = 0; i < kJoints; ++i) {
    const int rules = f ? bases.f_rules(i) : bases.g_rules(i);
    if (theta[static_cast<size_t>(i)].size() != rules || !theta[static_cast<size_t>(i)].allFinite())
      throw InputError(term + ": theta of joint " + std::to_string(i + 1) + " needs " + std::to_string(rules) +
                       " finite entries (the config's rule base)");
  }
  std::vector<std::vector<double>> points;
  const auto samples = Samples(env, bases, f, o.samples, &points);
  return MeasureThetas(env, bases, o, {{f, &samples, &points, &theta}})[0];
}

bool InProjectionSet(const std::string& term, const std::vector<Eigen::VectorXd>& theta,
                     const ControllerBounds& controller, std::string* why) {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (theta.size() != static_cast<size_t>(kJoints)) return fail("one vector per joint is needed");
  if (term == "f") {
    double sq = 0.0;
    for (const auto& t : theta) sq += t.squaredNorm();
    if (!(std::sqrt(sq) <= controller.f_M)) return fail("|Theta_f|_F = " + Num(std::sqrt(sq)) + " > f_M = " + Num(controller.f_M));
    return true;
  }
  if (controller.g_m.size() != kJoints || controller.g_M.size() != kJoints) return fail("per-joint g_m, g_M are needed");
  for (int i = 0; i < kJoints; ++i) {
    const auto& t = theta[static_cast<size_t>(i)];
    if (t.size() == 0 || !(t.minCoeff() >= controller.g_m(i) && t.maxCoeff() <= controller.g_M(i)))
      return fail("theta_g," + std::to_string(i + 1) + " leaves [g_m,i, g_M,i] = [" + Num(controller.g_m(i)) + ", " +
                  Num(controller.g_M(i)) + "]");
  }
  return true;
}

std::vector<std::string> FitFindings(const EnvelopeFits& fits, const ControllerBounds& controller) {
  std::vector<std::string> out;
  auto vec = [](const Eigen::VectorXd& v) {
    std::string s = "(";
    for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Num(v(i));
    return s + ")";
  };
  const TermFit& f = fits.f;
  if (!f.contains_minimax && f.eps.size() == kJoints) {
    out.push_back("f_M = " + Num(controller.f_M) + " cannot contain a minimax Theta_f* of F over the envelope: inside " +
                  "it the fit's errors are " + vec(f.eps_samples) + " on the samples (enclosed sup " +
                  vec(Eigen::Vector2d(f.eps[0].upper, f.eps[1].upper)) + "), against " + vec(f.eps_unconstrained) +
                  " without the bound; f_M >= " + Num(f.radius_needed) + " would reach them");
  }
  const TermFit& g = fits.g;
  for (Eigen::Index i = 0; i < g.lower_needed.size(); ++i) {
    if (g.lower_needed(i) == controller.g_m(i) && g.upper_needed(i) == controller.g_M(i)) continue;
    out.push_back("[g_m," + std::to_string(i + 1) + ", g_M," + std::to_string(i + 1) + "] = [" + Num(controller.g_m(i)) +
                  ", " + Num(controller.g_M(i)) + "] cannot contain a minimax theta_g," + std::to_string(i + 1) +
                  "* over the envelope: the fit's error is " + Num(g.eps_samples(i)) + " inside it, " +
                  Num(g.eps_unconstrained(i)) + " without it; [" + Num(g.lower_needed(i)) + ", " +
                  Num(g.upper_needed(i)) + "] would reach it" +
                  (g.lower_needed(i) <= 0.0 ? " (a lower bound <= 0: no projection box with g_m,i > 0 reaches it, the "
                                              "rules far from the envelope take values no g-hat_i may have)"
                                            : ""));
  }
  return out;
}

namespace internal {

std::pair<double, double> FitErrorAt(const OperatingEnvelope& envelope, const fuzzy::FuzzyRuleBases& bases,
                                     const std::string& term, int joint, const Eigen::VectorXd& theta,
                                     const Eigen::VectorXd& point, long bits) {
  const fzlmi::internal::ScopedBallPrecision precision(bits);
  const bool f = IsF(term);
  const Eigen::Index dims = (f ? 2 * kJoints : kJoints) + kParams;
  if (point.size() != dims) throw InputError("FitErrorAt: the point needs " + std::to_string(dims) + " entries");
  std::vector<Ball> x;
  for (Eigen::Index d = 0; d < dims; ++d) x.emplace_back(point(d));
  const Ball e = FitError(envelope, bases, f, joint, theta, x);
  return {e.Lower(), e.Upper()};
}

}  // namespace internal

}  // namespace fzlmi::design
