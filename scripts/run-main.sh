#!/usr/bin/env bash
# The main job: install what is missing, build, and reproduce thesis table 4.1
# (300 runs x 600 s x 11 tolerances) with a progress bar, then the comparison table.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/bootstrap.sh"
build="$root/build/release"
echo "run-main: configuring and building fdi-montecarlo in build/release (about a minute the first time)..." >&2
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DFDI_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" --target fdi-montecarlo fdi-geometry >/dev/null
mkdir -p "$root/build/results"
"$build/simulator/montecarlo/fdi-montecarlo" reproduce 4.1 \
  --out "$root/build/results/table_4_1.csv" --plot "$root/build/results/table_4_1.png" "$@"
echo "CSV: build/results/table_4_1.csv   plot: build/results/table_4_1.png" >&2
