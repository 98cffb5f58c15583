#!/usr/bin/env bash
# fdi-ctl's command line: --help exits 0 (and every subcommand's), usage errors exit 2 with one
# line, a bad --security file exits 2 naming it, and with no service on the domain it exits 3
# after --timeout.
# usage: ctl_cli.sh FDI_CTL DOMAIN
set -uo pipefail
CTL=$1
DOMAIN=$2
# Under ASan: Fast DDS's own new-delete-type-mismatch and leaks, as tests/integration/lib.sh does
if [ -n "${ASAN_OPTIONS:-}" ]; then
  export ASAN_OPTIONS="$ASAN_OPTIONS:new_delete_type_mismatch=0"
  export LSAN_OPTIONS="${LSAN_OPTIONS:+$LSAN_OPTIONS:}suppressions=$(cd "$(dirname "$0")/../integration" && pwd)/lsan_fastdds.supp"
fi
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
expect() {  # expect STATUS ARGS...
  local want=$1 st=0
  shift
  "$CTL" "$@" >"$W/out" 2>"$W/err" || st=$?
  [ "$st" = "$want" ] || fail "fdi-ctl $*: exit $st, expected $want: $(cat "$W/out" "$W/err")"
}
expect 0 --help
grep -q "Exit status: 0 accepted, 1 refused" "$W/out" || fail "--help does not give the exit statuses"
for sub in clear recalibrate switch; do expect 0 "$sub" --help; done
expect 2
grep -q "A subcommand is required" "$W/err" || fail "no subcommand: $(cat "$W/err")"
expect 2 clear
expect 2 switch gyro
expect 2 clear gyro --channel 64
expect 2 clear gyro --channel x
expect 2 --timeout 0 clear gyro
expect 2 --domain 300 clear gyro
expect 2 recalibrate gyro extra
printf 'security:\n  identity_ca: nowhere.pem\n' >"$W/sec.yaml"
expect 2 --security "$W/sec.yaml" clear gyro
grep -q "sec.yaml:" "$W/err" || fail "a bad --security file is not named: $(cat "$W/err")"
t0=$(date +%s%N)
expect 3 --domain "$DOMAIN" --timeout 1 clear gyro
ms=$(( ($(date +%s%N) - t0) / 1000000 ))
(( ms >= 900 && ms < 5000 )) || fail "no service: gave up after $ms ms (--timeout 1)"
grep -q "no service reads commands on domain $DOMAIN" "$W/err" || fail "no service: $(cat "$W/err")"
echo "PASS: fdi-ctl --help 0, usage errors 2, bad security file 2, no service 3 after $ms ms"
