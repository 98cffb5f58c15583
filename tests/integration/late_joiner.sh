#!/usr/bin/env bash
# GIVEN a service that has isolated a sensor and publishes health only on change (heartbeat
# set to 10 min, so nothing is re-sent), WHEN a monitor joins late, THEN it receives the
# current health (ISOLATED, sensor 2) at once: the stored one (TRANSIENT_LOCAL + KEEP_LAST 1 per
# group) or the one the service republishes when it sees a reader join (for VOLATILE readers),
# whichever comes first (a reader keeps the newest of a writer's samples: a republished one that
# arrives first makes it drop the stored one); which one it was is logged.
# usage: late_joiner.sh BUILD_DIR CONFIG_DIR DOMAIN
source "$(dirname "$0")/lib.sh" "$1" "$2" "$3"
GROUP="$CONFIGS/groups/aux_sensor.yaml"
service_config "$WORK/service.yaml" "$GROUP" 600000 400
step_scenario "$WORK/scenario.yaml" late-joiner 30 6 "$GROUP" 2 1.5
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet
wait_for "$WORK/service.err" "isolated sensor 2" 20
sleep 1   # the state is settled; with a 10 min heartbeat nothing is published any more
t0=$(date +%s%N)
start monitor "$MONITOR" --domain "$DOMAIN" --json --group gyro
wait_for "$WORK/monitor.out" '"type":"health"' 10
first=$(grep -m1 '"type":"health"' "$WORK/monitor.out")
rx=$(field "$first" received_ns)
wait_ms=$(( (rx - t0) / 1000000 ))
[ "$(field "$first" state)" = ISOLATED ] || fail "late joiner got state $(field "$first" state): $first"
[ "$(field "$first" isolated_channel)" = 1 ] || fail "late joiner got isolated channel $(field "$first" isolated_channel)"
sent=$(field "$first" timestamp_ns)
(( wait_ms < 3000 )) || fail "the late joiner got the health $wait_ms ms after it started"
(( sent < t0 )) && how="the stored state, written $(( (t0 - sent) / 1000000 )) ms before it started" ||
  how="republished for it $(( (sent - t0) / 1000000 )) ms after it started"
stop monitor
stop sim
stop service
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"
log "PASS: late joiner got ISOLATED/sensor 2 $wait_ms ms after its start: $how"
