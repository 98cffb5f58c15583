#!/usr/bin/env bash
# docs/isolation.md, "How far table 4.7's row is": at seed 1, 300 runs, table 4.7's 2.5e-4 deg/s
# row is below the thesis's interval, the thesis's 39 % lies in ours at 2.52e-4 deg/s (a 0.9 %
# shift), and there our mean delay is well under the thesis's 10.7 s. Fails if the model moves.
set -u
exe=$1
configs=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if ! "$exe" run --config "$configs/experiments/five_principal_knife_edge.yaml" --quiet --out "$tmp/k.csv" 2> "$tmp/err"; then
  echo "FAIL run: $(cat "$tmp/err")"; exit 1
fi
# columns: 5 swept_value, 8 correct %, 9 cp low, 10 cp high, 12 wrong %, 15 mean delay s
awk -F, 'NR > 1 {
    v = $5 + 0; pct = $8 + 0; lo = $9 + 0; hi = $10 + 0; wrong = $12 + 0; delay = $15 + 0
    printf "%s: %.2f %% [%.2f, %.2f], wrong %.2f %%, delay %.2f s\n", $5, pct, lo, hi, wrong, delay
    if (wrong != 0) { print "FAIL a wrong isolation at " $5; bad = 1 }
    if (v == 0.00025 && !(hi < 33.45)) { print "FAIL 2.5e-4 overlaps the thesis interval [33.45, 44.77]"; bad = 1 }
    if (v == 0.000252 && !(lo < 39 && hi > 39 && delay < 10.7 / 1.5)) { print "FAIL 2.52e-4"; bad = 1 }
    if (v == 0.000258 && !(pct > 75)) { print "FAIL 2.58e-4 under 75 %"; bad = 1 }
    if (prev != "" && pct < prev) { print "FAIL not rising with the magnitude at " $5; bad = 1 }
    prev = pct; n++
  }
  END { if (n != 5) { print "FAIL expected 5 rows, got " n; bad = 1 }; exit bad }' "$tmp/k.csv"
