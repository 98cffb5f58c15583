#!/usr/bin/env bash
# The three thesis strategies are chosen by config alone: the same executable runs each
# experiment file, and each run reports its own strategy and isolates the faulty sensor.
set -u
exe=$1
configs=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
for s in aux_sensor knn_cluster five_principal; do
  if ! "$exe" run --config "$configs/experiments/${s}_step_isolation.yaml" --runs 12 --quiet --out "$tmp/$s.csv" 2> "$tmp/$s.err"; then
    echo "FAIL $s: $(cat "$tmp/$s.err")"; fail=1; continue
  fi
  # first data row: the largest step, isolated in every run
  row=$(sed -n 2p "$tmp/$s.csv")
  strategy=$(cut -d, -f2 <<< "$row"); correct=$(cut -d, -f7 <<< "$row"); wrong=$(cut -d, -f11 <<< "$row")
  if [ "$strategy" != "$s" ] || [ "$correct" != 12 ] || [ "$wrong" != 0 ]; then
    echo "FAIL $s: $row"; fail=1
  else
    echo "ok   $s: $row"
  fi
done
exit $fail
