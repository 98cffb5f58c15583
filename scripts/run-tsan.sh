#!/usr/bin/env bash
# ThreadSanitizer stage: configures build/tsan (-DFDI_SANITIZE_THREAD=ON, Debug at -O1), builds
# only the tools the DDS tests run (target fdi_dds_tools: fdi-service with its plugins, fdi-sim,
# fdi-monitor, fdi-ctl, fdi-forger) and runs the DDS end-to-end tests under TSan.
# Fails on a failed test and on any unsuppressed TSan report from any process of any test
# (every report is written to a file of its own, so one from a process whose exit status a
# test does not check still fails the stage). Suppressions: tests/integration/tsan_fastdds.supp
# (races inside Fast DDS only, each justified there).
#   FDI_TSAN_TESTS=REGEX   the tests to run (default: every DDS test, '^dds\.')
#   FDI_TSAN_JOBS=N        build jobs (default: nproc)
#   FDI_TEST_TIME_SCALE=N  the tests' timeouts x N (default 3: TSan runs several times slower)
#   FDI_TSAN_JUNIT=FILE    ctest's per-test times as JUnit XML there (run-tests.sh prints the slowest)
# The tests' DDS domains are moved by FDI_TEST_DOMAIN_OFFSET (default -120: 120..227 -> 0..107),
# so that this stage can run beside the release or ASan suite of the same machine.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$root/build/tsan"
jobs=${FDI_TSAN_JOBS:-$(nproc)}
tests=${FDI_TSAN_TESTS:-'^dds\.'}
# Not under TSan (FDI_TSAN_EXCLUDE='' runs them too):
# - dds.health_readable_by_a_generated_app: its fastddsgen reader, built at test time, is not
#   instrumented and lives a fixed 9 s (not scaled), which the slowed service's start-up and
#   discovery can outlast; the service side of that match is run by every other test.
exclude=${FDI_TSAN_EXCLUDE-'^dds\.health_readable_by_a_generated_app$'}

echo "== ThreadSanitizer build (-Werror)"
# (FDI_CMAKE_LAUNCHER: run-tests.sh's ccache launcher flags, when it has ccache)
# shellcheck disable=SC2086
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Debug -DFDI_SANITIZE_THREAD=ON -DFDI_SANITIZE=OFF ${FDI_CMAKE_LAUNCHER:-} \
  -DFDI_WARNINGS_AS_ERRORS=ON >/dev/null
cmake --build "$build" -j"$jobs" --target fdi_dds_tools

reports=$(mktemp -d "${TMPDIR:-/tmp}/fdi-tsan.XXXXXX")
# halt_on_error: the first report ends the process (exit 66), so the test fails where it
# happened; log_path: each process's report in $reports/tsan.<pid>, checked below.
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:history_size=4:log_path=$reports/tsan:suppressions=$root/tests/integration/tsan_fastdds.supp${TSAN_EXTRA_OPTIONS:+:$TSAN_EXTRA_OPTIONS}"
export FDI_TEST_TIME_SCALE=${FDI_TEST_TIME_SCALE:-3}
export FDI_TEST_DOMAIN_OFFSET=${FDI_TEST_DOMAIN_OFFSET:--120}

echo "== DDS tests under ThreadSanitizer ($tests${exclude:+, not $exclude}; reports in $reports)"
status=0
ctest --test-dir "$build" --output-on-failure -R "$tests" ${exclude:+-E "$exclude"} \
  ${FDI_TSAN_JUNIT:+--output-junit "$FDI_TSAN_JUNIT"} || status=$?

shopt -s nullglob
found=("$reports"/tsan.*)
if [ ${#found[@]} -gt 0 ]; then
  for f in "${found[@]}"; do
    echo "----- $f"
    cat "$f"
  done
  echo "FAIL: ${#found[@]} process(es) with a ThreadSanitizer report (above; kept in $reports)"
  exit 1
fi
rm -rf "$reports"
[ "$status" = 0 ] || { echo "FAIL: DDS tests under ThreadSanitizer (ctest status $status)"; exit "$status"; }
echo "== ThreadSanitizer: no report, every test passed"
