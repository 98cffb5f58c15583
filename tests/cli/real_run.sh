#!/usr/bin/env bash
# `run` on a real-data experiment (recordings:): Markdown on stdout, CSV to --out, the same
# tables on one thread as on two, calibration reports to --calibration-out; a config error in
# the fault entry exits 2 naming file:line and key; --calibration-out on a simulated experiment
# and `compare` on a real-data one are usage errors (exit 2).
# Usage: real_run.sh FDI_MONTECARLO SOURCE_DIR
set -u
exe=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
experiment() {  # NAME PROTOCOL [FAULT LINES...]
  local name=$1 protocol=$2
  shift 2
  {
    echo "experiment:"
    echo "  name: $name"
    echo "  group: $src/configs/groups/quadrotor_mimu.yaml"
    echo "  protocol: $protocol"
    echo "  recording_format: $src/configs/recordings/quadrotor_mimu_paths.yaml"
    echo "  recordings:"
    echo "    - $src/data/quadrotor-mimu/horizontal/path_1"
    echo "    - $src/data/quadrotor-mimu/horizontal/path_2"
    [ $# -gt 0 ] && echo "  runs_per_recording: 3" && echo "  fault:" && printf '    %s\n' "$@"
  } > "$tmp/$name.yaml"
}
experiment step isolation "type: step" "target: axis" "onset_window_s: [7, 4]" "magnitude_deg_s: [20, 3]"
for t in 1 2; do
  "$exe" run --config "$tmp/step.yaml" --threads $t --out "$tmp/step$t.csv" > "$tmp/step$t.md" 2> "$tmp/err" ||
    { echo "FAIL run exit $?: $(cat "$tmp/err")"; exit 1; }
done
cmp -s "$tmp/step1.csv" "$tmp/step2.csv" || { echo "FAIL CSV differs between 1 and 2 threads"; diff "$tmp/step1.csv" "$tmp/step2.csv"; fail=1; }
# the Markdown too, but for its last line (the elapsed time)
cmp -s <(head -n -1 "$tmp/step1.md") <(head -n -1 "$tmp/step2.md") || { echo "FAIL Markdown differs between 1 and 2 threads"; fail=1; }
[ "$(wc -l < "$tmp/step1.csv")" -eq 3 ] || { echo "FAIL rows: $(cat "$tmp/step1.csv")"; fail=1; }
grep -q '^step,imu_array,quadrotor_mimu,step,axis,random,random,magnitude_deg_s,20,2,6,' "$tmp/step1.csv" ||
  { echo "FAIL CSV row: $(cat "$tmp/step1.csv")"; fail=1; }
grep -q '^| 20 | 6 | ' "$tmp/step1.md" || { echo "FAIL Markdown row:"; cat "$tmp/step1.md"; fail=1; }
grep -q 'real-time factor' "$tmp/step1.md" || { echo "FAIL no real-time factor"; fail=1; }

experiment fa false_alarm
"$exe" run --config "$tmp/fa.yaml" --threads 2 --out "$tmp/fa.csv" --calibration-out "$tmp/cal.csv" > "$tmp/fa.md" 2> "$tmp/err" ||
  { echo "FAIL false-alarm run: $(cat "$tmp/err")"; fail=1; }
grep -q '^fa,imu_array,quadrotor_mimu,total,,' "$tmp/fa.csv" || { echo "FAIL no total row: $(cat "$tmp/fa.csv")"; fail=1; }
[ "$(head -1 "$tmp/cal.csv" | cut -d, -f1-3)" = "experiment,recording,state" ] || { echo "FAIL calibration header"; fail=1; }
grep -q '^fa,path_2,' "$tmp/cal.csv" || { echo "FAIL no calibration rows for path_2: $(head -3 "$tmp/cal.csv")"; fail=1; }

# onset inside the group's calibration (calibration_s: 6): the fault entry's line 13 is the window
experiment bad isolation "type: step" "target: axis" "onset_window_s: [5, 4]" "magnitude_deg_s: 10"
"$exe" run --config "$tmp/bad.yaml" > /dev/null 2> "$tmp/err"
rc=$?
{ [ $rc -eq 2 ] && grep -q "bad.yaml:13: key 'experiment.fault.onset_window_s\[0\]'.*calibration_s" "$tmp/err"; } ||
  { echo "FAIL onset in calibration: exit $rc: $(cat "$tmp/err")"; fail=1; }
"$exe" run --config "$src/configs/experiments/four_main_false_alarm.yaml" --runs 1 --calibration-out "$tmp/x.csv" > /dev/null 2> "$tmp/err"
rc=$?
{ [ $rc -eq 2 ] && grep -q "real-data" "$tmp/err"; } || { echo "FAIL --calibration-out on a simulation: exit $rc: $(cat "$tmp/err")"; fail=1; }
"$exe" run --config "$tmp/fa.yaml" --runs 3 > /dev/null 2> "$tmp/err"
rc=$?
{ [ $rc -eq 2 ] && grep -q "replays each recording once" "$tmp/err"; } || { echo "FAIL --runs on a false-alarm replay: exit $rc: $(cat "$tmp/err")"; fail=1; }
"$exe" compare "$tmp/step.yaml" > /dev/null 2> "$tmp/err"
rc=$?
{ [ $rc -eq 2 ] && grep -q "replays recordings" "$tmp/err"; } || { echo "FAIL compare on real data: exit $rc: $(cat "$tmp/err")"; fail=1; }
[ $fail -eq 0 ] && echo "ok: real-data run (tables, threads, calibration, errors)"
exit $fail
