#!/usr/bin/env bash
# Fuzzes every target of tests/fuzz/ for SECONDS each (default 30, at most 60): configures
# build/fuzz with clang (FDI_FUZZ=ON: libFuzzer + ASan + UBSan), builds only the fuzz targets,
# runs each on a COPY of its corpus and regressions (under a temporary directory; nothing is
# written into the source tree) and fails on any crash, leak, timeout or out-of-memory,
# printing the reproducer and the command that replays it. tests/fuzz/README.md.
#   FDI_FUZZ_BUILD  the build directory (default build/fuzz)
#   FDI_FUZZ_JOBS   build parallelism (default 2)
#   FDI_FUZZ_TARGETS the targets to run (default: all of tests/fuzz/fuzz.cmake's)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
secs=${1:-30}
if ! [[ "$secs" =~ ^[0-9]+$ ]] || (( secs < 1 || secs > 60 )); then
  echo "usage: scripts/run-fuzz.sh [SECONDS]  (1..60, default 30): '$secs'" >&2
  exit 2
fi
for tool in clang clang++; do
  command -v "$tool" >/dev/null || { echo "run-fuzz: $tool not found (apt-get install clang libclang-rt-14-dev)" >&2; exit 2; }
done
build=${FDI_FUZZ_BUILD:-$root/build/fuzz}
jobs=${FDI_FUZZ_JOBS:-2}
targets=${FDI_FUZZ_TARGETS:-"config group_monitor cdr"}
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi

start=$(date +%s)
echo "== configure $build (clang, FDI_FUZZ=ON)"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DFDI_FUZZ=ON "${launcher[@]}" >"$build.configure.log" 2>&1 || { cat "$build.configure.log" >&2; exit 1; }
echo "== build"
exes=()
for t in $targets; do exes+=("fuzz_$t"); done
cmake --build "$build" -j"$jobs" --target "${exes[@]}"

work=$(mktemp -d "${TMPDIR:-/tmp}/fdi-fuzz.XXXXXX")
failed=0
for t in $targets; do
  dir="$work/$t"
  mkdir -p "$dir/corpus" "$dir/artifacts"
  cp -r "$root/tests/fuzz/corpus/$t/." "$dir/corpus/"
  if [[ -d "$root/tests/fuzz/regressions/$t" ]]; then cp -r "$root/tests/fuzz/regressions/$t/." "$dir/corpus/"; fi
  echo "== fuzz_$t for ${secs} s ($(ls "$dir/corpus" | wc -l) seeds)"
  rc=0
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$build/bin/fuzz_$t" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$dir/artifacts/" "$dir/corpus" >"$dir/log" 2>&1 || rc=$?
  grep -E "^#[0-9]+ +DONE|stat::number_of_executed_units|stat::average_exec_per_sec|stat::peak_rss_mb" "$dir/log" | sed 's/^/   /' || true
  repro=$(ls "$dir/artifacts" 2>/dev/null | head -1 || true)
  if (( rc != 0 )) || [[ -n "$repro" ]]; then
    failed=1
    echo "FAIL fuzz_$t (exit $rc); log: $dir/log" >&2
    grep -E "ERROR: |SUMMARY: |fuzz invariant broken" "$dir/log" | head -5 >&2 || true
    for f in "$dir"/artifacts/*; do
      [[ -e "$f" ]] || continue
      echo "   reproducer: $f" >&2
      echo "   replay:     $build/bin/fuzz_$t $f   (keep it: cp it to tests/fuzz/regressions/$t/)" >&2
    done
  fi
done
echo "== run-fuzz: $(( $(date +%s) - start )) s in all"
if (( failed )); then
  echo "run-fuzz: FAILED (work directory kept: $work)" >&2
  exit 1
fi
rm -rf "$work"
echo "run-fuzz: PASS (${secs} s per target: $targets)"
