#include "fzlmi/sim/batch_simulator.hpp"

// The kernel's 32-byte vectors only cross always-inlined calls (simd_lanes.hpp).
#pragma GCC diagnostic ignored "-Wpsabi"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "fzlmi/core/error.hpp"
#include "sim/batch_kernel.hpp"
#include "sim/batch_simulator_internal.hpp"

namespace fzlmi::sim {

namespace internal {

namespace {

constexpr int kPacket = Eigen::internal::packet_traits<double>::size;  // the scalar path's reductions

using StepFn = void (*)(const BatchLanes&, const BatchRef&, const BatchRef&, const BatchRef&, double, bool,
                        const double* const*, BatchSample*, const BasisLanes&, V4*);
using StoreFn = int (*)(const BatchLanes&, V4*, double, double* const*, double*);
using ReferenceFn = void (*)(const BatchReference&, double, BatchRef*);

// The two compiled variants; the kernel is always inlined into each, so each gets its
// target's instructions (AVX2 without FMA: no contraction can change a rounding). The
// right-hand side is one out-of-line function per variant, called for the four stages: four
// inlined copies made a 50 KB step function that the CPU could not keep in its instruction
// caches (docs/performance.md).
__attribute__((target("avx2"), noinline)) void RhsAvx2(const BatchLanes& c, const BatchRef& r, const V4* y, V4* d,
                                                       BatchSample* out) {
  RhsLanes<kPacket, true>(c, r, y, d, out);
}
__attribute__((noinline)) void RhsBaseline(const BatchLanes& c, const BatchRef& r, const V4* y, V4* d,
                                           BatchSample* out) {
  RhsLanes<kPacket, false>(c, r, y, d, out);
}
__attribute__((target("avx2"))) void StepAvx2(const BatchLanes& c, const BatchRef& rn, const BatchRef& rm,
                                              const BatchRef& re, double h, bool advance, const double* const* y,
                                              BatchSample* sample, const BasisLanes& basis, V4* work) {
  Rk4StepLanes(RhsAvx2, c, rn, rm, re, h, advance, y, sample, basis, work);
}
__attribute__((target("avx2"))) int StoreAvx2(const BatchLanes& c, V4* work, double limit, double* const* y,
                                              double* restored) {
  return StoreLanes<kPacket>(c, work, limit, y, restored);
}
void StepBaseline(const BatchLanes& c, const BatchRef& rn, const BatchRef& rm, const BatchRef& re, double h,
                  bool advance, const double* const* y, BatchSample* sample, const BasisLanes& basis, V4* work) {
  Rk4StepLanes(RhsBaseline, c, rn, rm, re, h, advance, y, sample, basis, work);
}
int StoreBaseline(const BatchLanes& c, V4* work, double limit, double* const* y, double* restored) {
  return StoreLanes<kPacket>(c, work, limit, y, restored);
}
__attribute__((target("avx2"))) void ReferenceAvx2(const BatchReference& p, double t, BatchRef* r) {
  EvaluateReferenceLanes<true>(p, t, r);
}
void ReferenceBaseline(const BatchReference& p, double t, BatchRef* r) { EvaluateReferenceLanes<false>(p, t, r); }

struct Kernel {
  StepFn step;
  StoreFn store;
  ReferenceFn reference;
};

bool LaneInScope(const ClosedLoop<2>& loop) {
  if (!loop.specialised()) return false;
  if (loop.controller().theta_g_bound != control::ThetaGBound::kElementwise) return false;
  robot::TwoLinkForm form;
  if (!loop.robot().AsTwoLinkForm(&form) || form.arm == nullptr) return false;
  const auto& fz = loop.fuzzy();
  if (!fz.options().normalized) return false;
  for (const auto& p : fz.options().partitions)
    if (!p.regular() || p.size() != 3) return false;
  return true;
}

void Notify(const std::vector<SampleObserver<2>*>& observers, const ClosedLoopSample<2>& s) {
  for (auto* o : observers) o->OnSample(s);
}

BatchLanes MakeLanes(ClosedLoop<2>* const* loops) {
  BatchLanes c{};
  robot::TwoLinkForm forms[kLanes];
  for (int l = 0; l < kLanes; ++l) loops[l]->robot().AsTwoLinkForm(&forms[l]);
  c.arm = robot::internal::MakeTwoLinkLanes(forms);
  for (int l = 0; l < kLanes; ++l) {
    const ClosedLoop<2>& loop = *loops[l];
    const auto& fz = loop.fuzzy();
    for (int v = 0; v < 4; ++v) {
      const auto& p = fz.options().partitions[static_cast<std::size_t>(v)];
      const auto f = p.regular_form();
      c.c0[v][l] = f.c0;
      c.delta[v][l] = f.delta;
      c.inv_delta[v][l] = f.inv_delta;
      c.b_scale[v][l] = f.b_scale;
      c.sf0[v][l] = f.step_factor[0];
      c.sf1[v][l] = f.step_factor[1];
      c.partition[v][l] = &p;
    }
    for (int i = 0; i < 2; ++i) c.f_extra_is_qd2[i][l] = fz.f_extra_input(i) == 3 ? -1 : 0;
    c.observer[l] = loop.mode() == ControlMode::kObserver ? -1 : 0;
    const auto& k = loop.controller();
    c.neg_gamma1[l] = -k.gamma1;
    c.neg_gamma2[l] = -k.gamma2;
    c.gamma1[l] = k.gamma1;
    c.f_M[l] = k.f_M;
    c.f_ball[l] = k.f_M * k.f_M * (1.0 - control::kBoundaryTolerance);
    for (int i = 0; i < 2; ++i) {  // as ClosedLoop's g_lo_, g_hi_, box_lo_, box_hi_
      c.g_m[i][l] = k.GLower(i);
      c.g_M[i][l] = k.GUpper(i);
      c.box_lo[i][l] = k.GLower(i) * (1.0 + control::kBoundaryTolerance);
      c.box_hi[i][l] = k.GUpper(i) * (1.0 - control::kBoundaryTolerance);
    }
    c.standard[l] = k.projection == control::ProjectionForm::kStandard ? -1 : 0;
    const auto& btp = loop.matrices().BtP;
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) {
        c.K[i][j][l] = k.K(i, j);
        c.L[i][j][l] = k.L(i, j);
      }
      for (int j = 0; j < 4; ++j) c.btp[i][j][l] = btp(i, j);
    }
  }
  return c;
}

/// Lane l of the batched sample into a ClosedLoopSample (what the loop's own Derivative
/// would have filled: the same values).
void FillSample(const BatchSample& b, int l, double t, const Eigen::VectorXd& y, bool inertia_from_g,
                ClosedLoopSample<2>* s) {
  const double* yp = y.data();
  s->t = t;
  for (int k = 0; k < 4; ++k) {
    s->x(k) = yp[k];
    s->x_hat(k) = yp[4 + k];
    s->x_r(k) = b.x_r[k][l];
    s->e(k) = b.e[k][l];
    s->e_hat(k) = b.e_hat[k][l];
  }
  for (int i = 0; i < 2; ++i) {
    s->qdd_r(i) = b.qdd_r[i][l];
    s->u(i) = b.u[i][l];
    s->f_hat(i) = b.f_hat[i][l];
    s->g_hat_raw(i) = b.g_hat_raw[i][l];
    s->g_hat(i) = b.g_hat[i][l];
    s->s(i) = b.s[i][l];
  }
  s->theta_f = yp + kBatchTf;
  s->theta_g = yp + kBatchTg;
  // (basis: written by the kernel, BasisLanes)
  auto& r = s->robot;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) r.G(i, j) = b.G[2 * i + j][l];
    r.c(i) = b.terms.c[i][l];
    r.g(i) = b.terms.g[i][l];
    r.tau_c(i) = b.terms.tau_c[i][l];
    r.tau_d(i) = b.terms.tau_d[i][l];
    r.F(i) = b.F[i][l];
    r.d(i) = b.d[i][l];
    r.sin_q(i) = b.terms.sin_q[i][l];
    r.cos_q(i) = b.terms.cos_q[i][l];
  }
  if (inertia_from_g) {
    r.M = r.G.inverse();
  } else {
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) r.M(i, j) = b.terms.M[2 * i + j][l];
  }
  s->f_projection_active = b.f_projection_active[l] != 0;
  s->g_clipped = static_cast<int>(b.g_clipped[l]);
  s->g_hat_clamped = static_cast<int>(b.g_hat_clamped[l]);
}

/// One batch of 1..kLanes runs in scope (RK4); the other slots hold copies of run 0, never
/// observed. Mirrors Simulate's RK4 branch run by run.
void RunBatch(Kernel kernel, std::span<ClosedLoop<2>* const> loops, std::span<const Eigen::VectorXd> y0,
              const SimulationOptions& opt, std::span<const std::vector<SampleObserver<2>*>> observers,
              std::span<Eigen::VectorXd> y_final, SimulationSummary* sums) {
  const int n = static_cast<int>(loops.size());
  const auto start = std::chrono::steady_clock::now();
  ClosedLoop<2>* lane_loop[kLanes];
  for (int l = 0; l < kLanes; ++l) lane_loop[l] = loops[l < n ? l : 0];
  const BatchLanes c = MakeLanes(lane_loop);
  const Reference* lane_ref[kLanes];
  for (int l = 0; l < kLanes; ++l) lane_ref[l] = &lane_loop[l]->reference();
  const BatchReference refs = MakeBatchReference(lane_ref);
  constexpr int m = kBatchState;
  Eigen::VectorXd y[kLanes];
  std::vector<ClosedLoopSample<2>> lane_sample;
  bool active[kLanes], inertia_from_g[kLanes];
  for (int l = 0; l < kLanes; ++l) {
    y[l] = y0[static_cast<std::size_t>(l < n ? l : 0)];
    active[l] = l < n;
    lane_sample.push_back(lane_loop[l]->sample());  // sized like the loop's own
    robot::TwoLinkForm form;
    lane_loop[l]->robot().AsTwoLinkForm(&form);
    inertia_from_g[l] = form.inertia_from_g;
  }
  double t = 0.0;
  auto finish = [&](int l, Termination term, const std::string& msg, double t_final) {
    SimulationSummary& s = sums[l];
    s.termination = term;
    s.message = msg;
    s.t_final = t_final;
    if (s.steps == 0) s.min_step = 0.0;
    s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!y_final.empty()) y_final[static_cast<std::size_t>(l)] = y[l];
    active[l] = false;
  };
  auto any_active = [&] {
    for (int l = 0; l < n; ++l)
      if (active[l]) return true;
    return false;
  };
  for (int l = 0; l < n; ++l) {
    sums[l].integrator = IntegratorKind::kRk4;
    sums[l].min_step = std::numeric_limits<double>::infinity();
    const double* p = y[l].data();
    bool bad = false;
    double big = 0.0;
    for (int i = 0; i < m; ++i) bad |= !std::isfinite(p[i]);
    for (int i = 0; i < 8; ++i) big = std::max(big, std::abs(p[i]));
    if (bad || big > opt.divergence_limit)
      finish(l, Termination::kDiverged, "the initial state is not finite or beyond the divergence limit", 0.0);
  }
  // The kernel reads each lane's whole state (AoS, as Restore and the observers' theta
  // pointers use it) and works in structure-of-arrays layout inside. A finished lane's slot
  // runs on a copy of its last state, whose results nobody reads.
  alignas(32) V4 work[5 * m];
  auto sample = std::make_unique<BatchSample>();
  BasisLanes basis;
  for (int l = 0; l < kLanes; ++l) {
    auto& v = lane_sample[static_cast<std::size_t>(l)].basis;
    basis.mu[l] = v.mu.data();
    basis.phi[l] = v.phi.data();
    basis.psi[l] = v.psi.data();
  }
  Eigen::VectorXd frozen[kLanes];
  double* y_ptr[kLanes];
  BatchRef r_now{}, r_mid{}, r_end{};
  double t_end_prev = 0.0;
  double restored[kLanes];
  const double dt = opt.dt;
  const long long nsteps = static_cast<long long>(std::ceil(opt.t_end / dt - 1e-9));
  for (long long k = 0; k < nsteps && any_active(); ++k) {
    t = static_cast<double>(k) * dt;
    const double h = std::min(dt, opt.t_end - t);
    // Every running lane has made k steps: the cap applies to all of them at once.
    const bool advance = !(k + 1 > opt.max_steps);
    for (int l = 0; l < kLanes; ++l) {
      if (active[l]) {
        y_ptr[l] = y[l].data();
      } else {
        if (frozen[l].size() == 0) frozen[l] = y[l];
        y_ptr[l] = frozen[l].data();
      }
    }
    // The reference at t is the last step's at t + h when the two times are equal (often:
    // k dt and (k - 1) dt + dt round alike); the same values, one evaluation fewer.
    if (k == 0 || !(t == t_end_prev)) kernel.reference(refs, t, &r_now);
    else r_now = r_end;
    if (advance) {
      kernel.reference(refs, t + 0.5 * h, &r_mid);
      kernel.reference(refs, t + h, &r_end);
      t_end_prev = t + h;
    }
    kernel.step(c, r_now, r_mid, r_end, h, advance, y_ptr, sample.get(), basis, work);
    for (int l = 0; l < n; ++l) {
      if (!active[l]) continue;
      FillSample(*sample, l, t, y[l], inertia_from_g[l], &lane_sample[static_cast<std::size_t>(l)]);
      Notify(observers[static_cast<std::size_t>(l)], lane_sample[static_cast<std::size_t>(l)]);
      if (!advance) finish(l, Termination::kMaxSteps, internal::StepBudgetSpent(opt, t), t);
    }
    if (!advance) break;
    const int diverged = kernel.store(c, work, opt.divergence_limit, y_ptr, restored);
    for (int l = 0; l < n; ++l) {
      if (!active[l]) continue;
      SimulationSummary& s = sums[l];
      s.derivative_evaluations += 4;
      ++s.steps;
      s.min_step = std::min(s.min_step, h);
      s.max_step = std::max(s.max_step, h);
      if (diverged & (1 << l)) {
        finish(l, Termination::kDiverged, "state not finite or beyond divergence_limit", t + h);
        continue;
      }
      const double v = restored[l];  // ClosedLoop::Restore, done on the lanes
      if (v > 0.0) {
        ++s.restorations;
        s.max_restoration = std::max(s.max_restoration, v);
      }
    }
  }
  // The sample at t_end, by the loop itself (which then holds it, as after Simulate).
  t = opt.t_end;
  Eigen::VectorXd dy(m);
  for (int l = 0; l < n; ++l) {
    if (!active[l]) continue;
    loops[l]->Derivative(t, y[l], &dy);
    ++sums[l].derivative_evaluations;
    Notify(observers[static_cast<std::size_t>(l)], loops[l]->sample());
    finish(l, Termination::kCompleted, "", t);
  }
}

void Validate(std::size_t lanes, std::span<const Eigen::VectorXd> y0, std::size_t observer_lists, std::size_t finals,
              const SimulationOptions& opt, const Eigen::Index* sizes) {
  std::string why;
  if (!opt.IsValid(&why)) throw InputError("simulation options: " + why);
  if (y0.size() != lanes || observer_lists != lanes || (finals != 0 && finals != lanes))
    throw InputError("simulation batch: one initial state, observer list (and final state) per run is needed");
  for (std::size_t l = 0; l < lanes; ++l)
    if (y0[l].size() != sizes[l]) throw InputError("simulation: initial state has the wrong size");
}

Kernel ChooseKernel(BatchVariant v) {
  if (v == BatchVariant::kAvx2 && !BatchAvx2Available()) throw std::logic_error("the CPU has no AVX2");
  if (v == BatchVariant::kBaseline) return {StepBaseline, StoreBaseline, ReferenceBaseline};
  if (v == BatchVariant::kAvx2) return {StepAvx2, StoreAvx2, ReferenceAvx2};
  return Kernel{StepAvx2, StoreAvx2, ReferenceAvx2};  // kAuto without AVX2 does not get here (SimulateBatchWith)
}

}  // namespace

bool BatchAvx2Available() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
}

bool BatchInScope(std::span<ClosedLoop<2>* const> loops, const SimulationOptions& options) {
  if (options.integrator != IntegratorKind::kRk4) return false;
  for (const auto* l : loops)
    if (l == nullptr || !LaneInScope(*l)) return false;
  return true;
}

std::vector<SimulationSummary> SimulateBatchWith(BatchVariant variant, std::span<ClosedLoop<2>* const> loops,
                                                 std::span<const Eigen::VectorXd> y0, const SimulationOptions& options,
                                                 std::span<const std::vector<SampleObserver<2>*>> observers,
                                                 std::span<Eigen::VectorXd> y_final) {
  std::vector<Eigen::Index> sizes;
  for (const auto* l : loops) {
    if (l == nullptr) throw InputError("simulation batch: a run has no closed loop");
    sizes.push_back(l->state_size());
  }
  Validate(loops.size(), y0, observers.size(), y_final.size(), options, sizes.data());
  // Without AVX2 the baseline variant (GCC's lowering of the 4-wide vectors to SSE2 pairs) is
  // slower than the scalar path (docs/performance.md): kAuto then runs the runs one by one.
  const bool batch = variant != BatchVariant::kAuto || BatchAvx2Available();
  const Kernel kernel = batch ? ChooseKernel(variant) : Kernel{nullptr, nullptr, nullptr};
  std::vector<SimulationSummary> out(loops.size());
  for (std::size_t first = 0; first < loops.size(); first += kLanes) {
    const std::size_t count = std::min<std::size_t>(kLanes, loops.size() - first);
    const auto lo = loops.subspan(first, count);
    if (batch && BatchInScope(lo, options)) {
      RunBatch(kernel, lo, y0.subspan(first, count), options, observers.subspan(first, count),
               y_final.empty() ? y_final : y_final.subspan(first, count), out.data() + first);
    } else {
      for (std::size_t l = first; l < first + count; ++l)
        out[l] = Simulate<2>(*loops[l], y0[l], options, observers[l], y_final.empty() ? nullptr : &y_final[l]);
    }
  }
  return out;
}

}  // namespace internal

template <int N>
std::vector<SimulationSummary> SimulateBatch(std::span<ClosedLoop<N>* const> loops, std::span<const Eigen::VectorXd> y0,
                                             const SimulationOptions& options,
                                             std::span<const std::vector<SampleObserver<N>*>> observers,
                                             std::span<Eigen::VectorXd> y_final) {
  if constexpr (N == 2) {
    return internal::SimulateBatchWith(internal::BatchVariant::kAuto, loops, y0, options, observers, y_final);
  } else {
    std::vector<Eigen::Index> sizes;
    for (const auto* l : loops) {
      if (l == nullptr) throw InputError("simulation batch: a run has no closed loop");
      sizes.push_back(l->state_size());
    }
    internal::Validate(loops.size(), y0, observers.size(), y_final.size(), options, sizes.data());
    std::vector<SimulationSummary> out;
    for (std::size_t l = 0; l < loops.size(); ++l)
      out.push_back(Simulate<N>(*loops[l], y0[l], options, observers[l], y_final.empty() ? nullptr : &y_final[l]));
    return out;
  }
}

// Explicit instantiations of public templates: exported like the header that declares them
// (include/fzlmi/core/export.hpp; an instantiation takes the visibility in force where it is).
FZLMI_PUBLIC_BEGIN
template std::vector<SimulationSummary> SimulateBatch<2>(std::span<ClosedLoop<2>* const>,
                                                         std::span<const Eigen::VectorXd>, const SimulationOptions&,
                                                         std::span<const std::vector<SampleObserver<2>*>>,
                                                         std::span<Eigen::VectorXd>);
template std::vector<SimulationSummary> SimulateBatch<Eigen::Dynamic>(
    std::span<ClosedLoop<Eigen::Dynamic>* const>, std::span<const Eigen::VectorXd>, const SimulationOptions&,
    std::span<const std::vector<SampleObserver<Eigen::Dynamic>*>>, std::span<Eigen::VectorXd>);
FZLMI_PUBLIC_END

}  // namespace fzlmi::sim
