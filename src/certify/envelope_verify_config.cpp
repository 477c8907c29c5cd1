#include "fzlmi/certify/envelope_verify_config.hpp"

#include <set>
#include <string>

namespace fzlmi::certify {

EnvelopeVerifySettings ReadEnvelopeVerifySettings(const io::ConfigNode& root) {
  EnvelopeVerifySettings s;
  auto section = root.Find("verify");
  if (!section) return s;
  const io::ConfigNode& v = *section;
  if (!v.IsMap()) v.Fail("expected a map");
  const std::set<std::string> scaled = {"initial_state", "estimation_error", "set_point", "reference",
                                        "uncertainty_cases", "perturbation", "bounds", "diagnostic_stride"};
  const std::set<std::string> known = {"runs", "seed", "t_end", "dt", "tolerance", "reference_frequency",
                                       "amplitude_fraction"};
  for (const auto& k : v.Keys()) {
    if (scaled.count(k))
      v[k].Fail("not used for an envelope certificate: its runs are drawn from the certificate's envelope only "
                "(remove the key; docs/verification.md, \"Envelope certificates\")");
    if (!known.count(k)) {
      std::string list;
      for (const auto& a : known) list += (list.empty() ? "" : ", ") + a;
      v[k].Fail("unknown key (known here: " + list + ")");
    }
  }
  if (auto r = v.Find("runs")) {
    const long long runs = r->AsInteger();
    if (runs < 1 || runs > 100000000) r->Fail("must be in [1, 1e8]");
    s.runs = static_cast<int>(runs);
  }
  if (auto r = v.Find("seed")) {
    const long long seed = r->AsInteger();
    if (seed < 0) r->Fail("must be >= 0");
    s.seed = static_cast<std::uint64_t>(seed);
  }
  s.t_end = v.Positive("t_end", 0.0, /*strict=*/false);
  s.dt = v.Positive("dt", 0.0, /*strict=*/false);
  s.tolerance = v.Positive("tolerance", s.tolerance, /*strict=*/false);
  if (s.tolerance >= 1) v["tolerance"].Fail("must be < 1 (a relative tolerance)");
  auto range = [&](const char* key, double* lo, double* hi) {
    auto node = v.Find(key);
    if (!node) return;
    const Eigen::VectorXd r = node->AsVector(2);
    if (!(r(0) <= r(1))) node->Fail("expected [min, max] with min <= max");
    *lo = r(0);
    *hi = r(1);
  };
  auto& o = s.sampling;
  range("reference_frequency", &o.frequency_min, &o.frequency_max);
  if (!(o.frequency_min > 0)) v["reference_frequency"].Fail("frequencies must be > 0");
  range("amplitude_fraction", &o.amplitude_fraction_min, &o.amplitude_fraction_max);
  if (!(o.amplitude_fraction_min > 0 && o.amplitude_fraction_max <= 1))
    v["amplitude_fraction"].Fail("must lie in (0, 1]");
  return s;
}

}  // namespace fzlmi::certify
