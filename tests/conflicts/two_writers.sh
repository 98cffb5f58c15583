#!/usr/bin/env bash
# Conflicting sources without security.
# GIVEN a service without security, WHEN two fdi-sim processes with different seeds publish the
# same group at the same time (domain A), THEN health shows REASON_CONFLICTING_SOURCES (4096)
# on the channels and rejected.conflicting > 0, the service logs the conflict, and once the
# second writer stops the bit clears (after the 1 s hold) and the service says so.
# AND with one fdi-sim alone (domain B, at the same time), never: no bit, conflicting 0, no line.
# usage: two_writers.sh BUILD_DIR CONFIG_DIR DOMAIN_A DOMAIN_B
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
DOMAIN_B=$4
GROUP="$CONFIGS/groups/aux_sensor.yaml"
CONFLICT_BIT=4096
service_config "$WORK/service.yaml" "$GROUP" 300
steady_scenario "$WORK/sim_a.yaml" writer-a 12 11 "$GROUP"
steady_scenario "$WORK/sim_b.yaml" writer-b 12 12 "$GROUP"
steady_scenario "$WORK/alone.yaml" alone 8 13 "$GROUP"

# the health lines of one monitor's output
health_lines() { grep '"type":"health","group_id":"gyro"' "$WORK/$1.out" || true; }
# how many channels of a health line carry the conflict bit
flagged() {
  local n=0 r
  for r in $(grep -o '"reason_mask":[0-9]*' <<<"$1" | sed 's/.*://'); do
    (( r & CONFLICT_BIT )) && n=$((n + 1))
  done
  echo "$n"
}

start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
start monitor "$MONITOR" --domain "$DOMAIN" --json --recovered-every 1000
start service_alone "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN_B"
start monitor_alone "$MONITOR" --domain "$DOMAIN_B" --json --recovered-every 1000
wait_for "$WORK/monitor.out" '"type":"health","group_id":"gyro"' 15
wait_for "$WORK/monitor_alone.out" '"type":"health","group_id":"gyro"' 15
# both writers wait for the service's reader, then start together (epochs from 0, real time)
start sim_a "$SIM" --scenario "$WORK/sim_a.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet
start sim_b "$SIM" --scenario "$WORK/sim_b.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet
start sim_alone "$SIM" --scenario "$WORK/alone.yaml" --domain "$DOMAIN_B" --wait-readers 1 --quiet

wait_for "$WORK/service.err" "group gyro: channel_id [0-9]+ receives different values for the same epoch from two writers \(epoch [0-9]+: [-0-9.e]+ vs [-0-9.e]+ deg/s\): conflicting sources; [0-9]+ so far" 20
sleep 1.5   # conflicts keep coming; a heartbeat (300 ms) or two later
h=$(health_lines monitor | tail -n 1)
[ -n "$h" ] || fail "no health from the service with two writers"
n_flagged=$(flagged "$h")
conflicting=$(field "$h" conflicting)
log "two writers: $n_flagged channel(s) flagged, conflicting $conflicting; $(grep -c 'conflicting sources;' "$WORK/service.err") warn line(s)"
(( n_flagged >= 3 )) || fail "two writers: only $n_flagged channel(s) carry REASON_CONFLICTING_SOURCES: $h"
(( conflicting > 0 )) || fail "two writers: rejected.conflicting is $conflicting: $h"
grep -q '"state":"SUSPECT"' <<<"$h" || fail "two writers: no channel SUSPECT: $h"
# rate limit: at most one warn line per second (about 3 s of conflicts so far)
warns=$(grep -c 'conflicting sources;' "$WORK/service.err")
(( warns <= 5 )) || fail "two writers: $warns warn lines in about 3 s (at most one per second)"

# the second writer stops: the bit clears after the hold, the service says so
stop sim_b
[ "$STOP_STATUS" = 0 ] || fail "fdi-sim (writer b) exited with $STOP_STATUS"
wait_for "$WORK/service.err" "group gyro: conflicting sources cleared \(none for 1 s; [0-9]+ conflicting sample\(s\) since start\)" 5
sleep 1
h=$(health_lines monitor | tail -n 1)
(( $(flagged "$h") == 0 )) || fail "writer b stopped: the bit is still set: $h"
grep -q '"state":"SUSPECT"' <<<"$h" && fail "writer b stopped: a channel is still SUSPECT: $h"

# one writer alone: never
wait_exit sim_alone 20
[ "$STOP_STATUS" = 0 ] || fail "fdi-sim (alone) exited with $STOP_STATUS"
sleep 0.5
n_health=$(health_lines monitor_alone | wc -l)
(( n_health >= 10 )) || fail "one writer: only $n_health health messages"
while IFS= read -r h; do
  (( $(flagged "$h") == 0 )) || fail "one writer: REASON_CONFLICTING_SOURCES set: $h"
  [ "$(field "$h" conflicting)" = 0 ] || fail "one writer: conflicting $(field "$h" conflicting): $h"
done < <(health_lines monitor_alone)
grep -q "conflicting sources" "$WORK/service_alone.err" && fail "one writer: the service logged conflicting sources"
grep -q '"type":"health","group_id":"gyro","state":"NOMINAL"' "$WORK/monitor_alone.out" || fail "one writer: never NOMINAL"

stop sim_a
for p in monitor monitor_alone service service_alone; do
  stop "$p"
  [ "$STOP_STATUS" = 0 ] || fail "$p exited with $STOP_STATUS"
done
log "PASS: two writers flagged ($n_flagged channels, $conflicting conflicting, cleared after writer b stopped); one writer: $n_health health messages, never flagged"
