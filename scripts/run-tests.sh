#!/usr/bin/env bash
# The whole test suite: install what is missing, build with warnings as errors and run every
# test; then build again with AddressSanitizer + UndefinedBehaviorSanitizer and run them again;
# then the DDS tests under ThreadSanitizer, and each libFuzzer target for a short time.
# Environment (defaults in brackets):
#   FDI_TSAN_TESTS   the DDS tests the ThreadSanitizer stage runs (see below)
#   FDI_FUZZ_SECONDS each fuzz target's run [20]
#   FDI_SKIP_STAGES  space-separated stages to skip: asan tsan fuzz [none]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/bootstrap.sh"
jobs=$(nproc)
skip=" ${FDI_SKIP_STAGES:-} "
t0=$(date +%s)
# ccache (bootstrap.sh installs it): the four builds compile from the cache once it is warm,
# with paths relative to this tree so that another clone hits it too. A fresh machine's cache
# is empty: that run compiles everything (README, "Test times").
launcher=()
if command -v ccache >/dev/null; then
  export CCACHE_BASEDIR="$root"
  # the sanitizer and fuzz builds carry debug info (-g1): without this their cache entries are
  # keyed on the clone's directory, and a clone in another folder misses every one of them
  export CCACHE_NOHASHDIR=1
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  export FDI_CMAKE_LAUNCHER="${launcher[*]}"
fi
stage_t0=$t0
stage_time() {
  local now; now=$(date +%s)
  echo "== $1 done after $(( (now - t0) / 60 )) min $(( (now - t0) % 60 )) s (this stage $(( (now - stage_t0) / 60 )) min $(( (now - stage_t0) % 60 )) s)"
  stage_t0=$now
}
# Every ctest run writes its per-test times as JUnit XML (build/<stage>/ctest-junit.xml); the
# ten slowest tests of each stage are printed at the end, also when a stage fails.
junits=()
slowest() {
  [ ${#junits[@]} -gt 0 ] || return 0
  echo "== the ten slowest tests of each stage (seconds)"
  python3 - "${junits[@]}" <<'PY' || true
import sys, xml.etree.ElementTree as ET
for path in sys.argv[1:]:
    try:
        cases = ET.parse(path).getroot().iter("testcase")
    except (OSError, ET.ParseError):
        continue
    times = sorted(((float(c.get("time", 0)), c.get("name")) for c in cases), reverse=True)
    print(f"-- {path.split('/')[-2]}: {len(times)} tests, {sum(t for t, _ in times):.0f} s in all")
    for t, name in times[:10]:
        print(f"  {t:8.1f}  {name}")
PY
}
trap slowest EXIT

# The release build is configured for /usr: install.deb_installs_runs_purges packages this very
# tree with CPack (no build of its own); install.tree_moved_and_example_plugin installs it
# into a root of its own (DESTDIR) and moves that.
echo "== release build (-Werror)"
cmake -S "$root" -B "$root/build/ci" -DCMAKE_BUILD_TYPE=Release -DFDI_WARNINGS_AS_ERRORS=ON -DCMAKE_INSTALL_PREFIX=/usr \
  "${launcher[@]}" >/dev/null
cmake --build "$root/build/ci" -j"$jobs"
stage_time "release build"
# DDS tests run side by side (each on its own domains with its own /dev/shm, tests/cmake/
# FdiDdsTest.cmake), but for those labelled `serial` (RUN_SERIAL: timing on a quiet machine).
junits+=("$root/build/ci/ctest-junit.xml")
ctest --test-dir "$root/build/ci" --output-on-failure -j"$jobs" --output-junit "$root/build/ci/ctest-junit.xml"
stage_time "release tests"

# The multi-process scenarios (several hosts, hot standby, fleet, chaos, late joiners) run in the release build and under ThreadSanitizer, not here: under ASan they add
# ~5 min of the same code paths the other DDS tests already run under ASan. So do the secured
# forgery and role tests (their refusals happen inside Fast DDS's access control; under ASan two
# of them once matched nothing in 20 s on a loaded machine) and three of the five strategy runs
# (every plugin runs under ASan in the unit tests).
asan_exclude='^dds\.(multihost_|standby_|fleet_|chaos_|late_join_|metrics_|forgery_[a-z]+_fails_secured|roles_refuse_|ros2_imu_drivers_on_own_clocks_flight|step_isolated_by_(knn_cluster|five_principal|parity_glr_cluster)$)'
if [[ "$skip" != *" asan "* ]]; then
  echo "== ASan + UBSan build (-Werror)"
  cmake -S "$root" -B "$root/build/asan" -DCMAKE_BUILD_TYPE=Debug -DFDI_SANITIZE=ON -DFDI_WARNINGS_AS_ERRORS=ON "${launcher[@]}" >/dev/null
  cmake --build "$root/build/asan" -j"$jobs"
  stage_time "ASan + UBSan build"
  # (the [slow] Monte Carlo cases are not registered in a sanitizer build, and the Monte Carlo
  # runs through the command line, label `slow`, are left out: tests/CMakeLists.txt)
  junits+=("$root/build/asan/ctest-junit.xml")
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$root/build/asan" --output-on-failure -j"$jobs" -E "$asan_exclude" -LE slow \
      --output-junit "$root/build/asan/ctest-junit.xml"
  stage_time "ASan + UBSan tests"
fi

# ThreadSanitizer: the DDS tests whose processes run the most threads against each other (ingest
# listener and worker, commands, hot standby, the group filter, the metrics exposer, restarts).
# Not dds.sim_and_monitor_rejoin_after_stall: in one cold run of four its simulator hung for over
# 15 s deleting its participant after the SIGSTOP, with a TSan report inside Fast DDS 2.9.1's
# shared-memory port (a Fast DDS thread zeroing the port's mutex while the main thread waits on
# it); the service's own rejoin stays covered by dds.standby_takes_over_primary_stopped.
# FDI_TSAN_TESTS='^dds\.' runs every DDS test (scripts/run-tsan.sh; ~3x slower than release).
if [[ "$skip" != *" tsan "* ]]; then
  junits+=("$root/build/tsan/ctest-junit.xml")
  FDI_TSAN_TESTS=${FDI_TSAN_TESTS:-'^dds\.(step_isolated_by_aux_sensor|bad_samples_counted_never_corrupt|killed_simulator_goes_stale_and_recovers|commands_restart_clear_switch|conflicting_sources_flagged|standby_takes_over_primary_killed|standby_takes_over_primary_stopped|fleet_two_shards_no_unknown_group|metrics_scraped_by_prometheus_alert_fires|writer_leaving_cleanly_logged_at_once|multihost_link_cut_stale_and_back)$'} \
    FDI_TSAN_JUNIT="$root/build/tsan/ctest-junit.xml" bash "$root/scripts/run-tsan.sh"
  stage_time "ThreadSanitizer"
fi

if [[ "$skip" != *" fuzz "* ]]; then
  bash "$root/scripts/run-fuzz.sh" "${FDI_FUZZ_SECONDS:-20}"
  stage_time "fuzzing"
fi
