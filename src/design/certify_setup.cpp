#include "fzlmi/design/certify_setup.hpp"

#include "fzlmi/design/margin_solvers.hpp"
#include "fzlmi/design/approximation_fit.hpp"

#include <cmath>
#include <sstream>

#include "fzlmi/control/controller_config.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/design/uncertainty_config.hpp"
#include "fzlmi/fuzzy/fuzzy_basis.hpp"
#include "fzlmi/io/controller_config.hpp"
#include "fzlmi/io/fuzzy_config.hpp"
#include "fzlmi/io/robot_config.hpp"

namespace fzlmi::design {

namespace {

std::string Join(const Eigen::VectorXd& v) {
  std::ostringstream s;
  s.precision(5);
  s << "[";
  for (int i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v(i);
  s << "]";
  return s.str();
}

}  // namespace

CertifySetup ReadCertifySetup(const io::ConfigNode& root, const CertifyOverrides& flags) {
  CertifySetup s;
  // The model and the controller with their owners' readers.
  s.model = io::ReadManipulator(root["robot"]);
  const int n = s.model->dof();
  s.n = n;
  const fuzzy::FuzzyRuleBases bases(io::ReadFuzzyRuleBases(root.Find("fuzzy"), n));
  const control::ControllerConfig ctrl = io::ReadControllerConfig(root["controller"], n);
  // The certify section: config values first (so that every key is read and checked),
  // then the flags override.
  const io::ConfigNode cs = root["certify"];
  CertifyOptions& o = s.options;
  const std::string cfg_condition = cs.Choice("condition", {"sf", "ob57", "obd"}, "obd");
  const std::string cfg_route = cs.Choice("route", {"synthesis", "lyapunov"}, "synthesis");
  const std::string cfg_solver = cs.Choice("solver", {"barrier", "csdp"}, "barrier");
  // (the config's words are checked by Choice; a flag's is named in the error)
  o.condition = ParseCondition(flags.condition.empty() ? cfg_condition : flags.condition, "--condition");
  o.route = ParseRoute(flags.route.empty() ? cfg_route : flags.route, "--route");
  o.scale = cs.Positive("scale", 1.0, false);
  if (flags.scale) {
    if (!std::isfinite(*flags.scale) || *flags.scale < 0) throw InputError("--scale: must be finite and >= 0");
    o.scale = *flags.scale;
  }
  s.solver = flags.solver.empty() ? ParseMarginSolverKind(cfg_solver, "certify.solver")
                                  : ParseMarginSolverKind(flags.solver, "--solver");
  const long long max_it = cs.Integer("max_iterations", s.barrier.max_iterations);
  if (max_it < 1 || max_it > 10000) cs["max_iterations"].Fail("must be in [1, 10000]");
  s.barrier.max_iterations = static_cast<int>(max_it);
  BoundInputs& bi = s.bounds;
  bi.q0 = cs.Positive("q0", false);
  bi.omega0 = cs.Positive("omega0", false);
  if (const auto sm = cs.Find("scale_margin")) {
    o.scale_margin.method = sm->Choice("method", {"generalized_eigenvalue", "bisection"}, "generalized_eigenvalue") ==
                                    "bisection"
                                ? ScaleMethod::kBisection
                                : ScaleMethod::kGeneralizedEigenvalue;
    o.scale_margin.tolerance = sm->Positive("tolerance", 1e-4);
    o.scale_margin.s_max = sm->Positive("s_max", 1e3);
  }
  o.Q = ctrl.Q;
  o.Q0 = ctrl.Q0;
  bi.g_m = ctrl.g_m;
  bi.g_M = ctrl.g_M;
  bi.g_m_joint = ctrl.GLowerJoints();
  bi.g_M_joint = ctrl.GUpperJoints();
  for (int i = 0; i < n; ++i) bi.theta_g_joint_elements.push_back(bases.g_rules(i));
  bi.f_M = ctrl.f_M;
  bi.gamma1 = ctrl.gamma1;
  bi.gamma2 = ctrl.gamma2;
  bi.theta_g_elements = bases.total_g_rules();
  bi.elementwise = ctrl.theta_g_bound == control::ThetaGBound::kElementwise;
  s.gains.pd = ctrl.K;
  s.gains.observer = ctrl.L;

  // The uncertainty set: a SPEC grid (--grid) or the config's section.
  std::optional<UncertaintyMode> mode;
  if (!flags.mode.empty()) mode = ParseUncertaintyMode(flags.mode, "--mode");
  if (!flags.grid.empty()) {
    root.Skip("uncertainty_set");
    GridSpec g;
    try {
      g = ParseGridSpec(flags.grid);
    } catch (const InputError& e) {
      throw InputError(std::string("--grid: ") + e.what());  // name the flag the text came from
    }
    s.set = MakeSpecGrid(g);
    if (s.set.n != n)
      throw InputError("--grid " + flags.grid + " has " + std::to_string(s.set.n) + " joints, the robot " +
                       std::to_string(n));
    s.rechecks.push_back(RefineSpecGrid(g));
    s.rechecks.push_back(RandomSpecSamples(g, 1000, 1));
    s.notes.push_back("the set is SPEC's grid " + g.text + " (../shared/bench/SPEC.md), not the config's uncertainty_set");
    s.approximation.source = ApproximationSource::kSpecGrid;
    s.approximation.eps0 = Eigen::VectorXd::Constant(n, 0.1);
    if (!mode) mode = UncertaintyMode::kGrid;
  } else {
    UncertaintySetConfig uc = ReadUncertaintySetConfig(root["uncertainty_set"], n);
    if (uc.eps_source == ApproximationSource::kFitted) {
      ApproximationFitOptions fo;
      fo.q_min = uc.fit_q_min;
      fo.q_max = uc.fit_q_max;
      fo.samples = uc.fit_samples;
      fo.recheck_refine = uc.fit_recheck_refine;
      fo.g_m = ctrl.g_m;
      fo.g_M = ctrl.g_M;
      fo.g_m_joint = ctrl.GLowerJoints();
      fo.g_M_joint = ctrl.GUpperJoints();
      fo.theta_g_bound = ctrl.theta_g_bound;
      fo.solver = s.barrier;
      s.approximation = FitApproximationError(*s.model, bases, fo);
      uc.eps0 = s.approximation.eps0;
    } else {
      s.approximation.source = ApproximationSource::kGiven;
      s.approximation.eps0 = uc.eps0;
    }
    if (!mode) mode = uc.mode;
    ModelCheck check;
    // d_i = 1/g-hat_i in [1/g_M,i, 1/g_m,i] joint by joint (paper-notes 8).
    const Eigen::VectorXd lo = ctrl.GLowerJoints(), hi = ctrl.GUpperJoints();
    s.set = BuildConfiguredSet(uc, n, s.model.get(), lo, hi, 1, &check);
    s.violations = check.violations;
    if (uc.refine > 1) s.rechecks.push_back(BuildConfiguredSet(uc, n, s.model.get(), lo, hi, uc.refine, nullptr));
    if (uc.random_samples > 0)
      s.rechecks.push_back(RandomConfiguredSet(uc, n, s.model.get(), lo, hi, uc.random_samples, uc.seed));
    if (uc.coupling_source == CouplingSource::kModel)
      s.notes.push_back("coupling g_ij(q) from the model " + s.model->name() + " over q in " + Join(uc.q_min) + " .. " +
                        Join(uc.q_max) + "; g_ii(q) ranges over " + Join(check.g_diag_min) + " .. " +
                        Join(check.g_diag_max));
    else
      s.notes.push_back("coupling entries from the bounds given in the config");
    if (uc.eps_source == ApproximationSource::kFitted) {
      const ApproximationErrorReport& a = s.approximation;
      s.notes.push_back("approximation errors of g_ii bounded by eps0 = " + Join(a.eps0) + ", computed: " + a.method +
                        " over q in " + Join(a.q_min) + " .. " + Join(a.q_max) + " (max error on the fit grid " +
                        Join(a.eps_fit) + "; the paper's unconstrained argmin would give " + Join(a.eps_unconstrained) +
                        "; between samples the error is not bounded)");
    } else {
      s.notes.push_back("approximation errors of g_ii bounded by eps0 = " + Join(uc.eps0) + " (given in the config)");
    }
  }
  if (!mode) {
    // sf and obd are multi-affine in the box entries: their vertices cover the box exactly, a
    // grid covers only its points (issue 12 item 4). (57) is not: its default stays the grid.
    const bool multi_affine = o.condition == Condition::kSf || o.condition == Condition::kObd;
    mode = multi_affine ? UncertaintyMode::kVertex : UncertaintyMode::kGrid;
    s.notes.push_back(std::string("uncertainty_set.mode not given: ") +
                      (multi_affine ? "vertex (the default for sf and obd, exact over the box bounding the points)"
                                    : "grid (the default for ob57, which is not multi-affine in the entries)"));
  }
  if (*mode == UncertaintyMode::kVertex) s.set = BoundingBoxVertices(s.set, o.condition);
  s.mode = *mode;
  return s;
}

Certificate CertifyAsConfigured(const CertifySetup& setup) {
  const CertifyOptions& o = setup.options;
  const MarginSolver solver =
      o.route == Route::kSynthesis ? MakeMarginSolver(setup.solver, setup.barrier) : MarginSolver();
  Certificate c = Certify(setup.set, setup.gains, setup.bounds, o, solver, setup.rechecks, setup.violations);
  c.approximation_error = setup.approximation;
  return c;
}

}  // namespace fzlmi::design
