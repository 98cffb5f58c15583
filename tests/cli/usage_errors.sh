#!/usr/bin/env bash
# Every command line of fdi-montecarlo (each subcommand), fdi-geometry and fdi-bench: --help
# exits 0 with its options; a malformed number, an unknown option, an option the command does
# not take or a missing value exits 2 with one error line (and the hint to --help), before any
# work is done.
# usage: usage_errors.sh FDI_MONTECARLO FDI_GEOMETRY FDI_BENCH CONFIGS_DIR
set -u
mc=$1 geo=$2 bench=$3 configs=$4
G=$configs/groups/aux_sensor.yaml
X=$configs/experiments/aux_sensor_step_isolation.yaml
fail=0
check() {  # check <expected exit> <text expected in output> <exe> <args...>
  local want=$1 text=$2 exe=$3; shift 3
  out=$(timeout 60 "$exe" "$@" 2>&1); rc=$?
  errors=$(grep -vc '^Run with --help' <<< "$out")
  if [ "$rc" -ne "$want" ] || [[ "$out" != *"$text"* ]] || { [ "$want" -eq 2 ] && [ "$errors" -ne 1 ]; }; then
    echo "FAIL $(basename "$exe") '$*': exit $rc (want $want), output: $out"; fail=1
  else
    echo "ok   $(basename "$exe") '$*' -> $rc"
  fi
}
# fdi-montecarlo: each subcommand, with the arguments it needs otherwise well formed
check 0 "--trajectory" "$mc" reproduce --help
check 2 "--runs: expects a whole number" "$mc" reproduce 4.1 --runs 3x
check 2 "--threads: expects a whole number" "$mc" reproduce 4.1 --threads 1.5
check 2 "--seed: expects a whole number" "$mc" reproduce 4.1 --seed 1e3
check 2 "not expected: --frob" "$mc" reproduce 4.1 --frob
check 2 "not expected: x.png --config" "$mc" reproduce 4.1 --config x.png
check 2 "--trajectory: sine not in" "$mc" reproduce 4.1 --trajectory sine
check 2 "--out-dir: gnuplot cannot take a control character (byte 0x0a)" "$mc" reproduce all --out-dir $'/tmp/a\nb'
check 2 "--plot: gnuplot cannot take a control character (byte 0x0a)" "$mc" reproduce 4.1 --plot $'/tmp/a\nb.png'
check 0 "--config FILE REQUIRED" "$mc" run --help
check 2 "--runs: expects a whole number" "$mc" run --config "$X" --runs 3x
check 2 "--threads: expects a whole number" "$mc" run --config "$X" --threads 1.5
check 2 "not expected: --frob" "$mc" run --config "$X" --frob
check 2 "not expected: x.png --plot" "$mc" run --config "$X" --plot x.png  # run draws no plot
check 2 "--config: 1 required FILE missing" "$mc" run --config
check 0 "--out-dir DIR" "$mc" compare --help
check 2 "--runs: expects a whole number" "$mc" compare "$X" --runs 3x
check 2 "--seed: expects a whole number" "$mc" compare "$X" --seed -1
check 2 "not expected: --frob" "$mc" compare "$X" --frob
check 2 "not expected: --plot" "$mc" compare "$X" --plot x.png  # x.png: an EXPERIMENT
check 0 "FILE TEXT ... REQUIRED" "$mc" validate --help
check 2 "not expected: --runs" "$mc" validate "$G" --runs 3x  # 3x: a FILE
check 2 "not expected: --frob" "$mc" validate "$G" --frob
check 2 "FILE is required" "$mc" validate
check 0 "List the reproducible tables" "$mc" list --help
check 2 "not expected: 3x --runs" "$mc" list --runs 3x
check 2 "not expected: --frob" "$mc" list --frob
check 0 "--out FILE" "$mc" reliability --help
check 2 "not expected: 1.5 --threads" "$mc" reliability --threads 1.5
check 2 "not expected: --frob" "$mc" reliability --frob
check 0 "K INT REQUIRED" "$mc" interval --help
check 2 "N: expects a whole number" "$mc" interval 6 7.5
check 2 "K: expects a whole number" "$mc" interval 6x 7
check 2 "not expected: --frob" "$mc" interval 6 7 --frob
check 2 "not expected: 8" "$mc" interval 6 7 8
check 0 "10 of 20 = 50.00 %" "$mc" interval 010 20  # decimal, not octal
# fdi-geometry
check 0 "--suggest-axis" "$geo" --help
check 2 "--config: 1 required GROUP.yaml missing" "$geo" --config
check 2 "--config is required" "$geo" --suggest-axis
check 2 "not expected: --frob" "$geo" --config "$G" --frob
check 2 "not expected: extra" "$geo" --config "$G" extra
check 0 "GDOP (mains)" "$geo" --config "$G"
# fdi-bench (a malformed count: no benchmark is run)
check 0 "REPS" "$bench" --help
check 2 "REPS: expects a whole number" "$bench" 3x
check 2 "REPS: expects a whole number" "$bench" 1.5
check 2 "REPS: expects a whole number" "$bench" 0
check 2 "not expected: --frob" "$bench" --frob
check 2 "not expected: 8" "$bench" 7 8
exit $fail
