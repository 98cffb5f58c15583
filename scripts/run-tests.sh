#!/usr/bin/env bash
# The whole test suite: install what is missing, build with warnings as errors and run every
# test; then build again with AddressSanitizer + UndefinedBehaviorSanitizer and run them again.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/bootstrap.sh"
jobs=$(nproc)

echo "== release build (-Werror)"
cmake -S "$root" -B "$root/build/ci" -DCMAKE_BUILD_TYPE=Release -DFDI_WARNINGS_AS_ERRORS=ON >/dev/null
cmake --build "$root/build/ci" -j"$jobs"
ctest --test-dir "$root/build/ci" --output-on-failure -j"$jobs"

echo "== ASan + UBSan build (-Werror)"
cmake -S "$root" -B "$root/build/asan" -DCMAKE_BUILD_TYPE=Debug -DFDI_SANITIZE=ON -DFDI_WARNINGS_AS_ERRORS=ON >/dev/null
cmake --build "$root/build/asan" -j"$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "$root/build/asan" --output-on-failure -j"$jobs"
