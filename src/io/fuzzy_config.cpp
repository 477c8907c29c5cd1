#include "fzlmi/io/fuzzy_config.hpp"

#include "fzlmi/core/error.hpp"

namespace fzlmi::io {

std::string VariableName(int v, int n) {
  std::string s(v < n ? "q" : "qd");  // (operator+ on a literal trips a false -Wrestrict in GCC 12)
  s += std::to_string(v < n ? v + 1 : v - n + 1);
  return s;
}

namespace {

fuzzy::GaussianPartition ReadPartition(const ConfigNode& node) {
  if (!node.IsMap()) node.Fail("expected a map with centers and widths");
  const ConfigNode cn = node["centers"];
  const ConfigNode wn = node["widths"];
  const Eigen::VectorXd c = cn.AsVector();
  if (c.size() == 0) cn.Fail("needs at least one centre");
  Eigen::VectorXd w = wn.AsVector();
  if (w.size() == 1 && c.size() > 1) w = Eigen::VectorXd::Constant(c.size(), w(0));  // one width for all
  if (w.size() != c.size()) wn.Fail("expected " + std::to_string(c.size()) + " widths (or one for all)");
  if (!(w.array() > 0.0).all()) wn.Fail("widths must be > 0");
  for (Eigen::Index k = 1; k < c.size(); ++k)
    if (!(c(k) > c(k - 1))) cn.Fail("centres must be strictly increasing");
  return fuzzy::GaussianPartition(c, w, node.path());
}

std::vector<std::vector<int>> ReadInputs(const ConfigNode& node, int n, bool positions_only) {
  if (!node.IsList()) node.Fail("expected a list of " + std::to_string(n) + " lists of variable names");
  const auto systems = node.Elements();
  if (static_cast<int>(systems.size()) != n) node.Fail("expected one list per joint (" + std::to_string(n) + ")");
  std::vector<std::vector<int>> out;
  for (const auto& s : systems) {
    if (!s.IsList() || s.Elements().empty()) s.Fail("expected a non-empty list of variable names");
    std::vector<int> in;
    for (const auto& e : s.Elements()) {
      const std::string name = e.AsString();
      int found = -1;
      for (int v = 0; v < 2 * n; ++v)
        if (VariableName(v, n) == name) found = v;
      if (found < 0) e.Fail("unknown variable '" + name + "' (use q1..q" + std::to_string(n) + ", qd1..qd" +
                            std::to_string(n) + ")");
      if (positions_only && found >= n) e.Fail("g_ii depends on the positions only (7): '" + name + "' is a velocity");
      for (int v : in)
        if (v == found) e.Fail("variable '" + name + "' listed twice");
      in.push_back(found);
    }
    out.push_back(in);
  }
  return out;
}

}  // namespace

fuzzy::FuzzyRuleBases::Options ReadFuzzyRuleBases(const std::optional<ConfigNode>& fuzzy, int n) {
  fuzzy::FuzzyRuleBases::Options o = fuzzy::DefaultRuleBases(n);
  if (!fuzzy) return o;
  const ConfigNode& f = *fuzzy;
  if (!f.IsMap()) f.Fail("expected a map");
  o.normalized = f.Bool("normalized", true);
  if (auto sets = f.Find("sets")) {
    if (!sets->IsMap()) sets->Fail("expected a map of variable (or position/velocity) -> {centers, widths}");
    if (auto p = sets->Find("position")) {
      const fuzzy::GaussianPartition g = ReadPartition(*p);
      for (int i = 0; i < n; ++i) o.partitions[i] = g;
    }
    if (auto p = sets->Find("velocity")) {
      const fuzzy::GaussianPartition g = ReadPartition(*p);
      for (int i = 0; i < n; ++i) o.partitions[n + i] = g;
    }
    for (int v = 0; v < 2 * n; ++v)
      if (auto p = sets->Find(VariableName(v, n))) o.partitions[v] = ReadPartition(*p);
  }
  if (auto in = f.Find("f_inputs")) o.f_inputs = ReadInputs(*in, n, false);
  if (auto in = f.Find("g_inputs")) o.g_inputs = ReadInputs(*in, n, true);
  std::string why;
  if (!o.IsValid(&why)) f.Fail(why);
  return o;
}

}  // namespace fzlmi::io
