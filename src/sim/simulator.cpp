#include "fzlmi/sim/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "fzlmi/core/error.hpp"
#include "core/number_text.hpp"

namespace fzlmi::sim {

const char* ToString(IntegratorKind k) { return k == IntegratorKind::kDopri5 ? "dopri5" : "rk4"; }

const char* ToString(Termination t) {
  switch (t) {
    case Termination::kCompleted: return "completed";
    case Termination::kDiverged: return "diverged";
    case Termination::kStepSizeTooSmall: return "step_size_too_small";
    case Termination::kMaxSteps: return "max_steps";
  }
  return "unknown";
}

namespace {

std::string Num(double v) { return fzlmi::internal::NumberText(v); }

}  // namespace

bool SimulationOptions::IsValid(std::string* why, std::string* field) const {
  auto fail = [&](const char* f, const std::string& m) {
    if (why) *why = m;
    if (field) *field = f;
    return false;
  };
  const std::pair<const char*, double> positive[] = {{"t_end", t_end},   {"dt", dt},         {"rtol", rtol},
                                                     {"atol", atol},     {"dt_min", dt_min}, {"dt_max", dt_max},
                                                     {"divergence_limit", divergence_limit}};
  for (const auto& [name, v] : positive)
    if (!std::isfinite(v) || !(v > 0.0)) return fail(name, std::string(name) + " must be finite and > 0, got " + Num(v));
  for (const auto& [name, v] : {std::pair<const char*, double>{"rtol", rtol}, {"atol", atol}})
    if (v < kMinTolerance)
      return fail(name, std::string(name) + " = " + Num(v) + " is below " + Num(kMinTolerance) +
                            " (an error estimate that fine is rounding noise; docs/simulation.md)");
  if (!std::isfinite(output_dt) || output_dt < 0.0) return fail("output_dt", "output_dt must be >= 0");
  if (dt > t_end) return fail("dt", "dt must not exceed t_end");
  if (dt_min > dt_max) return fail("dt_min", "dt_min must not exceed dt_max");
  // dopri5's first step is dt: one below the smallest step it may take could never be taken.
  if (integrator == IntegratorKind::kDopri5 && dt < dt_min)
    return fail("dt", "dt = " + Num(dt) + " is below dt_min = " + Num(dt_min) + " (dopri5's first step is dt)");
  if (max_steps < 1 || max_steps > kMaxMaxSteps)
    return fail("max_steps", "max_steps must be in [1, " + Num(static_cast<double>(kMaxMaxSteps)) + "], got " +
                                 std::to_string(max_steps));
  // (FitsStepBudget compares the step count with max_steps; this only keeps it a long long.)
  if (integrator == IntegratorKind::kRk4 && t_end / dt > 1e12)
    return fail("t_end", "t_end / dt = " + Num(t_end / dt) + " RK4 steps is more than 1e12");
  return true;
}

bool SimulationOptions::FitsStepBudget(std::string* why, std::string* field) const {
  if (!IsValid(why, field)) return false;
  const double budget = static_cast<double>(max_steps);
  std::ostringstream os;
  if (integrator == IntegratorKind::kRk4) {
    const double steps = std::ceil(t_end / dt - 1e-9);
    if (steps <= budget) return true;
    os << "t_end / dt = " << t_end << " / " << dt << " = " << steps << " RK4 steps exceeds the step budget max_steps = "
       << max_steps << " (shorten t_end, lengthen dt or raise max_steps)";
  } else {
    const double largest = output_dt > 0.0 ? std::min(dt_max, output_dt) : dt_max;
    const double steps = std::ceil(t_end / largest - 1e-9);
    if (steps <= budget) return true;
    os << "t_end / min(dt_max, output_dt) = " << t_end << " / " << largest << " = " << steps
       << " dopri5 steps at least exceeds the step budget max_steps = " << max_steps
       << " (shorten t_end, lengthen dt_max and output_dt, or raise max_steps)";
  }
  if (why) *why = os.str();
  if (field) *field = "t_end";
  return false;
}

namespace internal {
std::string StepBudgetSpent(const SimulationOptions& options, double t) {
  std::ostringstream os;
  os << "the step budget max_steps = " << options.max_steps << " (accepted + rejected steps) was spent at t = " << t
     << " s, before t_end = " << options.t_end << " s";
  return os.str();
}
}  // namespace internal

std::string SimulationSummary::BriefReport() const {
  std::ostringstream os;
  os << "simulation " << ToString(termination) << " at t = " << t_final << " s: " << steps << " " << ToString(integrator)
     << " steps";
  if (integrator == IntegratorKind::kDopri5) os << " (" << rejected_steps << " rejected)";
  os << ", " << wall_s << " s wall";
  if (!message.empty()) os << "; " << message;
  return os.str();
}

std::string SimulationSummary::FullReport() const {
  std::ostringstream os;
  os << BriefReport() << "\n"
     << "  derivative evaluations: " << derivative_evaluations << "\n"
     << "  step sizes: [" << min_step << ", " << max_step << "] s\n"
     << "  parameter restorations after a step: " << restorations << " (largest excursion " << max_restoration
     << ")\n";
  return os.str();
}

namespace {

/// Diverged when `probe` (a sum of 0 * y_i, from Rk4Final) is not 0, or by the limit on x, x-hat.
template <int N>
bool DivergedAfterProbe(const ClosedLoop<N>& sys, const Eigen::VectorXd& y, double limit, double probe) {
  if (probe != 0.0) return true;
  const double* p = y.data();
  double big = 0.0;
  for (Eigen::Index i = 0; i < 4 * sys.joints(); ++i) big = std::max(big, std::abs(p[i]));
  return big > limit;
}

template <int N>
bool Diverged(const ClosedLoop<N>& sys, const Eigen::VectorXd& y, double limit) {
  // 0 * v is NaN exactly when v is NaN or inf, and a sum with a NaN term is NaN in any
  // order: four independent partial sums (a vectorisable pass without a serial chain).
  const double* p = y.data();
  const Eigen::Index m = y.size();
  double probe[4] = {0.0, 0.0, 0.0, 0.0};
  Eigen::Index i = 0;
  for (; i + 4 <= m; i += 4)
    for (int j = 0; j < 4; ++j) probe[j] += 0.0 * p[i + j];
  for (; i < m; ++i) probe[0] += 0.0 * p[i];
  if ((probe[0] + probe[1]) + (probe[2] + probe[3]) != 0.0) return true;
  double big = 0.0;
  for (Eigen::Index i = 0; i < 4 * sys.joints(); ++i) big = std::max(big, std::abs(p[i]));
  return big > limit;
}

/// RK4's stage inputs, elementwise: out = y + a k (stage 2); out = y + a k2, acc = k1 + 2 k2
/// (stage 3); out = y + a k3, acc += 2 k3 (stage 4).
inline void Rk4Stage(Eigen::Index m, double* __restrict out, const double* __restrict y, double a,
                     const double* __restrict k) {
#pragma GCC unroll 4
  for (Eigen::Index i = 0; i < m; ++i) out[i] = y[i] + a * k[i];
}
inline void Rk4Stage(Eigen::Index m, double* __restrict out, double* __restrict acc, const double* __restrict y,
                     double a, const double* __restrict k2, const double* __restrict k1) {
#pragma GCC unroll 4
  for (Eigen::Index i = 0; i < m; ++i) {
    out[i] = y[i] + a * k2[i];
    acc[i] = k1[i] + 2.0 * k2[i];
  }
}
inline void Rk4Stage(Eigen::Index m, double* __restrict out, double* __restrict acc, const double* __restrict y,
                     double a, const double* __restrict k3) {
#pragma GCC unroll 4
  for (Eigen::Index i = 0; i < m; ++i) {
    out[i] = y[i] + a * k3[i];
    acc[i] += 2.0 * k3[i];
  }
}

/// y += (h/6) (acc + k4); returns a sum of 0 * y_i over the new y, NaN exactly when some y_i
/// is not finite (the probe of Diverged, fused into this pass).
inline double Rk4Final(Eigen::Index m, double* __restrict y, double h6, const double* __restrict acc,
                       const double* __restrict k4) {
  using Packet = Eigen::internal::packet_traits<double>::type;
  constexpr int P = Eigen::internal::packet_traits<double>::size;
  using namespace Eigen::internal;
  const Packet a = pset1<Packet>(h6), zero = pset1<Packet>(0.0);
  Packet probe0 = zero, probe1 = zero;
  Eigen::Index i = 0;
  for (; i + 2 * P <= m; i += 2 * P) {
    const Packet y0 = padd(ploadu<Packet>(y + i), pmul(a, padd(ploadu<Packet>(acc + i), ploadu<Packet>(k4 + i))));
    const Packet y1 =
        padd(ploadu<Packet>(y + i + P), pmul(a, padd(ploadu<Packet>(acc + i + P), ploadu<Packet>(k4 + i + P))));
    pstoreu(y + i, y0);
    pstoreu(y + i + P, y1);
    probe0 = padd(probe0, pmul(zero, y0));
    probe1 = padd(probe1, pmul(zero, y1));
  }
  double probe = predux(padd(probe0, probe1));
  for (; i < m; ++i) {
    y[i] += h6 * (acc[i] + k4[i]);
    probe += 0.0 * y[i];
  }
  return probe;
}

template <int N>
void Notify(const std::vector<SampleObserver<N>*>& observers, const ClosedLoopSample<N>& s) {
  for (auto* o : observers) o->OnSample(s);
}

}  // namespace

template <int N>
SimulationSummary Simulate(ClosedLoop<N>& sys, const Eigen::VectorXd& y0, const SimulationOptions& opt,
                           const std::vector<SampleObserver<N>*>& observers, Eigen::VectorXd* y_final) {
  std::string why;
  if (!opt.IsValid(&why)) throw InputError("simulation options: " + why);
  if (y0.size() != sys.state_size()) throw InputError("simulation: initial state has the wrong size");
  const auto start = std::chrono::steady_clock::now();
  SimulationSummary sum;
  sum.integrator = opt.integrator;
  sum.min_step = std::numeric_limits<double>::infinity();
  const Eigen::Index m = sys.state_size();
  Eigen::VectorXd y = y0, tmp(m), k1(m), k2(m), k3(m), k4(m), k5(m), k6(m), k7(m);
  double t = 0.0;
  auto finish = [&](Termination term, const std::string& msg) {
    sum.termination = term;
    sum.message = msg;
    sum.t_final = t;
    if (sum.steps == 0) sum.min_step = 0.0;
    sum.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (y_final) *y_final = y;
    return sum;
  };
  if (Diverged(sys, y, opt.divergence_limit)) return finish(Termination::kDiverged, "the initial state is not finite or beyond the divergence limit");
  auto budget_spent = [&] { return internal::StepBudgetSpent(opt, t); };
  auto note_restore = [&](double v) {
    if (v > 0.0) {
      ++sum.restorations;
      sum.max_restoration = std::max(sum.max_restoration, v);
    }
  };

  if (opt.integrator == IntegratorKind::kRk4) {
    const double dt = opt.dt;
    const long long nsteps = static_cast<long long>(std::ceil(opt.t_end / dt - 1e-9));
    // The stage updates run as fused loops over raw arrays; each element gets the operations
    // of y + (h/6) (((k1 + 2 k2) + 2 k3) + k4), in that order (acc holds k1 + 2 k2, then
    // + 2 k3), so the values are those of the plain vector expressions.
    double* yp = y.data();
    double* tp = tmp.data();
    double* acc = k5.data();  // k5..k7 are dopri5's; RK4 borrows one
    const double* p1 = k1.data();
    const double* p2 = k2.data();
    const double* p3 = k3.data();
    const double* p4 = k4.data();
    for (long long k = 0; k < nsteps; ++k) {
      t = static_cast<double>(k) * dt;  // no accumulated rounding
      const double h = std::min(dt, opt.t_end - t);
      const double hh = 0.5 * h, h6 = h / 6.0;
      sys.Derivative(t, y, &k1);
      Notify(observers, sys.sample());
      if (sum.steps + 1 > opt.max_steps) return finish(Termination::kMaxSteps, budget_spent());
      Rk4Stage(m, tp, yp, hh, p1);
      sys.Derivative(t + 0.5 * h, tmp, &k2);
      Rk4Stage(m, tp, acc, yp, hh, p2, p1);
      sys.Derivative(t + 0.5 * h, tmp, &k3);
      Rk4Stage(m, tp, acc, yp, h, p3);
      sys.Derivative(t + h, tmp, &k4);
      const double probe = Rk4Final(m, yp, h6, acc, p4);
      sum.derivative_evaluations += 4;
      ++sum.steps;
      sum.min_step = std::min(sum.min_step, h);
      sum.max_step = std::max(sum.max_step, h);
      if (DivergedAfterProbe(sys, y, opt.divergence_limit, probe)) {
        t += h;
        return finish(Termination::kDiverged, "state not finite or beyond divergence_limit");
      }
      note_restore(sys.Restore(&y));
    }
    t = opt.t_end;
  } else {
    // Dormand-Prince 5(4) (Hairer, Norsett, Wanner, Solving ODEs I, table 5.2).
    constexpr double a21 = 1.0 / 5, a31 = 3.0 / 40, a32 = 9.0 / 40, a41 = 44.0 / 45, a42 = -56.0 / 15,
                     a43 = 32.0 / 9, a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                     a54 = -212.0 / 729, a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                     a64 = 49.0 / 176, a65 = -5103.0 / 18656, b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192,
                     b5 = -2187.0 / 6784, b6 = 11.0 / 84;
    constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                     e6 = 22.0 / 525, e7 = -1.0 / 40;
    Eigen::VectorXd y5(m), err(m);
    double h_prop = std::min(opt.dt, opt.dt_max);
    long long out_index = 1;
    while (t < opt.t_end) {
      sys.Derivative(t, y, &k1);
      ++sum.derivative_evaluations;
      Notify(observers, sys.sample());
      bool accepted = false;
      while (!accepted) {
        if (sum.steps + sum.rejected_steps + 1 > opt.max_steps) return finish(Termination::kMaxSteps, budget_spent());
        double h = std::min(h_prop, opt.t_end - t);
        bool clipped = h < h_prop;
        bool hit_output = false;
        // An output time within rounding of t counts as reached (never a sliver step).
        while (opt.output_dt > 0.0 && static_cast<double>(out_index) * opt.output_dt - t <= 1e-9 * opt.output_dt)
          ++out_index;
        const double next_out = static_cast<double>(out_index) * opt.output_dt;
        if (opt.output_dt > 0.0 && next_out - t <= h) {
          h = next_out - t;
          clipped = hit_output = true;
        }
        // Below dt_min, or so small against t that t + h would not move t (Hairer's 0.1 |h| <=
        // eps |t| test): a run that cannot advance ends with a status, never a spin.
        const double h_floor = std::max(opt.dt_min, 10.0 * std::numeric_limits<double>::epsilon() * std::abs(t));
        if (h < h_floor && opt.t_end - t > h_floor) {
          std::ostringstream os;
          os << "dopri5 needed a step of " << h << " s at t = " << t << " s, below the minimum "
             << (h_floor > opt.dt_min ? "10 eps t = " : "dt_min = ") << h_floor
             << " s (loosen rtol/atol or lower dt_min)";
          return finish(Termination::kStepSizeTooSmall, os.str());
        }
        tmp = y + h * (a21 * k1);
        sys.Derivative(t + h / 5, tmp, &k2);
        tmp = y + h * (a31 * k1 + a32 * k2);
        sys.Derivative(t + 3 * h / 10, tmp, &k3);
        tmp = y + h * (a41 * k1 + a42 * k2 + a43 * k3);
        sys.Derivative(t + 4 * h / 5, tmp, &k4);
        tmp = y + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4);
        sys.Derivative(t + 8 * h / 9, tmp, &k5);
        tmp = y + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5);
        sys.Derivative(t + h, tmp, &k6);
        y5 = y + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
        sys.Derivative(t + h, y5, &k7);
        sum.derivative_evaluations += 6;
        err = h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7);
        double acc = 0.0;
        for (Eigen::Index i = 0; i < m; ++i) {
          const double sc = opt.atol + opt.rtol * std::max(std::abs(y[i]), std::abs(y5[i]));
          const double r = err[i] / sc;
          acc += r * r;
        }
        const double enorm = std::sqrt(acc / static_cast<double>(m));
        if (!std::isfinite(enorm)) {
          // A non-finite trial: shrink, and give up as diverged when the step is already tiny.
          ++sum.rejected_steps;
          h_prop = h * 0.2;
          if (h_prop < opt.dt_min) {
            y = y5;
            return finish(Termination::kDiverged, "state not finite");
          }
          continue;
        }
        const double factor = enorm == 0.0 ? 5.0 : std::clamp(0.9 * std::pow(enorm, -0.2), 0.2, 5.0);
        if (enorm <= 1.0) {
          accepted = true;
          // Land exactly on the output grid (no accumulated rounding in the recorded times).
          t = hit_output ? next_out : t + h;
          if (hit_output) ++out_index;
          if (opt.t_end - t < 1e-12 * std::max(1.0, opt.t_end)) t = opt.t_end;
          y = y5;
          ++sum.steps;
          sum.min_step = std::min(sum.min_step, h);
          sum.max_step = std::max(sum.max_step, h);
          const double next = std::min(h * factor, opt.dt_max);
          h_prop = clipped ? std::max(h_prop, next) : next;
          h_prop = std::min(h_prop, opt.dt_max);
          if (Diverged(sys, y, opt.divergence_limit)) return finish(Termination::kDiverged, "state not finite or beyond divergence_limit");
          note_restore(sys.Restore(&y));
        } else {
          ++sum.rejected_steps;
          h_prop = h * std::min(1.0, factor);
        }
      }
    }
  }
  // The sample at t_end.
  sys.Derivative(t, y, &k1);
  ++sum.derivative_evaluations;
  Notify(observers, sys.sample());
  return finish(Termination::kCompleted, "");
}

// Explicit instantiations of public templates: exported like the header that declares them
// (include/fzlmi/core/export.hpp; an instantiation takes the visibility in force where it is).
FZLMI_PUBLIC_BEGIN
template SimulationSummary Simulate<2>(ClosedLoop<2>&, const Eigen::VectorXd&, const SimulationOptions&,
                                       const std::vector<SampleObserver<2>*>&, Eigen::VectorXd*);
template SimulationSummary Simulate<Eigen::Dynamic>(ClosedLoop<Eigen::Dynamic>&, const Eigen::VectorXd&,
                                                    const SimulationOptions&,
                                                    const std::vector<SampleObserver<Eigen::Dynamic>*>&,
                                                    Eigen::VectorXd*);
FZLMI_PUBLIC_END

}  // namespace fzlmi::sim
