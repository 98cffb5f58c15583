#!/usr/bin/env bash
# Every number of docs/isolation.md, "How far table 4.7's row is": five_principal at table 4.7's
# settings across the eq. 3.7 threshold (seeds 1-5), the 2.5e-4 deg/s row with longer runs, and
# with phi 1 % lower. Not a test: it prints what it measured. About 20 s on 2 cores.
#   scripts/knife-edge.sh [BUILD_DIR] [OUT_DIR] > docs/results/five_principal_knife_edge.log
# BUILD_DIR: a build with fdi-montecarlo (default build/ci, from scripts/run-tests.sh).
# OUT_DIR: where the per-seed CSVs go (default docs/results).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build/ci}
out=${2:-$root/docs/results}
mc="$build/bin/fdi-montecarlo"
[ -x "$mc" ] || { echo "knife-edge: no $mc; build first (bash scripts/run-tests.sh)" >&2; exit 2; }
exp="$root/configs/experiments/five_principal_knife_edge.yaml"
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# a copy of the experiment file that still finds its group, with one more edit
experiment_copy() {  # NAME SED-EXPRESSION -> $tmp/NAME.yaml
  sed -e "s#group: \.\./groups/#group: $root/configs/groups/#" -e "$2" "$exp" >"$tmp/$1.yaml"
  if cmp -s "$tmp/$1.yaml" <(sed "s#group: \.\./groups/#group: $root/configs/groups/#" "$exp"); then
    echo "knife-edge: copy $1 changed nothing" >&2
    exit 1
  fi
}
# one row per magnitude: value, correct % [95 % CP], mean delay s, std s
rows() { awk -F, 'NR > 1 { printf "#   %-9s %6s %% [%s, %s]  delay %s s  std %s s\n", $5, $8, $9, $10, $15, $16 }' "$1"; }

echo "# five_principal across table 4.7's knife edge (scripts/knife-edge.sh), 300 runs per row"
for s in 1 2 3 4 5; do
  echo "# seed $s: fdi-montecarlo run --config configs/experiments/five_principal_knife_edge.yaml --seed $s"
  "$mc" run --config "$exp" --seed "$s" --quiet --out "$out/five_principal_knife_edge_seed$s.csv"
  rows "$out/five_principal_knife_edge_seed$s.csv"
done

echo "# 2.5e-4 deg/s only, seed 1, duration_s changed (onset stays at 20 s)"
for d in 60 120 220 520 1020; do
  experiment_copy "d$d" "s/duration_s: 60/duration_s: $d/; s/magnitude_deg_s: .*/magnitude_deg_s: [0.00025]/"
  "$mc" run --config "$tmp/d$d.yaml" --quiet --out "$tmp/d$d.csv"
  echo "# duration_s $d:"
  rows "$tmp/d$d.csv"
done

echo "# phi_deg_s 4.95e-4 (1 % lower), seed 1"
sed -e "s#\.\./sensors/#$root/configs/sensors/#" -e "s/phi_deg_s: 0.0005/phi_deg_s: 0.000495/" \
  "$root/configs/groups/five_principal.yaml" >"$tmp/five_principal_phi.yaml"
grep -q "phi_deg_s: 0.000495" "$tmp/five_principal_phi.yaml" || { echo "knife-edge: five_principal.yaml has no phi_deg_s: 0.0005" >&2; exit 1; }
experiment_copy phi "s#group: .*#group: $tmp/five_principal_phi.yaml#"
"$mc" run --config "$tmp/phi.yaml" --quiet --out "$tmp/phi.csv"
rows "$tmp/phi.csv"
