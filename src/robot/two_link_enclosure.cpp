#include "fzlmi/robot/two_link_enclosure.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "core/ball_gradient.hpp"
#include "fzlmi/core/error.hpp"
#include "robot/two_link_enclosure_internal.hpp"
#include "robot/two_link_terms.hpp"

namespace fzlmi::robot {

using fzlmi::internal::Ball;

double Interval::MaxAbs() const { return std::max(std::abs(lo), std::abs(hi)); }

namespace {

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string Show(const Interval& v) {
  std::string s(1, '[');  // (appending, not "[" + string&&: GCC 12 warns falsely on that form)
  s += Num(v.lo);
  s += ", ";
  s += Num(v.hi);
  s += ']';
  return s;
}

/// Empty text for a closed, finite interval, else why not.
std::string IntervalProblem(const Interval& v) {
  if (!std::isfinite(v.lo) || !std::isfinite(v.hi)) return "is not finite";
  if (!(v.lo <= v.hi)) return "is empty (lo > hi)";
  return "";
}

}  // namespace

bool TwoLinkParameterBox::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  struct Named {
    const char* name;
    const Interval* v;
    double min;
    bool strict;  // v.lo > min (else v.lo >= min); min = -inf: any finite value
  };
  const double any = -INFINITY;
  const Named all[] = {
      {"m1", &m1, 0.0, true},
      {"m2", &m2, 0.0, true},
      {"l1", &l1, 0.0, true},
      {"l2", &l2, 0.0, true},
      {"payload", &payload, 0.0, false},
      {"viscous[0]", &viscous[0], 0.0, false},
      {"viscous[1]", &viscous[1], 0.0, false},
      {"amplitude[0]", &amplitude[0], any, false},
      {"amplitude[1]", &amplitude[1], any, false},
      {"frequency[0]", &frequency[0], any, false},
      {"frequency[1]", &frequency[1], any, false},
      {"coulomb[0]", &coulomb[0], 0.0, false},
      {"coulomb[1]", &coulomb[1], 0.0, false},
  };
  for (const auto& n : all) {
    const std::string p = IntervalProblem(*n.v);
    if (!p.empty()) return fail(std::string("parameter box: ") + n.name + " " + Show(*n.v) + " " + p);
    if (n.strict ? !(n.v->lo > n.min) : !(n.v->lo >= n.min))
      return fail(std::string("parameter box: ") + n.name + " " + Show(*n.v) + " must be " + (n.strict ? "> 0" : ">= 0"));
  }
  if (!std::isfinite(gravity) || gravity < 0.0) return fail("parameter box: gravity must be a finite number >= 0");
  if (!std::isfinite(sign_smoothing) || sign_smoothing < 0.0)
    return fail("parameter box: sign_smoothing must be a finite number >= 0");
  return true;
}

TwoLinkParameterBox TwoLinkParameterBox::Point(const TwoLinkArmOptions& o) {
  TwoLinkParameterBox b;
  b.variant = o.variant;
  b.m1 = {o.m1, o.m1};
  b.m2 = {o.m2, o.m2};
  b.l1 = {o.l1, o.l1};
  b.l2 = {o.l2, o.l2};
  b.payload = {0.0, 0.0};
  b.gravity = o.gravity;
  b.uncertainty = o.uncertainty;
  for (int i = 0; i < 2; ++i) {
    b.viscous[i] = {o.viscous(i), o.viscous(i)};
    b.amplitude[i] = {o.amplitude(i), o.amplitude(i)};
    b.frequency[i] = {o.frequency(i), o.frequency(i)};
    b.coulomb[i] = {o.coulomb(i), o.coulomb(i)};
  }
  b.sign_smoothing = o.sign_smoothing;
  return b;
}

bool EnclosureOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (cells_per_joint < 1 || cells_per_joint > 1000)
    return fail("enclosure options: cells_per_joint must be in [1, 1000], got " + std::to_string(cells_per_joint));
  if (!std::isfinite(relative_gap) || relative_gap < 0.0 || relative_gap >= 1.0)
    return fail("enclosure options: relative_gap must be in [0, 1), got " + Num(relative_gap));
  if (max_boxes < 1) return fail("enclosure options: max_boxes must be >= 1, got " + std::to_string(max_boxes));
  return true;
}

namespace internal {

namespace {

void Validate(const TwoLinkParameterBox& params, const EnclosureOptions& options) {
  std::string why;
  if (!params.IsValid(&why)) throw InputError("two-link enclosure: " + why);
  if (!options.IsValid(&why)) throw InputError("two-link enclosure: " + why);
}

void ValidateInterval(const Interval& v, const char* name) {
  const std::string p = IntervalProblem(v);
  if (!p.empty()) throw InputError(std::string("two-link enclosure: ") + name + " " + Show(v) + " " + p);
}

/// The interval's ball, exactly [lo, hi] (rounded outward by Arb).
Ball B(double lo, double hi) { return Ball::FromInterval(lo, hi); }

/// Edges of n equal cells of [lo, hi]: monotone, the first lo and the last hi exactly, so the
/// cells cover the interval with shared edges.
std::vector<double> Edges(const Interval& v, int n) {
  std::vector<double> e(static_cast<size_t>(n) + 1);
  const double w = v.hi - v.lo;
  for (int k = 0; k <= n; ++k) e[k] = std::min(v.hi, v.lo + w * (static_cast<double>(k) / n));
  e[0] = v.lo;
  e[n] = v.hi;
  return e;
}

std::string CellName(double q1lo, double q1hi, double q2lo, double q2hi) {
  return "q1 in " + Show({q1lo, q1hi}) + ", q2 in " + Show({q2lo, q2hi});
}

}  // namespace

void CheckDeterminant(const Ball& det, const std::string& where) {
  if (!det.IsFinite() || det.ContainsZero())
    throw NumericalError("two-link enclosure: the determinant of M over " + where +
                         (det.IsFinite() ? " holds 0 (the inverse diverges in ball arithmetic)" : " is not finite"));
}

std::vector<InputMatrixCell> CellEnclosuresWith(const TwoLinkParameterBox& params, const Interval q_box[2],
                                                const EnclosureOptions& options, const CellMethod& method) {
  Validate(params, options);
  ValidateInterval(q_box[0], "q1 box");
  ValidateInterval(q_box[1], "q2 box");
  if (method.sub_cells < 1 || method.sub_cells > 64)
    throw InputError("two-link enclosure: sub_cells must be in [1, 64], got " + std::to_string(method.sub_cells));

  // The parameter sets G is evaluated over: the whole box, or its two corners.
  std::vector<TwoLinkParams<Ball>> sets;
  if (method.rule == CellParameterRule::kWholeBox) {
    sets.push_back(BallParams(params));
  } else {
    for (int corner = 0; corner < 2; ++corner) {
      auto end = [corner](const Interval& v) { return Ball(corner ? v.hi : v.lo); };
      TwoLinkParams<Ball> p = BallParams(params);
      p.m1 = end(params.m1);
      p.m2 = end(params.m2);
      p.payload = end(params.payload);
      p.l1 = end(params.l1);
      p.l2 = end(params.l2);
      sets.push_back(std::move(p));
    }
  }

  const int n = options.cells_per_joint, s = method.sub_cells;
  const std::vector<double> e1 = Edges(q_box[0], n), e2 = Edges(q_box[1], n);
  std::vector<InputMatrixCell> cells;
  cells.reserve(static_cast<size_t>(n) * n);
  TwoLinkTerms<Ball> t;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      InputMatrixCell cell;
      cell.q[0] = {e1[i], e1[i + 1]};
      cell.q[1] = {e2[j], e2[j + 1]};
      const std::vector<double> s1 = Edges(cell.q[0], s), s2 = Edges(cell.q[1], s);
      Ball g00, g01, g11;
      bool first = true;
      for (int a = 0; a < s; ++a) {
        for (int b = 0; b < s; ++b) {
          const Ball q[2] = {B(s1[a], s1[a + 1]), B(s2[b], s2[b + 1])};
          for (const auto& p : sets) {
            EvaluateInertia(p, q, &t);
            CheckDeterminant(t.det, CellName(s1[a], s1[a + 1], s2[b], s2[b + 1]) + " (with the parameter box)");
            if (first) {
              g00 = t.G[0][0];
              g01 = t.G[0][1];
              g11 = t.G[1][1];
              first = false;
            } else {
              g00 = Union(g00, t.G[0][0]);
              g01 = Union(g01, t.G[0][1]);
              g11 = Union(g11, t.G[1][1]);
            }
          }
        }
      }
      for (const Ball* g : {&g00, &g01, &g11})
        if (!g->IsFinite())
          throw NumericalError("two-link enclosure: G over " + CellName(cell.q[0].lo, cell.q[0].hi, cell.q[1].lo,
                                                                         cell.q[1].hi) + " is not finite");
      cell.G[0][0] = {g00.Lower(), g00.Upper()};
      cell.G[0][1] = {g01.Lower(), g01.Upper()};
      cell.G[1][0] = cell.G[0][1];
      cell.G[1][1] = {g11.Lower(), g11.Upper()};
      cells.push_back(cell);
    }
  }
  return cells;
}

// ---- the branch and bound of sup |F + d| ----

namespace {

// Dimensions of a box: the state, then the parameters (m2 and the payload enter only as
// their sum m2' = m2 + payload, so they are one dimension).
enum Dim : int {
  kQ1, kQ2, kQd1, kQd2, kM1, kM2p, kL1, kL2, kB1, kB2, kA1, kA2, kW1, kW2, kF1, kF2, kDims
};
constexpr const char* kDimNames[kDims] = {"q1", "q2", "qd1", "qd2", "m1", "m2+payload", "l1", "l2",
                                          "viscous[0]", "viscous[1]", "amplitude[0]", "amplitude[1]",
                                          "frequency[0]", "frequency[1]", "coulomb[0]", "coulomb[1]"};

struct Box {
  double lo[kDims];
  double hi[kDims];
};

enum class Failure { kNone, kDeterminant, kDrift };

struct Bound {
  double upper = 0.0;       // >= |F + d| on the box (+inf when the evaluation failed)
  double comp[2] = {0, 0};  // >= |F_i + d_i| on the box
  Failure failure = Failure::kNone;
};

struct Node {
  Box box;
  Bound bound;
  // SplitRule::kScored: each dimension's share of the bound's excess (bound minus the bound
  // with that dimension collapsed to its midpoint), measured `age` splits ago and halved for
  // each split along it since (the excess of a ball form is linear in the widths).
  float score[kDims] = {};
  int age = 0;  // 0: not measured yet
  bool monotonicity_tested = false;
  int depth = 0;  // splits from the root
};

using Grad = fzlmi::internal::BallGradient<kDims>;

// The dimensions the mean value form is centred in: those whose ball form has a large excess
// (the angles: a_i sin(w_i q_i), sin(q1 - q2), sin q_i, cos q_i pull against each other; the
// masses and lengths: they appear in numerators and denominators). The velocities and the
// linear coefficients appear so that the ball form is already nearly exact in them, and
// their partials' balls would only add width. Measured: docs/performance.md.
constexpr unsigned kCentred = (1u << kQ1) | (1u << kQ2) | (1u << kM1) | (1u << kM2p) | (1u << kL1) | (1u << kL2);

/// The box's name for messages (every dimension that is not a point).
std::string Describe(const Box& b) {
  std::string s;
  for (int d = 0; d < kDims; ++d) {
    if (d >= kM1 && b.lo[d] == b.hi[d]) continue;
    if (!s.empty()) s += ", ";
    s += std::string(kDimNames[d]) + " in " + Show({b.lo[d], b.hi[d]});
  }
  return s;
}

/// Enclosure of sign(v) over [lo, hi] exactly (a ball of [0, w] may reach below 0 by its
/// radius' rounding; the interval itself says the sign is 0 or 1 there).
Ball SignOfInterval(double lo, double hi) {
  if (lo > 0.0) return Ball(1.0);
  if (hi < 0.0) return Ball(-1.0);
  if (lo == 0.0 && hi == 0.0) return Ball(0.0);
  if (lo >= 0.0) return Ball::FromInterval(0.0, 1.0);
  if (hi <= 0.0) return Ball::FromInterval(-1.0, 0.0);
  return Ball::FromInterval(-1.0, 1.0);
}

class DriftSearcher {
 public:
  DriftSearcher(const TwoLinkParameterBox& params, const StateBox& state, const EnclosureOptions& options,
                const DriftSearch& search)
      : params_(params), options_(options), search_(search) {
    Box& r = root_;
    for (int i = 0; i < 2; ++i) {
      r.lo[kQ1 + i] = state.q[i].lo, r.hi[kQ1 + i] = state.q[i].hi;
      r.lo[kQd1 + i] = state.qd[i].lo, r.hi[kQd1 + i] = state.qd[i].hi;
    }
    auto set = [&r](int d, const Interval& v) { r.lo[d] = v.lo, r.hi[d] = v.hi; };
    set(kM1, params.m1);
    // m2' = m2 + payload, its ends rounded outward.
    r.lo[kM2p] = (Ball(params.m2.lo) + Ball(params.payload.lo)).Lower();
    r.hi[kM2p] = (Ball(params.m2.hi) + Ball(params.payload.hi)).Upper();
    set(kL1, params.l1);
    set(kL2, params.l2);
    for (int i = 0; i < 2; ++i) {
      set(kB1 + i, params.viscous[i]);
      set(kA1 + i, params.amplitude[i]);
      set(kW1 + i, params.frequency[i]);
      set(kF1 + i, params.coulomb[i]);
    }
    // F + d is odd in the state: sin, tanh and sign are odd, cos and sin^2 even, so
    // c, g, tau_c, tau_d change sign with (q, qd) and G does not. On a box symmetric about 0
    // the half qd1 >= 0 holds every value of |F + d| and |F_i + d_i|.
    bool symmetric = true;
    for (int d = kQ1; d <= kQd2; ++d) symmetric = symmetric && r.lo[d] == -r.hi[d];
    if (symmetric && r.hi[kQd1] > 0.0) r.lo[kQd1] = 0.0;
    // Dimensions that may be split: the state's; the parameters' as chosen, and only those
    // that act (the coefficients of an unselected uncertainty term multiply nothing).
    const bool tau_c = HasTauC(params.uncertainty), tau_d = HasTauD(params.uncertainty);
    for (int d = 0; d < kDims; ++d) {
      bool on = d < kM1;
      if (d >= kM1 && d <= kL2) on = search.parameter_splits != ParameterSplits::kNone;
      if (d >= kB1 && d <= kW2) on = search.parameter_splits == ParameterSplits::kAll && tau_c;
      if (d >= kF1) on = search.parameter_splits == ParameterSplits::kAll && tau_d;
      acts_[d] = (d < kB1) || (d <= kW2 ? tau_c : tau_d);
      splittable_[d] = on && r.hi[d] > r.lo[d];
      initial_width_[d] = r.hi[d] - r.lo[d];
    }
    base_ = BallParams(params);
    base_.drift_only = true;
    base_.m2 = B(r.lo[kM2p], r.hi[kM2p]);  // m2 + payload as one interval
    base_.payload = Ball(0.0);
  }

  DriftBound Run() {
    DriftBound out;
    out.witness << Mid(kQ1), Mid(kQd1), Mid(kQ2), Mid(kQd2);  // |F + d| >= 0 = lower there
    Node root{root_, Evaluate(root_)};
    ++boxes_;
    PointBound(root_, &out);
    Push(root);
    while (true) {
      const double upper = CurrentUpper(out.lower);
      if (std::isfinite(upper) && upper - out.lower <= options_.relative_gap * upper) {
        out.converged = true;
        break;
      }
      if (heap_.empty()) break;
      {
        // The budget is never exceeded: stop before a step that could evaluate past it.
        const Node& top = pool_[heap_.front().second];
        if (boxes_ + StepCost(top) > options_.max_boxes) {
          if (top.bound.failure != Failure::kNone) Fail(top, "not resolved by splitting within max_boxes");
          break;
        }
      }
      Node node = Pop();
      if (node.bound.failure == Failure::kNone) PointBound(node.box, &out);
      if (GradientDue(node)) {
        node.monotonicity_tested = true;
        Bound mv;
        mv.upper = mv.comp[0] = mv.comp[1] = INFINITY;
        const bool collapsed = CollapseMonotone(&node.box, &mv);
        ++boxes_;
        if (collapsed) {
          // The supremum of |F + d| lies on the face kept; the components' bounds over the
          // part given up stay in the result through the box's bounds before the collapse.
          Retire(Bound{0.0, {node.bound.comp[0], node.bound.comp[1]}, Failure::kNone}, &pruned_);
          const Bound b = Evaluate(node.box);
          ++boxes_;
          node.bound.upper = std::min(node.bound.upper, b.upper);
          for (int i = 0; i < 2; ++i) node.bound.comp[i] = std::min(node.bound.comp[i], b.comp[i]);
          // (the split scores stay: the collapsed dimensions drop out of them)
        }
        const bool tighter = mv.upper < node.bound.upper;
        node.bound.upper = std::min(node.bound.upper, mv.upper);
        for (int i = 0; i < 2; ++i) node.bound.comp[i] = std::min(node.bound.comp[i], mv.comp[i]);
        if (collapsed || tighter) {
          if (node.bound.upper <= out.lower)
            Retire(node.bound, &pruned_);
          else
            Push(node);
          continue;
        }
      }
      Node kids[2];
      if (!Split(node, kids)) {
        if (node.bound.failure != Failure::kNone) Fail(node, "a box too small to split");
        Retire(node.bound, &final_);  // a point box (to the last bit): nothing left to split
        continue;
      }
      for (Node& k : kids) {
        // A sub-box's bound is also bounded by its parent's (ball arithmetic is not inclusion
        // isotone to the last bit): the upper bound never grows as the search goes on.
        k.bound.upper = std::min(k.bound.upper, node.bound.upper);
        for (int i = 0; i < 2; ++i) k.bound.comp[i] = std::min(k.bound.comp[i], node.bound.comp[i]);
        if (k.bound.upper <= out.lower)
          Retire(k.bound, &pruned_);  // cannot hold the supremum; its components still count
        else
          Push(k);
      }
    }
    out.upper = CurrentUpper(out.lower);
    for (int i = 0; i < 2; ++i) {
      double c = std::max(pruned_.comp[i], final_.comp[i]);
      for (const auto& h : heap_) c = std::max(c, pool_[h.second].bound.comp[i]);
      out.component_upper[i] = c;
    }
    out.boxes = boxes_;
    return out;
  }

 private:
  using Entry = std::pair<double, int>;  // (upper bound, pool index)

  double Mid(int d) const { return 0.5 * (root_.lo[d] + root_.hi[d]); }

  // The heap orders by bound, then by pool index (deterministic on ties).
  static bool Less(const Entry& a, const Entry& b) { return a.first != b.first ? a.first < b.first : a.second > b.second; }

  void Push(const Node& n) {
    int id;
    if (!free_.empty()) {
      id = free_.back();
      free_.pop_back();
      pool_[id] = n;
    } else {
      id = static_cast<int>(pool_.size());
      pool_.push_back(n);
    }
    heap_.emplace_back(n.bound.upper, id);
    std::push_heap(heap_.begin(), heap_.end(), Less);
  }

  Node Pop() {
    std::pop_heap(heap_.begin(), heap_.end(), Less);
    const int id = heap_.back().second;
    heap_.pop_back();
    free_.push_back(id);
    return pool_[id];
  }

  static void Retire(const Bound& b, Bound* into) {
    into->upper = std::max(into->upper, b.upper);
    for (int i = 0; i < 2; ++i) into->comp[i] = std::max(into->comp[i], b.comp[i]);
  }

  double CurrentUpper(double lower) const {
    double u = std::max({lower, pruned_.upper, final_.upper});
    if (!heap_.empty()) u = std::max(u, heap_.front().first);
    return u;
  }

  TwoLinkParams<Ball> BallParamsOf(const Box& b) const {
    TwoLinkParams<Ball> p = base_;
    // base_ holds the root box's balls: an interval not split yet keeps its ball.
    auto set = [&](Ball* x, int d) {
      if (b.lo[d] == b.hi[d])
        *x = Ball(b.lo[d]);
      else if (b.lo[d] != root_.lo[d] || b.hi[d] != root_.hi[d])
        *x = B(b.lo[d], b.hi[d]);
    };
    set(&p.m1, kM1);
    set(&p.m2, kM2p);
    set(&p.l1, kL1);
    set(&p.l2, kL2);
    for (int i = 0; i < 2; ++i) {
      set(&p.viscous[i], kB1 + i);
      set(&p.amplitude[i], kA1 + i);
      set(&p.frequency[i], kW1 + i);
      set(&p.coulomb[i], kF1 + i);
    }
    return p;
  }

  /// The rigorous bound over a box.
  Bound Evaluate(const Box& b) const {
    const TwoLinkParams<Ball> p = BallParamsOf(b);
    const Ball q[2] = {B(b.lo[kQ1], b.hi[kQ1]), B(b.lo[kQ2], b.hi[kQ2])};
    const Ball sign[2] = {SignOfInterval(b.lo[kQd1], b.hi[kQd1]), SignOfInterval(b.lo[kQd2], b.hi[kQd2])};
    const Ball qd[2] = {B(b.lo[kQd1], b.hi[kQd1]), B(b.lo[kQd2], b.hi[kQd2])};
    TwoLinkTerms<Ball> t;
    EvaluateTerms(p, q, qd, &t, sign);
    const Ball& det = t.det;
    const Ball* drift = t.drift;
    Bound out;
    if (!det.IsFinite() || det.ContainsZero())
      out.failure = Failure::kDeterminant;
    else if (!drift[0].IsFinite() || !drift[1].IsFinite())
      out.failure = Failure::kDrift;
    if (out.failure != Failure::kNone) {
      // Not yet an error: a wide box's balls may hold 0 where the determinant does not; the
      // box goes first in the queue and is split (Fail() when it cannot be).
      out.upper = out.comp[0] = out.comp[1] = INFINITY;
      return out;
    }
    for (int i = 0; i < 2; ++i) out.comp[i] = drift[i].MaxAbs();
    out.upper = Sqrt(Sqr(Ball(out.comp[0])) + Sqr(Ball(out.comp[1]))).Upper();
    if (search_.centered_q && (b.hi[kQ1] > b.lo[kQ1] || b.hi[kQ2] > b.lo[kQ2])) CenteredInQ(b, &out);
    return out;
  }

  /// The form centred in the angles (Hansen and Walster, sec. 6.1, on two of the variables):
  /// for x in the box, F_i + d_i(x) lies in its ball over the box with q at the box's
  /// midpoint c_q plus sum_{j = q1, q2} (its partial along q_j enclosed over the box)
  /// (q_j - c_j); the same for |F + d|^2. The angles' ball form has a large excess here
  /// (a_i sin(w_i q_i), sin(q1 - q2), sin q_i and cos q_i pull against each other, so the
  /// sum of the terms' ranges is tens of times the range of the sum); the centred form's
  /// excess shrinks with the square of the angles' widths. Tightens `out` where smaller.
  void CenteredInQ(const Box& b, Bound* out) const {
    using G2 = fzlmi::internal::BallGradient<2>;
    int slot[kDims];
    std::fill(slot, slot + kDims, -1);
    slot[kQ1] = 0, slot[kQ2] = 1;
    TwoLinkTerms<G2> g;
    GradientTerms(b, slot, &g);
    Box c = b;
    const double cq[2] = {0.5 * (b.lo[kQ1] + b.hi[kQ1]), 0.5 * (b.lo[kQ2] + b.hi[kQ2])};
    c.lo[kQ1] = c.hi[kQ1] = cq[0];
    c.lo[kQ2] = c.hi[kQ2] = cq[1];
    const TwoLinkParams<Ball> p = BallParamsOf(c);
    const Ball q[2] = {Ball(cq[0]), Ball(cq[1])};
    const Ball qd[2] = {B(b.lo[kQd1], b.hi[kQd1]), B(b.lo[kQd2], b.hi[kQd2])};
    const Ball sign[2] = {SignOfInterval(b.lo[kQd1], b.hi[kQd1]), SignOfInterval(b.lo[kQd2], b.hi[kQd2])};
    TwoLinkTerms<Ball> t;
    EvaluateTerms(p, q, qd, &t, sign);
    const Ball dq[2] = {B(b.lo[kQ1] - cq[0], b.hi[kQ1] - cq[0]), B(b.lo[kQ2] - cq[1], b.hi[kQ2] - cq[1])};
    Ball f[2];
    for (int i = 0; i < 2; ++i) {
      f[i] = t.drift[i] + g.drift[i].d[0] * dq[0] + g.drift[i].d[1] * dq[1];
      if (f[i].IsFinite()) out->comp[i] = std::min(out->comp[i], f[i].MaxAbs());
    }
    Ball n2 = Sqr(t.drift[0]) + Sqr(t.drift[1]);
    for (int j = 0; j < 2; ++j) n2 += 2.0 * (g.drift[0].v * g.drift[0].d[j] + g.drift[1].v * g.drift[1].d[j]) * dq[j];
    double upper = Sqrt(Sqr(Ball(out->comp[0])) + Sqr(Ball(out->comp[1]))).Upper();
    if (n2.IsFinite()) upper = std::min(upper, Sqrt(n2).Upper());
    out->upper = std::min(out->upper, upper);
  }

  /// The terms over box b with partial derivatives along the dimensions d with slot[d] >= 0
  /// (partial number slot[d]); the others enter as constants (balls).
  template <int K>
  void GradientTerms(const Box& b, const int slot[kDims], TwoLinkTerms<fzlmi::internal::BallGradient<K>>* t) const {
    using G = fzlmi::internal::BallGradient<K>;
    const TwoLinkParams<Ball> balls = BallParamsOf(b);  // the root's balls where not split
    const Ball* of[kDims] = {nullptr, nullptr, nullptr, nullptr, &balls.m1, &balls.m2, &balls.l1, &balls.l2,
                             &balls.viscous[0], &balls.viscous[1], &balls.amplitude[0], &balls.amplitude[1],
                             &balls.frequency[0], &balls.frequency[1], &balls.coulomb[0], &balls.coulomb[1]};
    auto var = [&](int d) {
      const Ball x = of[d] ? *of[d] : B(b.lo[d], b.hi[d]);
      return slot[d] >= 0 ? G::Variable(x, slot[d]) : G(x);
    };
    TwoLinkParams<G> p;
    p.drift_only = true;
    p.variant = params_.variant;
    p.uncertainty = params_.uncertainty;
    p.gravity = params_.gravity;
    p.sign_smoothing = params_.sign_smoothing;
    p.m1 = var(kM1), p.m2 = var(kM2p), p.l1 = var(kL1), p.l2 = var(kL2), p.payload = G(0.0);
    for (int i = 0; i < 2; ++i) {
      p.viscous[i] = var(kB1 + i), p.amplitude[i] = var(kA1 + i);
      p.frequency[i] = var(kW1 + i), p.coulomb[i] = var(kF1 + i);
    }
    const G q[2] = {var(kQ1), var(kQ2)}, qd[2] = {var(kQd1), var(kQd2)};
    G sign[2];
    for (int i = 0; i < 2; ++i) {
      const int d = kQd1 + i;
      sign[i] = G(SignOfInterval(b.lo[d], b.hi[d]));
      if (!sign[i].v.IsExact() && slot[d] >= 0) {  // the jump at qd_i = 0 has no derivative
        sign[i].mask = 1u << slot[d];
        sign[i].d[slot[d]] = Ball::FromInterval(NAN, NAN);
      }
    }
    EvaluateTerms(p, q, qd, t, sign);
  }

  /// The monotonicity test (Hansen and Walster, sec. 12.4) on |F + d|^2: where its partial
  /// derivative along a dimension, 2 sum_i (F_i + d_i) d(F_i + d_i)/dx_j enclosed over the
  /// whole box, has one sign, the supremum over the box is on the face at that end, and the
  /// box is replaced by the face (for every dimension so found: each face is inside the box
  /// the derivatives were enclosed over). True when a dimension collapsed. One evaluation.
  bool CollapseMonotone(Box* b, Bound* mean_value) {
    int slot[kDims];
    for (int d = 0; d < kDims; ++d) slot[d] = b->hi[d] > b->lo[d] ? d : -1;
    TwoLinkTerms<Grad> t;
    GradientTerms(*b, slot, &t);
    if (!t.det.v.IsFinite() || t.det.v.ContainsZero()) return false;
    bool any = false;
    const unsigned mask = t.drift[0].mask | t.drift[1].mask;
    fzlmi::internal::ForEachBit(mask, [&](int d) {
      if (!(b->hi[d] > b->lo[d]) || !acts_[d]) return;
      const Ball h = t.drift[0].v * t.drift[0].d[d] + t.drift[1].v * t.drift[1].d[d];
      if (!h.IsFinite()) return;
      if (h.Lower() > 0.0) {
        b->lo[d] = b->hi[d];
        any = true;
      } else if (h.Upper() < 0.0) {
        b->hi[d] = b->lo[d];
        any = true;
      }
    });
    MeanValueBound(*b, t.drift, kCentred, mean_value);
    return any;
  }

  /// The mean value form over the face `b` of the box the partials `drift` were enclosed over
  /// (Hansen and Walster, sec. 6.1), centred in the dimensions of `centred` (a mask): each
  /// F_i + d_i lies in its ball over b with those dimensions at b's midpoint c, plus
  /// sum_{j centred} (its partial along j) (b_j - c_j); the centred dimensions' excess then
  /// shrinks with the square of their widths, where the plain ball form's shrinks with the
  /// width. The norm by the same form of |F + d|^2 itself, whose gradient
  /// 2 sum_i (F_i + d_i) grad(F_i + d_i) nearly vanishes near an interior maximum (the
  /// components' forms combined would keep a first-order excess there). One evaluation.
  void MeanValueBound(const Box& b, const Grad drift[2], unsigned centred, Bound* out) const {
    Box cb = b;
    double c[kDims];
    for (int d = 0; d < kDims; ++d) {
      c[d] = std::clamp(0.5 * (b.lo[d] + b.hi[d]), b.lo[d], b.hi[d]);
      if (centred >> d & 1u) cb.lo[d] = cb.hi[d] = c[d];
    }
    const TwoLinkParams<Ball> p = BallParamsOf(cb);
    const Ball q[2] = {B(cb.lo[kQ1], cb.hi[kQ1]), B(cb.lo[kQ2], cb.hi[kQ2])};
    const Ball qd[2] = {B(cb.lo[kQd1], cb.hi[kQd1]), B(cb.lo[kQd2], cb.hi[kQd2])};
    // A centred velocity crossing 0 has unbounded partials (the jump of sign): the form
    // then gives nothing, whatever the sign at the midpoint.
    const Ball sign[2] = {SignOfInterval(cb.lo[kQd1], cb.hi[kQd1]), SignOfInterval(cb.lo[kQd2], cb.hi[kQd2])};
    TwoLinkTerms<Ball> t;
    EvaluateTerms(p, q, qd, &t, sign);
    const unsigned used = (drift[0].mask | drift[1].mask) & centred;
    for (int i = 0; i < 2; ++i) {
      Ball f = t.drift[i];
      fzlmi::internal::ForEachBit(used, [&](int d) {
        if (b.hi[d] > b.lo[d]) f += drift[i].d[d] * B(b.lo[d] - c[d], b.hi[d] - c[d]);
      });
      out->comp[i] = std::min(out->comp[i], f.IsFinite() ? f.MaxAbs() : INFINITY);
    }
    Ball g = Sqr(t.drift[0]) + Sqr(t.drift[1]);
    fzlmi::internal::ForEachBit(used, [&](int d) {
      if (!(b.hi[d] > b.lo[d])) return;
      const Ball h = 2.0 * (drift[0].v * drift[0].d[d] + drift[1].v * drift[1].d[d]);
      g += h * B(b.lo[d] - c[d], b.hi[d] - c[d]);
    });
    double upper = g.IsFinite() ? Sqrt(g).Upper() : INFINITY;
    if (std::isfinite(out->comp[0]) && std::isfinite(out->comp[1]))
      upper = std::min(upper, Sqrt(Sqr(Ball(out->comp[0])) + Sqr(Ball(out->comp[1]))).Upper());
    out->upper = std::min(out->upper, upper);
  }

  bool GradientDue(const Node& n) const {
    return search_.monotonicity && !n.monotonicity_tested && n.bound.failure == Failure::kNone &&
           n.depth >= search_.gradient_depth;
  }

  /// The most evaluations the next step on n may make (the monotonicity test and its
  /// re-evaluation, or a split with its trials or scores).
  int StepCost(const Node& n) const {
    if (GradientDue(n)) return 2;
    if (search_.split == SplitRule::kWidestRelative || n.bound.failure != Failure::kNone) return 2;
    int wide = 0;
    for (int d = 0; d < kDims; ++d) wide += splittable_[d] && n.box.hi[d] > n.box.lo[d];
    if (search_.split == SplitRule::kBestBound) return 2 * wide;
    return 2 + (n.age == 0 || n.age >= search_.rescore_every ? wide : 0);
  }

  /// The NumericalError of a box whose evaluation failed and cannot be resolved by splitting.
  [[noreturn]] void Fail(const Node& n, const char* why) const {
    const TwoLinkParams<Ball> p = BallParamsOf(n.box);
    const Ball q[2] = {B(n.box.lo[kQ1], n.box.hi[kQ1]), B(n.box.lo[kQ2], n.box.hi[kQ2])};
    TwoLinkTerms<Ball> t;
    EvaluateInertia(p, q, &t);
    const std::string where = Describe(n.box) + " (" + why + ")";
    CheckDeterminant(t.det, where);
    throw NumericalError("two-link enclosure: F + d over " + where + " is not finite");
  }

  /// |F + d| at a point in double (the parameter search's objective; not rigorous).
  double PointNorm(const double x[kDims]) const {
    TwoLinkParams<double> p;
    p.drift_only = true;
    p.variant = params_.variant;
    p.uncertainty = params_.uncertainty;
    p.gravity = params_.gravity;
    p.sign_smoothing = params_.sign_smoothing;
    p.m1 = x[kM1], p.m2 = x[kM2p], p.l1 = x[kL1], p.l2 = x[kL2], p.payload = 0.0;
    for (int i = 0; i < 2; ++i) {
      p.viscous[i] = x[kB1 + i], p.amplitude[i] = x[kA1 + i];
      p.frequency[i] = x[kW1 + i], p.coulomb[i] = x[kF1 + i];
    }
    const double q[2] = {x[kQ1], x[kQ2]}, qd[2] = {x[kQd1], x[kQd2]};
    TwoLinkTerms<double> t;
    EvaluateTerms(p, q, qd, &t);
    return std::hypot(t.drift[0], t.drift[1]);
  }

  /// A lower bound of the supremum: |F + d| at a point of the box, evaluated in balls at
  /// that point and rounded down. The point is the box's midpoint, improved (with
  /// parameter_ascent) by coordinate ascent over the ends of every interval that acts, in
  /// double: the supremum over a small box near the worst point is usually at a corner
  /// (|F + d| is convex in the linear coefficients and grows with |qd| through c), where
  /// the midpoint would lag behind by the box's half width times the slope.
  void PointBound(const Box& b, DriftBound* out) {
    double x[kDims];
    for (int d = 0; d < kDims; ++d) x[d] = std::clamp(0.5 * (b.lo[d] + b.hi[d]), b.lo[d], b.hi[d]);
    if (search_.parameter_ascent) {
      double best = PointNorm(x);
      // A box whose midpoint is far below the best point found is there for its width, not
      // for a better point: its ends rarely beat the bound, and the ascent costs 4 evaluations
      // per dimension.
      if (best < 0.8 * out->lower) return;
      for (int pass = 0; pass < 2; ++pass) {
        bool moved = false;
        for (int d = 0; d < kDims; ++d) {
          if (!acts_[d] || !(b.hi[d] > b.lo[d])) continue;
          const double keep = x[d];
          double best_v = keep;
          for (double v : {b.lo[d], b.hi[d]}) {
            if (v == keep) continue;
            x[d] = v;
            const double f = PointNorm(x);
            if (f > best) best = f, best_v = v, moved = true;
          }
          x[d] = best_v;
        }
        if (!moved) break;
      }
      if (!(best > out->lower)) return;  // (double estimate) cannot beat the bound we have
    }
    TwoLinkParams<Ball> p = base_;
    p.m1 = Ball(x[kM1]), p.m2 = Ball(x[kM2p]), p.l1 = Ball(x[kL1]), p.l2 = Ball(x[kL2]);
    for (int i = 0; i < 2; ++i) {
      p.viscous[i] = Ball(x[kB1 + i]), p.amplitude[i] = Ball(x[kA1 + i]);
      p.frequency[i] = Ball(x[kW1 + i]), p.coulomb[i] = Ball(x[kF1 + i]);
    }
    const Ball q[2] = {Ball(x[kQ1]), Ball(x[kQ2])}, qd[2] = {Ball(x[kQd1]), Ball(x[kQd2])};
    TwoLinkTerms<Ball> t;
    EvaluateTerms(p, q, qd, &t);
    const double v = Sqrt(Sqr(t.drift[0]) + Sqr(t.drift[1])).Lower();
    if (v > out->lower) {
      out->lower = v;
      out->witness << x[kQ1], x[kQd1], x[kQ2], x[kQd2];
    }
  }

  /// Halves along d; false when d cannot be split (its midpoint is one of its ends).
  static bool Halves(const Box& b, int d, Box* left, Box* right) {
    const double m = 0.5 * (b.lo[d] + b.hi[d]);
    if (!(m > b.lo[d] && m < b.hi[d])) return false;
    *left = b;
    *right = b;
    left->hi[d] = m;
    right->lo[d] = m;
    return true;
  }

  bool Split(const Node& n, Node kids[2]) {
    // A failed box has no bound to compare halves by: it is split where it is widest.
    if (search_.split == SplitRule::kWidestRelative || n.bound.failure != Failure::kNone) {
      int best = -1;
      double best_w = 0.0;
      for (int d = 0; d < kDims; ++d) {
        if (!splittable_[d]) continue;
        const double w = (n.box.hi[d] - n.box.lo[d]) / initial_width_[d];
        Box l, r;
        if (w > best_w && Halves(n.box, d, &l, &r)) best = d, best_w = w;
      }
      if (best < 0) return false;
      Halves(n.box, best, &kids[0].box, &kids[1].box);
      for (int k = 0; k < 2; ++k) kids[k].bound = Evaluate(kids[k].box), kids[k].age = 0, kids[k].depth = n.depth + 1;
      boxes_ += 2;
      return true;
    }
    if (search_.split == SplitRule::kScored) {
      float score[kDims];
      std::copy(n.score, n.score + kDims, score);
      int age = n.age;
      if (age == 0 || age >= search_.rescore_every) {
        for (int d = 0; d < kDims; ++d) {
          score[d] = -1.0f;
          Box l, r;
          if (!splittable_[d] || !Halves(n.box, d, &l, &r)) continue;
          Box c = n.box;
          c.lo[d] = c.hi[d] = 0.5 * (n.box.lo[d] + n.box.hi[d]);
          const Bound u = Evaluate(c);
          ++boxes_;
          score[d] = static_cast<float>(std::max(0.0, n.bound.upper - u.upper));
        }
        age = 0;
      }
      int best = -1;
      for (int d = 0; d < kDims; ++d) {
        if (score[d] < 0.0f) continue;
        Box l, r;
        if (!Halves(n.box, d, &l, &r)) continue;
        const bool wider = best >= 0 && (n.box.hi[d] - n.box.lo[d]) / initial_width_[d] >
                                            (n.box.hi[best] - n.box.lo[best]) / initial_width_[best];
        if (best < 0 || score[d] > score[best] || (score[d] == score[best] && wider)) best = d;
      }
      if (best < 0) return false;
      Halves(n.box, best, &kids[0].box, &kids[1].box);
      score[best] *= 0.5f;
      for (int k = 0; k < 2; ++k) {
        kids[k].bound = Evaluate(kids[k].box);
        std::copy(score, score + kDims, kids[k].score);
        kids[k].age = age + 1;
        kids[k].monotonicity_tested = false;
        kids[k].depth = n.depth + 1;
      }
      boxes_ += 2;
      return true;
    }
    bool any = false;
    double best_score = 0.0, best_sum = 0.0;
    for (int d = 0; d < kDims; ++d) {
      if (!splittable_[d]) continue;
      Node c[2];
      if (!Halves(n.box, d, &c[0].box, &c[1].box)) continue;
      for (int k = 0; k < 2; ++k) c[k].bound = Evaluate(c[k].box);
      boxes_ += 2;
      const double score = std::max(c[0].bound.upper, c[1].bound.upper);
      const double sum = c[0].bound.upper + c[1].bound.upper;
      if (!any || score < best_score || (score == best_score && sum < best_sum)) {
        any = true;
        best_score = score, best_sum = sum;
        kids[0] = c[0];
        kids[1] = c[1];
        kids[0].depth = kids[1].depth = n.depth + 1;
      }
    }
    return any;
  }

  const TwoLinkParameterBox& params_;
  const EnclosureOptions& options_;
  const DriftSearch search_;
  Box root_;
  bool splittable_[kDims];
  bool acts_[kDims];
  double initial_width_[kDims];
  TwoLinkParams<Ball> base_;
  std::vector<Node> pool_;
  std::vector<int> free_;
  std::vector<Entry> heap_;
  Bound pruned_, final_;
  int boxes_ = 0;
};

}  // namespace

DriftBound EncloseDriftNormWith(const TwoLinkParameterBox& params, const StateBox& box, const EnclosureOptions& options,
                                const DriftSearch& search) {
  Validate(params, options);
  ValidateInterval(box.q[0], "q1 box");
  ValidateInterval(box.q[1], "q2 box");
  ValidateInterval(box.qd[0], "qd1 box");
  ValidateInterval(box.qd[1], "qd2 box");
  DriftSearcher searcher(params, box, options, search);
  return searcher.Run();
}

}  // namespace internal

std::vector<InputMatrixCell> CellEnclosures(const TwoLinkParameterBox& params, const Interval q_box[2],
                                            const EnclosureOptions& options) {
  return internal::CellEnclosuresWith(params, q_box, options, internal::CellMethod{});
}

void HullOfCells(const std::vector<InputMatrixCell>& cells, Interval G[2][2]) {
  if (cells.empty()) throw InputError("two-link enclosure: HullOfCells of no cells");
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      G[i][j] = cells[0].G[i][j];
      for (const auto& c : cells) {
        G[i][j].lo = std::min(G[i][j].lo, c.G[i][j].lo);
        G[i][j].hi = std::max(G[i][j].hi, c.G[i][j].hi);
      }
    }
}

DriftBound EncloseDriftNorm(const TwoLinkParameterBox& params, const StateBox& box, const EnclosureOptions& options) {
  return internal::EncloseDriftNormWith(params, box, options, internal::DriftSearch{});
}

}  // namespace fzlmi::robot
