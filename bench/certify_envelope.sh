#!/usr/bin/env bash
# The issue's speed target for envelope certificates (certifying the shipped example,
# enclosures included, in at most 10 s on 2 cores) and the figures of docs/performance.md
# ("Envelope certificates"): runs `fzlmi certify CONFIG` REPEAT times end to end (config,
# enclosures, the alpha searches of both ellipsoids, the rigorous verification, the physical
# margins, certificate.json and report.md), with and without the margins, and prints the
# median wall time, the CPU time of that run and the certificate's headline numbers.
#
#   bench/certify_envelope.sh [CONFIG]   (default: data/two_link_certified.yaml)
#   REPEAT=N (default 3), FZLMI=path/to/fzlmi
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
config=${1:-$here/data/two_link_certified.yaml}
fzlmi=${FZLMI:-$here/build/fzlmi}
repeat=${REPEAT:-3}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "machine: $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p'), load $(cut -d' ' -f1-3 /proc/loadavg); fzlmi $(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo '?')"
echo
echo "| run | verdict | LMI solves | median wall (s) | CPU of that run (s) | runs |"
echo "|---|---|---|---|---|---|"
for mode in margins no-margins; do
  flags=()
  [ "$mode" = no-margins ] && flags=(--no-margins)
  rows=()
  for ((k = 0; k < repeat; ++k)); do
    rm -rf "$out/c"
    t=$( { /usr/bin/time -f "%e %U %S" "$fzlmi" certify "$config" "${flags[@]}" --out "$out/c" >/dev/null || true; } 2>&1 | tail -1)
    rows+=("$t")
  done
  median=$(printf '%s\n' "${rows[@]}" | sort -n | sed -n "$(( (repeat + 1) / 2 ))p")
  verdict=$(sed -n 's/^  "status": "\(.*\)",$/\1/p' "$out/c/certificate.json")
  solves=$(sed -n 's/^  "lmi_solves": \([0-9]*\),*$/\1/p' "$out/c/certificate.json")
  read -r wall user sys <<<"$median"
  echo "| $mode | $verdict | $solves | $wall | $user user + $sys sys | $repeat |"
done
echo
"$fzlmi" certify "$config" --out "$out/c" | head -1
