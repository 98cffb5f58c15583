#!/usr/bin/env bash
# `reproduce 4.1` writes CSV with the thesis's exact columns and one row per thesis row,
# the comparison on stderr, and a PNG plot.
set -u
exe=$1
thesis=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# the plot's directory has a space and a single quote: no shell sees the name, gnuplot gets it quoted
plots="$tmp/plots dir 'q'"
mkdir -p "$plots"
"$exe" reproduce 4.1 --runs 60 --seed 3 --out "$tmp/t.csv" --plot "$plots/t.png" 2> "$tmp/err" || { cat "$tmp/err"; exit 1; }
fail=0
want=$(head -1 "$thesis/table_4_1_false_alarm_4_sensors.csv")
got=$(head -1 "$tmp/t.csv")
[ "$want" = "$got" ] || { echo "FAIL header: $got != $want"; fail=1; }
[ "$(wc -l < "$tmp/t.csv")" -eq 12 ] || { echo "FAIL rows: $(wc -l < "$tmp/t.csv")"; fail=1; }
grep -q '^4.1,four_main,none,60,0.0001,0.00,0.00,' "$tmp/t.csv" || { echo "FAIL first row"; cat "$tmp/t.csv"; fail=1; }
grep -q 'Table 4.1 (four_main)' "$tmp/err" || { echo "FAIL no comparison on stderr"; fail=1; }
grep -q 'unexplained mismatches' "$tmp/err" || { echo "FAIL no summary line"; fail=1; }
[ "$(head -c 4 "$plots/t.png" | od -An -c | tr -d ' ')" = '211PNG' ] || { echo "FAIL no PNG"; ls -la "$plots"; fail=1; }
# gnuplot failing (no such directory): exit 1 naming the file, and its messages stay off stdout
"$exe" reproduce 4.1 --runs 5 --quiet --plot "$tmp/no such dir/t.png" > "$tmp/fail.csv" 2> "$tmp/fail.err"
rc=$?
{ [ $rc -eq 1 ] && grep -q "gnuplot failed .* while writing $tmp/no such dir/t.png" "$tmp/fail.err" &&
  [ "$(wc -l < "$tmp/fail.csv")" -eq 12 ]; } || { echo "FAIL gnuplot failure: exit $rc"; cat "$tmp/fail.err" "$tmp/fail.csv"; fail=1; }
# stdout carries the CSV when --out is absent, nothing else
"$exe" reproduce 4.1 --runs 5 --quiet > "$tmp/stdout.csv" 2>/dev/null
[ "$(head -1 "$tmp/stdout.csv")" = "$want" ] || { echo "FAIL stdout CSV"; fail=1; }
# same seed, same numbers, different thread counts
"$exe" reproduce 4.1 --runs 20 --seed 9 --threads 1 --quiet --out "$tmp/a.csv" 2>/dev/null
"$exe" reproduce 4.1 --runs 20 --seed 9 --threads 2 --quiet --out "$tmp/b.csv" 2>/dev/null
cmp -s "$tmp/a.csv" "$tmp/b.csv" || { echo "FAIL thread-count dependence"; fail=1; }
[ $fail -eq 0 ] && echo "ok"
exit $fail
