#!/usr/bin/env bash
# fdi-service, fdi-sim, fdi-monitor and fdi-bench-dds: --help exits 0, an unknown option or a
# number that does not parse whole exits 2 with one error line (and the hint to --help); bad
# config files give a one-line error and exit status 2 (config errors name file:line and key).
# usage: dds_tools_cli.sh BUILD_DIR CONFIG_DIR
set -euo pipefail
B=$1
C=$(cd "$2" && pwd)
SERVICE=$B/bin/fdi-service SIM=$B/bin/fdi-sim MONITOR=$B/bin/fdi-monitor BENCH=$B/bin/fdi-bench-dds
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
expect_status() {  # expect_status STATUS PATTERN CMD...
  local want=$1 pattern=$2 got=0
  shift 2
  "$@" >"$W/out" 2>&1 || got=$?
  [ "$got" = "$want" ] || fail "'$*' exited $got, expected $want: $(head -c 400 "$W/out")"
  grep -Eq -- "$pattern" "$W/out" || fail "'$*' output lacks /$pattern/: $(head -c 400 "$W/out")"
}
usage_error() {  # usage_error PATTERN CMD...: exit 2, the error on the first line, the --help hint on the second
  local pattern=$1
  shift
  expect_status 2 "$pattern" "$@"
  head -n 1 "$W/out" | grep -Eq -- "$pattern" || fail "'$*': the first line lacks /$pattern/: $(head -c 400 "$W/out")"
  [ "$(wc -l <"$W/out")" = 2 ] || fail "'$*' printed more than the error and the hint: $(cat "$W/out")"
}
for t in "$SERVICE" "$SIM" "$MONITOR"; do
  expect_status 0 "Usage: $(basename "$t") \[OPTIONS\]" "$t" --help
  grep -q -- "--domain N" "$W/out" || fail "$(basename "$t") --help does not describe --domain"
  usage_error "not expected: --bogus" "$t" --bogus
  usage_error "domain id from 0 to 232, got '999'" "$t" --domain 999
  usage_error "domain id from 0 to 232, got '4x'" "$t" --domain 4x
  usage_error "--domain" "$t" --domain
done
expect_status 0 "Usage: fdi-bench-dds \[OPTIONS\] SUBCOMMAND" "$BENCH" --help
grep -q "relay" "$W/out" && grep -q "drive" "$W/out" || fail "fdi-bench-dds --help does not name its modes"
expect_status 0 "--rate HZ" "$BENCH" drive --help
usage_error "A subcommand is required" "$BENCH"
usage_error "not expected: --bogus" "$BENCH" drive --bogus
usage_error "not expected: 10 --rate" "$BENCH" relay --rate 10   # an option of drive only
usage_error "--rate: expected a positive number, got '1x'" "$BENCH" drive --rate 1x
usage_error "--channels: expected a whole number of channels from 1 to 64, got '2.5'" "$BENCH" drive --channels 2.5
usage_error "domain id from 0 to 232, got '4x'" "$BENCH" relay --domain 4x
# malformed numbers: the whole value must parse
usage_error "--wait-readers: expected a whole number of readers >= 1, got '2.5'" "$SIM" --wait-readers 2.5
usage_error "--deadline-ms: expected a whole number of ms >= 1, got '100ms'" "$SIM" --deadline-ms 100ms
usage_error "--rate: expected a positive number, got '50x'" "$SIM" --rate 50x
usage_error "--recovered-every: expected a whole number >= 1, got '1.5'" "$MONITOR" --recovered-every 1.5
usage_error "--duration: expected seconds > 0, got '3s'" "$MONITOR" --duration 3s
# the dashboard's address, the recording's options, the replay's file
usage_error "--web: cannot listen on 'nonsense': expected IPV4:PORT" "$MONITOR" --web nonsense
usage_error "--web: .*'70000' is not a port" "$MONITOR" --web 127.0.0.1:70000
usage_error "--record-samples requires --record" "$MONITOR" --record-samples
usage_error "--replay: File does not exist" "$SIM" --replay "$W/missing.mcap"
printf 'not a recording\n' >"$W/plain.mcap"
expect_status 2 "plain.mcap is not an MCAP file" "$SIM" --replay "$W/plain.mcap" --domain 232
expect_status 2 "--replay publishes a recording as it is" "$SIM" --replay "$W/plain.mcap" --scenario "$C/scenarios/step_fault_demo.yaml"
expect_status 1 "cannot create .*nowhere/x.mcap" "$MONITOR" --record "$W/nowhere/x.mcap" --duration 1 --domain 232
cat >"$W/bad_key.yaml" <<'YAML'
service:
  groups:
    - id: gyro
      config: x.yaml
      colour: blue
YAML
expect_status 2 "bad_key.yaml:5: key 'service.groups\[0\].colour': unknown key" "$SERVICE" --config "$W/bad_key.yaml"
cat >"$W/no_plugin.yaml" <<YAML
service:
  groups:
    - {id: gyro, config: $W/group.yaml}
YAML
sed "s#plugin: aux_sensor#plugin: no_such_strategy#; s#\.\./sensors/#$C/sensors/#" "$C/groups/aux_sensor.yaml" >"$W/group.yaml"
expect_status 2 "no_such_strategy" "$SERVICE" --config "$W/no_plugin.yaml"
[ "$(wc -l <"$W/out")" = 1 ] || fail "a missing plugin takes more than one line: $(cat "$W/out")"
cat >"$W/units.yaml" <<YAML
service:
  groups:
    - {id: accel, quantity: specific_force, config: $C/groups/aux_sensor.yaml}
YAML
expect_status 2 "units.yaml:3: key 'service.groups\[0\].config': the group's sensor models are not in m/s\^2" "$SERVICE" --config "$W/units.yaml"
expect_status 2 "cannot open file" "$SERVICE" --config "$W/missing.yaml"
cat >"$W/bad_scenario.yaml" <<YAML
scenario:
  name: x
  duration_s: 5
  groups:
    - id: gyro
      config: $C/groups/four_main.yaml
      faults: [{type: step, channel: 9, onset_s: 1, magnitude_deg_s: 0.1}]
YAML
expect_status 2 "bad_scenario.yaml:7: key 'scenario.groups\[0\].faults\[0\].channel': must be between 1 and 4" "$SIM" --scenario "$W/bad_scenario.yaml"
usage_error "expected a positive number, got '-3'" "$SIM" --rate -3
usage_error "expected seconds > 0, got 'abc'" "$MONITOR" --duration abc
echo "PASS: dds tools CLI"
