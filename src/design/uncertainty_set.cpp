#include "fzlmi/design/uncertainty_set.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "fzlmi/core/error.hpp"
#include "fzlmi/core/word_list.hpp"

namespace fzlmi::design {

const char* ToString(UncertaintyMode m) {
  switch (m) {
    case UncertaintyMode::kGrid: return "grid";
    case UncertaintyMode::kVertex: return "vertex";
    case UncertaintyMode::kRandom: return "random";
  }
  return "?";
}

UncertaintyMode ParseUncertaintyMode(const std::string& text, const std::string& what) {
  if (text == "grid") return UncertaintyMode::kGrid;
  if (text == "vertex") return UncertaintyMode::kVertex;
  throw InputError(what + ": " + fzlmi::internal::ExpectedWords({"grid", "vertex"}, text));
}

Eigen::MatrixXd ScaledLambda(const UncertaintyPoint& p, double s) { return s * p.H * p.d.asDiagonal(); }

Eigen::MatrixXd ScaledDelta(const UncertaintyPoint& p, double s) {
  const Eigen::VectorXd diag = p.g_star.cwiseProduct(p.d).array() - 1.0;
  return (s * diag).asDiagonal();
}

long long GridSpec::Size() const {
  if (kind == Kind::kHalton) return count;
  return static_cast<long long>(nd) * ne * ne * ndd * ndd;
}

namespace {

std::vector<long long> ParseInts(const std::string& body, const std::string& text) {
  std::vector<long long> out;
  std::stringstream ss(body);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty() || item.find_first_not_of("0123456789") != std::string::npos)
      throw InputError("grid '" + text + "': '" + item + "' is not a positive integer");
    if (item.size() > 9) throw InputError("grid '" + text + "': '" + item + "' is too large");
    const long long v = std::stoll(item);
    if (v < 1) throw InputError("grid '" + text + "': sizes must be >= 1");
    out.push_back(v);
  }
  return out;
}

}  // namespace

GridSpec ParseGridSpec(const std::string& text) {
  if (text == "S") return ParseGridSpec("paper:5,2,2");
  if (text == "M") return ParseGridSpec("paper:9,3,3");
  if (text == "L") return ParseGridSpec("paper:17,3,5");
  if (text == "XL") return ParseGridSpec("paper:33,3,10");
  const auto colon = text.find(':');
  if (colon == std::string::npos)
    throw InputError("grid '" + text + "': expected paper:ND,NE,NDD, halton:n,N or one of S, M, L, XL");
  const std::string kind = text.substr(0, colon);
  const std::vector<long long> v = ParseInts(text.substr(colon + 1), text);
  GridSpec g;
  constexpr long long kMaxPoints = 10'000'000;
  if (kind == "paper") {
    if (v.size() != 3) throw InputError("grid '" + text + "': paper grids take three sizes ND,NE,NDD");
    g.kind = GridSpec::Kind::kPaper;
    g.nd = static_cast<int>(v[0]);
    g.ne = static_cast<int>(v[1]);
    g.ndd = static_cast<int>(v[2]);
    g.text = "paper:" + std::to_string(g.nd) + "," + std::to_string(g.ne) + "," + std::to_string(g.ndd);
  } else if (kind == "halton") {
    if (v.size() != 2) throw InputError("grid '" + text + "': halton grids take two numbers n,N");
    if (v[0] > 64) throw InputError("grid '" + text + "': at most 64 joints");
    g.kind = GridSpec::Kind::kHalton;
    g.joints = static_cast<int>(v[0]);
    g.count = static_cast<int>(v[1]);
    g.text = "halton:" + std::to_string(g.joints) + "," + std::to_string(g.count);
  } else {
    throw InputError("grid '" + text + "': unknown kind '" + kind + "' (expected paper or halton)");
  }
  if (g.Size() > kMaxPoints) throw InputError("grid '" + text + "': more than 10^7 points");
  return g;
}

double RadicalInverse(long long k, int base) {
  double result = 0.0;
  double f = 1.0 / base;
  while (k > 0) {
    result += f * static_cast<double>(k % base);
    k /= base;
    f /= base;
  }
  return result;
}

std::vector<int> FirstPrimes(int count) {
  std::vector<int> primes;
  for (int c = 2; static_cast<int>(primes.size()) < count; ++c) {
    bool prime = true;
    for (int p : primes) {
      if (p * p > c) break;
      if (c % p == 0) {
        prime = false;
        break;
      }
    }
    if (prime) primes.push_back(c);
  }
  return primes;
}

std::vector<double> UniformGrid(double lo, double hi, int count) {
  std::vector<double> g(count);
  if (count == 1) {
    g[0] = 0.5 * (lo + hi);
    return g;
  }
  for (int i = 0; i < count; ++i) g[i] = lo + (hi - lo) * static_cast<double>(i) / (count - 1);
  g[count - 1] = hi;
  return g;
}

std::vector<Eigen::VectorXd> RegionGrid(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, int count) {
  const int n = static_cast<int>(lo.size());
  std::vector<std::vector<double>> axes(n);
  for (int i = 0; i < n; ++i) axes[i] = lo(i) == hi(i) ? std::vector<double>{lo(i)} : UniformGrid(lo(i), hi(i), count);
  std::vector<Eigen::VectorXd> out;
  std::vector<size_t> idx(n, 0);
  while (true) {
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) q(i) = axes[i][idx[i]];
    out.push_back(q);
    int j = n - 1;
    while (j >= 0 && ++idx[j] == axes[j].size()) idx[j--] = 0;
    if (j < 0) break;
  }
  return out;
}

namespace {

LambdaSet MakePaperGrid(const GridSpec& spec) {
  LambdaSet set;
  set.n = 2;
  set.mode = UncertaintyMode::kGrid;
  set.description = spec.text;
  set.coordinate_names = {"delta", "eps1", "eps2", "d1", "d2"};
  const double m1 = 1, m2 = 1, l1 = 1, l2 = 1;
  const auto deltas = UniformGrid(0.0, std::numbers::pi, spec.nd);
  const auto eps = UniformGrid(-0.1, 0.1, spec.ne);
  const auto ds = UniformGrid(1.0 / 2.5, 1.0 / 0.5, spec.ndd);
  set.points.reserve(static_cast<size_t>(spec.Size()));
  for (double delta : deltas) {
    const double M11 = (m1 + m2) * l1 * l1, M22 = m2 * l2 * l2, M12 = m2 * l1 * l2 * std::cos(delta);
    const double det = M11 * M22 - M12 * M12;
    const double g12 = -M12 / det, g11 = M22 / det, g22 = M11 / det;
    for (double e1 : eps)
      for (double e2 : eps)
        for (double d1 : ds)
          for (double d2 : ds) {
            UncertaintyPoint p;
            p.H.resize(2, 2);
            p.H << e1, g12, g12, e2;
            p.d = Eigen::Vector2d(d1, d2);
            p.g_star = Eigen::Vector2d(g11 - e1, g22 - e2);
            p.coords.resize(5);
            p.coords << delta, e1, e2, d1, d2;
            set.points.push_back(std::move(p));
          }
  }
  return set;
}

LambdaSet MakeHaltonGrid(const GridSpec& spec) {
  const int n = spec.joints;
  const int off = n * (n - 1) / 2;
  const int p_spec = off + 2 * n;
  const int p_all = p_spec + n;
  const std::vector<int> primes = FirstPrimes(p_all);
  const double h0 = n > 1 ? 1.0 / (n - 1) : 0.0;
  LambdaSet set;
  set.n = n;
  set.mode = UncertaintyMode::kGrid;
  set.description = spec.text;
  auto name = [](const char* stem, int a, int b = -1) {
    std::string s(stem);
    s += std::to_string(a);
    if (b >= 0) {
      s += ',';
      s += std::to_string(b);
    }
    return s;
  };
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) set.coordinate_names.push_back(name("H", i + 1, j + 1));
  for (int i = 0; i < n; ++i) set.coordinate_names.push_back(name("eps", i + 1));
  for (int i = 0; i < n; ++i) set.coordinate_names.push_back(name("d", i + 1));
  for (int i = 0; i < n; ++i) set.coordinate_names.push_back(name("gstar", i + 1));
  set.points.reserve(spec.count);
  for (long long k = 1; k <= spec.count; ++k) {
    Eigen::VectorXd u(p_all);
    for (int j = 0; j < p_all; ++j) u(j) = RadicalInverse(k, primes[j]);
    UncertaintyPoint p;
    p.H = Eigen::MatrixXd::Zero(n, n);
    p.d.resize(n);
    p.g_star.resize(n);
    Eigen::VectorXd c(p_all);
    int idx = 0;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j, ++idx) {
        c(idx) = -h0 + 2.0 * h0 * u(idx);
        p.H(i, j) = p.H(j, i) = c(idx);
      }
    for (int i = 0; i < n; ++i, ++idx) {
      c(idx) = -0.1 + 0.2 * u(idx);
      p.H(i, i) = c(idx);
    }
    for (int i = 0; i < n; ++i, ++idx) {
      c(idx) = 0.4 + 1.6 * u(idx);
      p.d(i) = c(idx);
    }
    for (int i = 0; i < n; ++i, ++idx) {
      c(idx) = 0.5 + 2.0 * u(idx);
      p.g_star(i) = c(idx);
    }
    p.coords = c;
    set.points.push_back(std::move(p));
  }
  return set;
}

}  // namespace

LambdaSet MakeSpecGrid(const GridSpec& spec) {
  return spec.kind == GridSpec::Kind::kPaper ? MakePaperGrid(spec) : MakeHaltonGrid(spec);
}

}  // namespace fzlmi::design
