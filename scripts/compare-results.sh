#!/usr/bin/env bash
# Regenerates docs/results/compare/: every strategy on the same seeds (300 runs, seed 1), the
# thesis's rules against the noise-weighted parity strategy for each helper (aux sensor,
# 12-member cluster, fifth main), for steps, ramps, stuck, erratic noise, spikes, a fault in
# the aux sensor itself and one in a cluster member. About 40 s on 2 cores. Needs a build (scripts/run-tests.sh or cmake --build build/ci).
# usage: scripts/compare-results.sh [BUILD_DIR] [extra fdi-montecarlo options, e.g. --runs 50]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build/ci}
shift || true
E=$root/configs/experiments
"$build/bin/fdi-montecarlo" compare --out-dir "$root/docs/results/compare" "$@" \
  "$E/aux_sensor_step_isolation.yaml" "$E/parity_glr_step_isolation.yaml" \
  "$E/knn_cluster_step_isolation.yaml" "$E/parity_glr_cluster_step_isolation.yaml" \
  "$E/five_principal_step_isolation.yaml" "$E/parity_glr_five_main_step_isolation.yaml" \
  "$E/aux_sensor_ramp_isolation.yaml" "$E/parity_glr_ramp_isolation.yaml" \
  "$E/aux_sensor_aux_fault.yaml" "$E/parity_glr_aux_fault.yaml" \
  "$E/knn_cluster_member_fault.yaml" "$E/parity_glr_cluster_member_fault.yaml" \
  "$E/aux_sensor_stuck_isolation.yaml" "$E/parity_glr_stuck_isolation.yaml" \
  "$E/aux_sensor_erratic_isolation.yaml" "$E/parity_glr_erratic_isolation.yaml" \
  "$E/aux_sensor_spike_isolation.yaml" "$E/parity_glr_spike_isolation.yaml"
