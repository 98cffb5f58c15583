#!/usr/bin/env bash
# `fdi-montecarlo attitude` on two short real flights, one run each: the tables and files come
# out; the costs come in the expected order at 10 deg/s (each run: the faulty unit alone above
# the plain mean of the four, the service's recovered rate below that mean; the mean about a
# quarter of the unit alone; the service at least a quarter of the step over its isolation
# delay); (d) grows as M x d / 4; the same numbers on 1 and 2 threads; the
# figure of one flight; a bad study file exits 2 with file:line: key, and so do bad options.
# usage: attitude_study.sh FDI_MONTECARLO SOURCE_DIR
set -u
exe=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
flag() { echo "FAIL $*"; fail=1; }

cat > "$tmp/study.yaml" <<EOF
attitude_study:
  name: short
  group: $src/configs/groups/quadrotor_mimu.yaml
  recording_format: $src/configs/recordings/quadrotor_mimu_paths.yaml
  recordings:
    - $src/data/quadrotor-mimu/horizontal/path_12
    - $src/data/quadrotor-mimu/horizontal/path_1
  seed: 3
  runs_per_recording: 1
  fault: {type: step, target: axis, unit: random, axis: random, onset_window_s: [8, 10.5], magnitude_deg_s: [5, 10]}
  horizon_s: 10
  isolation_delays_s: [0.5, 2]
EOF
out="$tmp/out 'q'"  # a space and a quote: the PNG names reach gnuplot quoted
start=$(date +%s)
"$exe" attitude "$tmp/study.yaml" --out-dir "$out" --threads 2 --quiet > "$tmp/stdout" 2> "$tmp/stderr" ||
  { flag "study run: exit $?"; cat "$tmp/stderr"; }
[ $(( $(date +%s) - start )) -le 30 ] || flag "the short study took more than 30 s"
for s in "## Step of 5 deg/s (2 runs)" "## Step of 10 deg/s (2 runs)" "| (a) faulty unit alone |" \
         "| (b) plain mean of the units |" "| (c) service's recovered rate |" "## (d) The faulty unit dropped" \
         "| 10 | 2 | 20 |" "Ratio check:" "Elapsed"; do
  grep -qF "$s" "$tmp/stdout" || flag "stdout lacks '$s'"
done
cmp -s "$tmp/stdout" "$out/short.md" || flag "short.md differs from stdout"
for png in short_error_vs_time.png short_drop_sweep.png; do
  [ "$(head -c 4 "$out/$png" | od -An -c | tr -d ' ')" = '211PNG' ] || flag "no $png"
done
runs=$out/short_runs.csv
[ "$(head -1 "$runs" | cut -d, -f1-6)" = "recording,run,unit,axis,onset_s,magnitude_deg_s" ] || flag "runs.csv header: $(head -1 "$runs")"
[ "$(wc -l < "$runs")" -eq 5 ] || flag "runs.csv rows: $(wc -l < "$runs") (want 4 + header)"
# each run at 10 deg/s, at the horizon: (a) > (b) > (c), (b) ~ (a) / 4, and the service isolated correctly
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  $c["magnitude_deg_s"] == 10 {
    a = $c["error_unit_10s_deg"]; b = $c["error_mean_10s_deg"]; s = $c["error_service_10s_deg"]; n++
    if (!(a > b && b > s)) { print "FAIL order at 10 deg/s: " $1 " (a) " a " (b) " b " (c) " s; bad = 1 }
    if (b < 0.2 * a || b > 0.3 * a) { print "FAIL (b) not ~ (a)/4: " $1 " " a " " b; bad = 1 }
    if ($c["isolation"] != "correct") { print "FAIL " $1 ": isolation " $c["isolation"]; bad = 1 }
    # before its isolation the service carried a quarter of the step: that cost stays
    if (s < 0.9 * 10 * $c["isolation_delay_s"] / 4) { print "FAIL (c) " s " below M x delay / 4 in " $1; bad = 1 }
    # and after it, the three other units drift from the four by well under 0.15 deg/s
    if (s > 10 * $c["isolation_delay_s"] / 4 + 1.5) { print "FAIL (c) " s " far above M x delay / 4 in " $1; bad = 1 }
    printf "ok   %s at 10 deg/s, 10 s: (a) %s > (b) %s > (c) %s deg\n", $1, a, b, s
  }
  END { if (n != 2) { print "FAIL " n " runs at 10 deg/s"; bad = 1 } exit bad }' "$runs" || fail=1
# (d): the error at the horizon / (M x d) near 1/4 in every run and cell
awk -F, 'NR > 1 { n++; if ($10 < 0.2 || $10 > 0.26) { print "FAIL (d) ratio " $10 " in " $0; bad = 1 } }
  END { if (n != 8) { print "FAIL (d) rows " n; bad = 1 } exit bad }' "$out/short_drop.csv" || fail=1
# the same numbers on one thread
"$exe" attitude "$tmp/study.yaml" --out-dir "$tmp/one" --threads 1 --quiet > /dev/null 2>&1 || flag "1-thread run"
cmp -s "$runs" "$tmp/one/short_runs.csv" || flag "runs differ between 1 and 2 threads"
cmp -s "$out/short_drop.csv" "$tmp/one/short_drop.csv" || flag "(d) differs between 1 and 2 threads"

# the figure of one flight
"$exe" attitude "$tmp/study.yaml" --figure "$src/data/quadrotor-mimu/horizontal/path_12" --unit 2 --axis y \
  --magnitude 10 --onset 8 --out-dir "$tmp/fig" > "$tmp/fig.out" 2> "$tmp/fig.err" || { flag "figure: exit $?"; cat "$tmp/fig.err"; }
[ "$(head -c 4 "$tmp/fig/real_flight_step.png" | od -An -c | tr -d ' ')" = '211PNG' ] || flag "no real_flight_step.png"
grep -q "Isolated (correct)" "$tmp/fig.out" || flag "figure summary: $(cat "$tmp/fig.out")"
grep -qF "| (c) service's recovered rate |" "$tmp/fig.out" || flag "figure summary has no (c) row"

# bad study files: exit 2, one line naming file:line and the key
check_bad() {  # check_bad <name> <expected text> <sed expression applied to study.yaml>
  sed "$3" "$tmp/study.yaml" > "$tmp/$1.yaml"
  err=$("$exe" attitude "$tmp/$1.yaml" --quiet 2>&1 >/dev/null); rc=$?
  if [ $rc -ne 2 ] || [[ "$err" != *"$2"* ]] || [ "$(grep -c . <<< "$err")" -ne 1 ]; then
    flag "$1: exit $rc, '$err' (want 2 and '$2')"
  else
    echo "ok   $1: $err"
  fi
  err=$("$exe" validate "$tmp/$1.yaml" 2>&1 >/dev/null); rc=$?
  [ $rc -eq 2 ] && [[ "$err" == *"$2"* ]] || flag "validate $1: exit $rc, '$err'"
}
check_bad ramp "$tmp/ramp.yaml:10: key 'attitude_study.fault.type': the attitude study injects a step" \
  's/type: step/type: ramp/; s/magnitude_deg_s: \[5, 10\]/slope_deg_s2: 1/'
check_bad margin "$tmp/margin.yaml:10: key 'attitude_study.fault.onset_window_s[1]'" 's/\[8, 10.5\]/[8, 4]/'
check_bad delay "$tmp/delay.yaml:12: key 'attitude_study.isolation_delays_s': every isolation delay must be within the horizon" \
  's/\[0.5, 2\]/[0.5, 20]/'
check_bad unknown "$tmp/unknown.yaml:11: key 'attitude_study.horizon'" 's/horizon_s: 10/horizon: 10/'
check_bad unit_fault "$tmp/unit_fault.yaml:10: key 'attitude_study.fault.target'" 's/target: axis, unit: random, axis: random/target: unit, unit: random/'
"$exe" validate "$tmp/study.yaml" > /dev/null 2>&1 || flag "validate the good study file"

# options: --help 0; malformed or misplaced ones 2, before any work
usage() {  # usage <expected exit> <text> <args...>
  local want=$1 text=$2; shift 2
  o=$(timeout 60 "$exe" "$@" 2>&1); rc=$?
  [ $rc -eq "$want" ] && [[ "$o" == *"$text"* ]] || flag "'$*': exit $rc (want $want): $o"
}
usage 0 "--figure RECORDING" attitude --help
usage 2 "--threads: expects a whole number" attitude "$tmp/study.yaml" --threads 1.5
usage 2 "--unit requires --figure" attitude "$tmp/study.yaml" --unit 2
usage 2 "--axis: w not in" attitude "$tmp/study.yaml" --figure x --axis w
usage 2 "--onset: at or after the strategy's calibration" attitude "$tmp/study.yaml" --figure \
  "$src/data/quadrotor-mimu/horizontal/path_12" --unit 2 --axis y --magnitude 10 --onset 3 --out-dir "$tmp/fig"
usage 2 "--unit: the group 'quadrotor_mimu' has units 1 to 4" attitude "$tmp/study.yaml" --figure \
  "$src/data/quadrotor-mimu/horizontal/path_12" --unit 5 --axis y --magnitude 10 --onset 8 --out-dir "$tmp/fig"
usage 2 "give --out-dir" attitude "$tmp/study.yaml" --figure "$src/data/quadrotor-mimu/horizontal/path_12" --unit 2 \
  --axis y --magnitude 10 --onset 8
[ $fail -eq 0 ] && echo "ok"
exit $fail
