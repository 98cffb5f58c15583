#!/usr/bin/env bash
# fdi-service, fdi-sim and fdi-monitor: --help, bad arguments and bad config files give a
# clear one-line error and exit status 2 (config errors name file:line and key).
# usage: dds_tools_cli.sh BUILD_DIR CONFIG_DIR
set -euo pipefail
B=$1
C=$(cd "$2" && pwd)
SERVICE=$B/service/fdi-service SIM=$B/simulator/fdi-sim MONITOR=$B/monitor/fdi-monitor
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
for t in "$SERVICE" "$SIM" "$MONITOR"; do
  expect_status 0 "^usage: $(basename "$t")" "$t" --help
  expect_status 2 "unknown argument '--bogus'" "$t" --bogus
  expect_status 2 "domain id from 0 to 232, got '999'" "$t" --domain 999
done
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
expect_status 2 "expected a positive number" "$SIM" --rate -3
expect_status 2 "expected seconds > 0" "$MONITOR" --duration abc
echo "PASS: dds tools CLI"
