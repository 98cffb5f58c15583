#!/usr/bin/env bash
# The measurements behind docs/isolation.md: reading 3 (the kappa counting rule) on every
# isolation table, and the variants tried on table 4.7's marginal row (2.5e-4 deg/s). Not a
# test: it prints what it measured and judges nothing. About 35 minutes on 2 cores.
#   scripts/isolation-study.sh [BUILD_DIR] [OUT_DIR]
# BUILD_DIR: a build with fdi-montecarlo (default build/ci, from scripts/run-tests.sh).
# OUT_DIR: the config copies, and each table's CSV and comparison log (default
#          build/isolation-study).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build/ci}
out=${2:-$root/build/isolation-study}
mc="$build/bin/fdi-montecarlo"
[ -x "$mc" ] || { echo "isolation-study: no $mc; build first (bash scripts/run-tests.sh)" >&2; exit 2; }
mkdir -p "$out"
sensors="$root/configs/sensors"
die() { echo "isolation-study: $*" >&2; exit 1; }

# Copies of the shipped files, with absolute sensor paths and one value changed.
group_copy() {  # GROUP TAG SED-EXPRESSION -> $out/GROUP_TAG.yaml
  sed -e "s#\.\./sensors#$sensors#" -e "$3" "$root/configs/groups/$1.yaml" >"$out/$1_$2.yaml"
}
sensor_variant() {  # TAG SED-EXPRESSION: the main sensor with one value changed, and the groups on it
  sed "$2" "$sensors/main_eg1300.yaml" >"$out/main_$1.yaml"
  if cmp -s "$out/main_$1.yaml" "$sensors/main_eg1300.yaml"; then die "variant $1 changed nothing"; fi
  for g in four_main five_main five_principal; do group_copy "$g" "$1" "s#model: .*main_eg1300.yaml#model: $out/main_$1.yaml#"; done
}
outside() { sed -n 's/^[0-9]* rows, \([0-9]*\) unexplained.*/\1/p' "$1"; }  # "N rows, M unexplained" -> M
run() {  # TABLE GROUPFILE TAG [extra args]: runs the table, prints its rows outside
  local t=$1 g=$2 tag=$3
  shift 3
  "$mc" reproduce "$t" --runs 300 --seed 1 --group "$g" --out "$out/${tag}_$t.csv" "$@" 2>"$out/${tag}_$t.log" >/dev/null
  outside "$out/${tag}_$t.log"
}
row47() {  # GROUPFILE [extra args]: table 4.7's 2.5e-4 row
  "$mc" reproduce 4.7 --runs 300 --seed 1 --group "$@" --out /dev/null 2>&1 | grep "^step=0.00025" | sed 's/^/  /'
}
detection_outside() {  # TAG TABLES...: rows outside per detection table, on the TAG group copies ($extra: more args)
  local tag=$1 line="" tot=0 t g m
  shift
  for t in "$@"; do
    case $t in 4.1 | A.[1-8]) g=four_main ;; *) g=five_main ;; esac
    m=$(run "$t" "$out/${g}_$tag.yaml" "$tag" ${extra:-})
    line="$line $t:$m"
    tot=$((tot + m))
  done
  echo "  rows outside:$line (total $tot)"
}

# 1. The counting rule on every isolation table.
for g in aux_sensor aux_sensor_thesis_axis knn_cluster five_principal; do
  for rule in consecutive reset_on_tie; do
    group_copy "$g" "$rule" "s/kappa_count: consecutive.*/kappa_count: $rule/"
    grep -q "kappa_count: $rule" "$out/${g}_$rule.yaml" || die "$g.yaml sets no kappa_count"
  done
done
aux="4.3 4.4 A.9 A.10 A.11 A.12 A.13 A.14 A.15 A.16 A.17 A.18 A.19"
cluster="A.20 A.21 A.22 A.23 A.24 A.25 A.26 A.27 A.28 A.29 A.30 A.31 A.32 A.33 A.34 A.35"
printf '%-32s %12s %13s\n' "rows outside" consecutive reset_on_tie
for family in "aux_sensor:$aux" "aux_sensor_thesis_axis:$aux" "knn_cluster:$cluster" "five_principal:4.5 4.6 4.7 4.8 4.9"; do
  g=${family%%:*}
  tot_c=0
  tot_r=0
  for t in ${family#*:}; do
    c=$(run "$t" "$out/${g}_consecutive.yaml" "${g}_consecutive")
    r=$(run "$t" "$out/${g}_reset_on_tie.yaml" "${g}_reset_on_tie")
    printf '  %-30s %12s %13s\n' "$g $t" "$c" "$r"
    tot_c=$((tot_c + c))
    tot_r=$((tot_r + r))
  done
  printf '%-32s %12s %13s\n' "$g, total" "$tot_c" "$tot_r"
done
echo "table 4.7, 2.5e-4 deg/s, by seed (consecutive, then reset_on_tie):"
for s in 1 2 3 4 5 6 7; do
  for rule in consecutive reset_on_tie; do
    "$mc" reproduce 4.7 --runs 300 --seed "$s" --group "$out/five_principal_$rule.yaml" --out /dev/null 2>&1 |
      grep "^step=0.00025" | sed "s/^/  seed $s, $rule: /"
  done
done

# 2. Table 4.7's row under the other variants.
for f in 1.1 1.2 1.3 1.4 2; do
  n=$(awk -v f="$f" 'BEGIN { printf "%g", 0.01 * f }')
  sensor_variant "noise_x$f" "s/noise_sigma_deg_h: 0.01 /noise_sigma_deg_h: $n /"
  echo "white noise x$f:"
  row47 "$out/five_principal_noise_x$f.yaml"
done
echo "white noise x1.3, the detection and false-alarm tables:"
detection_outside noise_x1.3 4.1 A.1 A.2 A.3 A.4 A.5 A.6 A.7 A.8 4.2 A.36 A.37 A.38 A.39 A.40 A.41 A.42 A.43
sensor_variant bias_x1.5 "s/bias_initial_sigma_deg_h: 0.01 /bias_initial_sigma_deg_h: 0.015 /"
echo "turn-on bias x1.5:"
row47 "$out/five_principal_bias_x1.5.yaml"
detection_outside bias_x1.5 4.1 4.2 A.2 A.3 A.4 A.38 A.39
echo "w = eq. 4.1:"
row47 "$out/five_principal_consecutive.yaml" --trajectory thesis_eq_4_1
group_copy five_principal no_median "s/median_z_limit: 1.0/median_z_limit: 1e9/"
grep -q "median_z_limit: 1e9" "$out/five_principal_no_median.yaml" || die "five_principal.yaml has no median_z_limit: 1.0"
echo "no median filter (z_lim 1e9):"
row47 "$out/five_principal_no_median.yaml"
sensor_variant misalign "s/misalignment_sigma_mrad: 0 /misalignment_sigma_mrad: 0.0005 /"
echo "0.5 urad misalignment, w = eq. 4.1:"
row47 "$out/five_principal_misalign.yaml" --trajectory thesis_eq_4_1
"$mc" reproduce 4.6 --runs 300 --seed 1 --group "$out/five_principal_misalign.yaml" --trajectory thesis_eq_4_1 --out /dev/null 2>&1 |
  grep "^step=0.0003 " | sed 's/^/  4.6 /'
extra="--trajectory thesis_eq_4_1" detection_outside misalign A.1 A.2 A.3 A.4 A.36 A.37 A.38 A.39
for g in four_main five_main; do group_copy "$g" shipped "s/^//"; done
echo "w = eq. 4.1 alone, the same tables:"
extra="--trajectory thesis_eq_4_1" detection_outside shipped A.1 A.2 A.3 A.4 A.36 A.37 A.38 A.39
echo "isolation-study: done; logs and CSVs in $out"
