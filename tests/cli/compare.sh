#!/usr/bin/env bash
# `compare` runs isolation experiments on the same seeds and writes compare.csv (one row per
# strategy x fault x value), compare.md and one PNG per fault type; the numbers are those of
# `run` on the same seed, whatever the thread count; mismatched seeds or a non-isolation
# experiment are usage errors (exit 2).
set -u
exe=$1
configs=$2
E=$configs/experiments
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
out="$tmp/out dir 'q'"  # a space and a single quote: gnuplot must get the names quoted
"$exe" compare --runs 20 --threads 2 --out-dir "$out" "$E/aux_sensor_step_isolation.yaml" \
  "$E/parity_glr_step_isolation.yaml" "$E/parity_glr_aux_fault.yaml" 2> "$tmp/err" || { cat "$tmp/err"; exit 1; }
csv=$out/compare.csv
[ "$(head -1 "$csv" | cut -d, -f1-5)" = "experiment,strategy,group,fault_type,fault_channel" ] || { echo "FAIL header: $(head -1 "$csv")"; fail=1; }
# 8 + 5 + 4 swept values, one row each, plus the header
[ "$(wc -l < "$csv")" -eq 18 ] || { echo "FAIL rows: $(wc -l < "$csv")"; fail=1; }
grep -q '^parity_glr_aux_fault,parity_glr,parity_glr,step,5,helper,magnitude_deg_s,0.01,20,20,100.00,' "$csv" ||
  { echo "FAIL aux-fault row"; grep aux_fault "$csv"; fail=1; }
grep -q '| parity_glr | parity_glr | step | 1 | 0.00028 | 100.0' "$out/compare.md" || { echo "FAIL markdown"; fail=1; }
for png in compare_step.png compare_step_helper.png compare_step_delay.png; do
  [ "$(head -c 4 "$out/$png" | od -An -c | tr -d ' ')" = '211PNG' ] || { echo "FAIL no $png"; fail=1; }
done
# the same numbers as `run` (same seed and runs), and with one thread as with two
"$exe" run --config "$E/parity_glr_step_isolation.yaml" --runs 20 --threads 1 --quiet --out "$tmp/run.csv"
a=$(grep '^parity_glr_step_isolation' "$csv" | cut -d, -f8-13)
b=$(tail -n +2 "$tmp/run.csv" | cut -d, -f5,6,7,8,9,10)
[ "$a" = "$b" ] || { echo "FAIL compare and run disagree:"; echo "$a"; echo "$b"; fail=1; }
# seeds must agree unless --seed says
sed 's/seed: 1/seed: 2/; s#\.\./groups/#'"$configs"'/groups/#' "$E/parity_glr_step_isolation.yaml" > "$tmp/seed2.yaml"
"$exe" compare --runs 5 "$E/aux_sensor_step_isolation.yaml" "$tmp/seed2.yaml" > /dev/null 2> "$tmp/err2"
rc=$?
{ [ $rc -eq 2 ] && grep -q "same seeds" "$tmp/err2"; } || { echo "FAIL seed mismatch: exit $rc: $(cat "$tmp/err2")"; fail=1; }
"$exe" compare --runs 5 --seed 3 --quiet "$E/aux_sensor_step_isolation.yaml" "$tmp/seed2.yaml" > /dev/null 2>&1 ||
  { echo "FAIL --seed override"; fail=1; }
"$exe" compare --runs 5 "$E/four_main_false_alarm.yaml" > /dev/null 2> "$tmp/err3"
rc=$?
{ [ $rc -eq 2 ] && grep -q "isolation experiments" "$tmp/err3"; } || { echo "FAIL non-isolation: exit $rc: $(cat "$tmp/err3")"; fail=1; }
[ $fail -eq 0 ] && echo "ok"
exit $fail
