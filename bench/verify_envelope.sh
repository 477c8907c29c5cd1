#!/usr/bin/env bash
# The envelope campaign of the shipped certified example (docs/verification.md, "Envelope
# certificates"): certify data/two_link_certified.yaml, then `fzlmi verify` its certificate over
# RUNS runs of the config's t_end (5 s) at its dt (1e-4, RK4), timed end to end (the check of
# the certificate against the config and the outputs included).
#
#   bench/verify_envelope.sh [RUNS] [JOBS]
#
# KEEP=DIR keeps the certificate and the outputs (DIR/cert, DIR/v). Prints the machine, the
# commands, wall and CPU times, and the verdict with the worst ratios observed / certified for
# |e| and |u| (the invariant bounds, for every t, and the ultimate ones at c(t)); the figures
# of docs/performance.md and docs/verification.md were made with it.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
runs=${1:-1000}
jobs=${2:-$(nproc)}
config=$here/data/two_link_certified.yaml
fzlmi=${FZLMI:-$here/build/fzlmi}
out=$(mktemp -d)
keep=${KEEP:-}
[ -n "$keep" ] && out=$keep && mkdir -p "$out" || trap 'rm -rf "$out"' EXIT
echo "machine: $(lscpu | grep 'Model name' | sed 's/.*: *//'), $(nproc) cores; load before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "fzlmi: $("$fzlmi" --version), commit $(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo '?')"
certify=("$fzlmi" certify "$config" --out "$out/cert" --no-plots)
echo "command: ${certify[*]}"
/usr/bin/time -f "certify: %e s wall, %U s user" "${certify[@]}" >/dev/null
cmd=("$fzlmi" verify "$out/cert/certificate.json" --config "$config" --runs "$runs" --jobs "$jobs" --out "$out/v" --no-plots --quiet)
echo "command: ${cmd[*]}"
start=$(date +%s.%N)
status=0
/usr/bin/time -f "cpu: %U s user, %S s system, max RSS %M kB" "${cmd[@]}" || status=$?
end=$(date +%s.%N)
wall=$(echo "$end - $start" | bc -l)
printf 'wall: %.1f s for %d runs (%.1f ms per run per core, %d jobs); exit status %d\n' \
  "$wall" "$runs" "$(echo "$wall * 1000 * $jobs / $runs" | bc -l)" "$jobs" "$status"
python3 - "$out/v/verify.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
o = j["observed"]
print(f"verdict: {j['verdict']} ({j['violations']} violating runs, {j['incomplete_runs']} incomplete) of {j['runs']}; "
      f"t_end {j['checked']['t_end']} s, dt {j['checked']['dt']} s, mode {j['checked']['mode']}")
inv, ult = j["certificate"]["invariant"], j["certificate"]["ultimate"]
print(f"|e|: max {o['e_max']:.4g}; worst ratio {o['e_ratio_invariant']:.4g} of the invariant bound {inv['e_bound']:.4g}, "
      f"{o['e_ratio_ultimate']:.4g} of the ultimate bound {ult['e_bound']:.4g} sqrt(c(t))")
print(f"|u|: max {o['u_max']:.4g}; worst ratio {o['u_ratio_invariant']:.4g} of the invariant bound {inv['u_bound']:.4g}, "
      f"{o['u_ratio_ultimate']:.4g} of the ultimate bound at c(t)")
print("worst: " + ", ".join(f"{k} {v['ratio']:.3g}" for k, v in j["worst"].items() if v["ratio"] is not None))
print(f"error model residual: {j['model_residual']['worst']:.3g} (run {j['model_residual']['run']})")
PY
