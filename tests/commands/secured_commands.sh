#!/usr/bin/env bash
# Operator commands on a secured domain (scripts/make-pki.sh, no allow_unsecured_commands).
# GIVEN the service (service role), the simulator (sensor role) and a monitor (monitor role),
# and gyro sensor 3 isolated after a step, WHEN fdi-ctl with the operator identity clears it,
# THEN the reply is ACCEPTED, its sender is the operator's subject name, and the service logs
# the command with that name. WHEN fdi-ctl runs with the monitor identity, THEN the access
# control refuses its command writer: one line saying so, exit 1, and nothing changes. An
# fdi-ctl without credentials finds no service at all (exit 3).
# usage: secured_commands.sh BUILD_DIR CONFIG_DIR DOMAIN
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
MAKE_PKI="$(cd "$(dirname "$0")/../.." && pwd)/scripts/make-pki.sh"
CTL="$BUILD/bin/fdi-ctl"
GROUP="$CONFIGS/groups/aux_sensor.yaml"
bash "$MAKE_PKI" "$WORK/pki" --domain "$DOMAIN" >/dev/null 2>&1 || fail "make-pki.sh failed"
mkdir -p "$WORK/state"
service_config "$WORK/service.yaml" "$GROUP"
cat >>"$WORK/service.yaml" <<YAML
  security: $WORK/pki/service.yaml
  state_dir: state
YAML
cat >"$WORK/scenario.yaml" <<YAML
scenario:
  name: secured-commands
  duration_s: 40
  real_time: true
  start_delay_s: 0
  seed: 17
  trajectory: thesis_eq_4_1
  groups:
    - id: gyro
      config: $GROUP
      faults: [{type: step, channel: 3, onset_s: 1.5, duration_s: 2.0, magnitude_deg_s: 0.1}]
YAML
STATE_FILE="$WORK/state/it-service.gyro.state"
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
start monitor "$MONITOR" --domain "$DOMAIN" --json --recovered-every 100 --security "$WORK/pki/monitor.yaml"
wait_for "$WORK/monitor.out" '"type":"health","group_id":"gyro"' 20
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet --security "$WORK/pki/sensor.yaml"
wait_for "$WORK/monitor.out" '"group_id":"gyro","state":"ISOLATED"' 20
t_iso=$(date +%s%N)
grep -qE '^isolated 2$' "$STATE_FILE" || fail "state file: $(grep -E '^isolated( |$)' "$STATE_FILE")"
# the fault lasts 2.0 s from an onset before the isolation, so it is over 2.0 s after the
# isolation was seen (not counted from the simulator's launch: --wait-readers and the secured
# handshakes delay its first epoch by a varying time; counted that way, the clear once came
# while the step was still on and the channel was isolated again)
while (( ($(date +%s%N) - t_iso) / 1000000 < 2500 )); do sleep 0.1; done

# the monitor identity: its permissions deny fdi/command
st=0
"$CTL" --domain "$DOMAIN" --timeout 5 --security "$WORK/pki/monitor.yaml" clear gyro >"$WORK/denied.out" 2>"$WORK/denied.err" || st=$?
log "fdi-ctl as monitor: exit $st: $(cat "$WORK/denied.err")"
[ "$st" = 1 ] || fail "fdi-ctl with the monitor identity exited $st (expected 1)"
[ "$(grep -c 'fdi-ctl:' "$WORK/denied.err")" = 1 ] && grep -q "this identity may not send commands" "$WORK/denied.err" ||
  fail "not one clear line: $(cat "$WORK/denied.err")"
[ -s "$WORK/denied.out" ] && fail "a reply to the monitor identity: $(cat "$WORK/denied.out")"
grep -q "command .*CLEAR_ISOLATION" "$WORK/service.err" && fail "the service saw the monitor identity's command"
grep -qE '^isolated 2$' "$STATE_FILE" || fail "the isolation changed after the monitor's attempt"

# the operator identity
lines=$(wc -l <"$WORK/monitor.out")
st=0
# (20 s: secured discovery and the handshakes on a loaded 2-core CI machine; in one of ten
# runs here the operator's fdi-ctl did not match the service in 10 s, during the whole suite)
"$CTL" --domain "$DOMAIN" --timeout 20 --security "$WORK/pki/operator.yaml" clear gyro --channel 2 >"$WORK/op.out" 2>"$WORK/op.err" || st=$?
log "fdi-ctl as operator: exit $st: $(cat "$WORK/op.out" "$WORK/op.err")"
[ "$st" = 0 ] || fail "fdi-ctl with the operator identity exited $st"
grep -q "ACCEPTED: released sensor 3 (channel_id 2)" "$WORK/op.out" || fail "operator's reply"
grep -q "sender as the service saw it: .*CN=fdi-operator" "$WORK/op.out" || fail "the reply's sender is not the operator's subject"
grep -qE "command [^ ]+ from [^:]*CN=fdi-operator[^:]*: CLEAR_ISOLATION group gyro channel_id 2: ACCEPTED" "$WORK/service.err" ||
  fail "no command line with the operator's subject name in the service log"
grep -qE '^isolated$' "$STATE_FILE" || fail "state file after the clear: $(grep -E '^isolated( |$)' "$STATE_FILE")"
wait_for_after "$WORK/monitor.out" "$lines" '"group_id":"gyro","state":"NOMINAL"' 10 >/dev/null

# no credentials at all: the secured service is not even discovered (after the operator's
# command, so that nothing of this participant is in the way of the operator's)
st=0
"$CTL" --domain "$DOMAIN" --timeout 2 clear gyro >"$WORK/open.out" 2>&1 || st=$?
[ "$st" = 3 ] || fail "fdi-ctl without credentials exited $st (expected 3, no service): $(cat "$WORK/open.out")"

stop sim
stop monitor
stop service
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"
clean_domain_shm
log "PASS: secured: operator's clear accepted (sender $(grep -o 'sender as the service saw it: [^)]*' "$WORK/op.out" | cut -d: -f2-)), monitor identity refused its writer, no credentials: no service"
