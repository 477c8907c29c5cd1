#include "abs_max_search.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <sstream>

#include "fzlmi/core/error.hpp"

namespace fzlmi::design::internal {

using fzlmi::internal::Ball;

namespace {

struct Node {
  std::vector<double> lo, hi;
  double upper = 0.0;  // +inf when h is not finite on the box
  int id = 0;
};

struct Order {
  bool operator()(const Node& a, const Node& b) const { return a.upper != b.upper ? a.upper < b.upper : a.id > b.id; }
};

std::vector<Ball> Balls(const std::vector<double>& lo, const std::vector<double>& hi) {
  std::vector<Ball> x;
  x.reserve(lo.size());
  for (size_t d = 0; d < lo.size(); ++d) x.push_back(lo[d] == hi[d] ? Ball(lo[d]) : Ball::FromInterval(lo[d], hi[d]));
  return x;
}

std::string Describe(const Node& n, const std::vector<std::string>& names) {
  std::ostringstream os;
  os.precision(17);
  for (size_t d = 0; d < n.lo.size(); ++d) {
    if (d) os << ", ";
    os << (d < names.size() ? names[d] : "x" + std::to_string(d + 1)) << " in [" << n.lo[d] << ", " << n.hi[d] << "]";
  }
  return os.str();
}

}  // namespace

AbsMaxResult SupAbs(const std::vector<double>& lo, const std::vector<double>& hi, const BallFunction& h,
                    double relative_gap, int max_boxes, const std::vector<std::string>& dim_names,
                    const std::vector<std::vector<double>>& seeds) {
  if (lo.empty() || lo.size() != hi.size()) throw InputError("sup |h|: the box needs matching, non-empty ends");
  for (size_t d = 0; d < lo.size(); ++d)
    if (!(lo[d] <= hi[d]) || !std::isfinite(lo[d]) || !std::isfinite(hi[d]))
      throw InputError("sup |h|: dimension " + std::to_string(d + 1) + " is empty or not finite");
  if (!(relative_gap > 0.0 && relative_gap < 1.0) || max_boxes < 1)
    throw InputError("sup |h|: need 0 < relative_gap < 1 and max_boxes >= 1");
  const size_t dims = lo.size();
  std::vector<double> root_width(dims);
  for (size_t d = 0; d < dims; ++d) root_width[d] = hi[d] - lo[d];

  AbsMaxResult out;
  for (const auto& p : seeds) {
    if (p.size() != dims) throw InputError("sup |h|: a seed has the wrong dimension");
    std::vector<Ball> pt;
    pt.reserve(dims);
    for (size_t d = 0; d < dims; ++d) {
      if (!(lo[d] <= p[d] && p[d] <= hi[d])) throw InputError("sup |h|: a seed lies outside the box");
      pt.emplace_back(p[d]);
    }
    const Ball v = h(pt);
    const double low = v.IsFinite() ? std::max({0.0, v.Lower(), -v.Upper()}) : 0.0;
    if (v.IsFinite() && (low > out.lower || out.witness.empty())) {
      out.lower = low;
      out.witness = p;
    }
  }
  int next_id = 0;
  auto evaluate = [&](Node* n) {
    const Ball b = h(Balls(n->lo, n->hi));
    ++out.boxes;
    n->upper = b.IsFinite() ? b.MaxAbs() : INFINITY;
    n->id = next_id++;
    // The midpoint: a value attained, rounded down.
    std::vector<double> mid(dims);
    for (size_t d = 0; d < dims; ++d) mid[d] = n->lo[d] == n->hi[d] ? n->lo[d] : 0.5 * (n->lo[d] + n->hi[d]);
    std::vector<Ball> pt;
    pt.reserve(dims);
    for (double v : mid) pt.emplace_back(v);
    const Ball v = h(pt);
    if (v.IsFinite()) {
      const double low = std::max({0.0, v.Lower(), -v.Upper()});
      if (low > out.lower || out.witness.empty()) {
        out.lower = std::max(out.lower, low);
        out.witness = mid;
      }
    }
  };
  std::priority_queue<Node, std::vector<Node>, Order> heap;
  {
    Node root{lo, hi};
    evaluate(&root);
    heap.push(std::move(root));
  }
  while (true) {
    const Node& top = heap.top();
    const double upper = std::max(top.upper, out.upper);  // out.upper: boxes that cannot be split
    if (std::isfinite(upper) && upper - out.lower <= relative_gap * upper) {
      out.converged = true;
      break;
    }
    // Two evaluations per split: stop before a split that would pass the budget.
    if (out.boxes + 2 > max_boxes) {
      if (!std::isfinite(top.upper))
        throw NumericalError("sup |h|: not finite on a box not resolved within max_boxes: " + Describe(top, dim_names));
      break;
    }
    Node node = top;
    heap.pop();
    size_t split = dims;
    double best = 0.0;
    for (size_t d = 0; d < dims; ++d) {
      const double w = node.hi[d] - node.lo[d];
      if (w <= 0.0) continue;
      const double mid = 0.5 * (node.lo[d] + node.hi[d]);
      if (!(mid > node.lo[d] && mid < node.hi[d])) continue;  // a point to the last bit
      const double rel = w / root_width[d];
      if (rel > best) best = rel, split = d;
    }
    if (split == dims) {
      if (!std::isfinite(node.upper))
        throw NumericalError("sup |h|: not finite on a box too small to split: " + Describe(node, dim_names));
      // Nothing left to split: the box's bound is final.
      out.upper = std::max(out.upper, node.upper);
      if (heap.empty()) break;
      continue;
    }
    const double mid = 0.5 * (node.lo[split] + node.hi[split]);
    Node kids[2] = {node, node};
    kids[0].hi[split] = mid;
    kids[1].lo[split] = mid;
    for (Node& k : kids) {
      evaluate(&k);
      // A sub-box is bounded by its parent's bound too (ball arithmetic is not inclusion
      // isotone to the last bit): the bound never grows.
      k.upper = std::min(k.upper, node.upper);
      if (k.upper > out.lower) heap.push(std::move(k));
    }
    if (heap.empty()) break;
  }
  if (!heap.empty()) out.upper = std::max(out.upper, heap.top().upper);
  out.upper = std::max(out.upper, out.lower);
  return out;
}

}  // namespace fzlmi::design::internal
