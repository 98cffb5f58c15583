#!/usr/bin/env bash
# GIVEN three hosts (network namespaces on one bridge, multicast routed, UDPv4 only), WHEN
# fdi-sim runs on h1, fdi-service on h2 and fdi-monitor on h3 with Fast DDS's default (multicast)
# discovery, THEN they discover each other over the links, the monitor sees the group NOMINAL,
# then gyro sensor 3's 0.1 deg/s step (at 4 s) ISOLATED (channel_id 2), and no process opened a
# shared-memory port of the domain.
# usage: multicast_discovery.sh BUILD_DIR CONFIG_DIR DOMAIN
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
source "$(dirname "$0")/netns.sh"
netns_require
make_hosts 3
GROUP="$CONFIGS/groups/aux_sensor.yaml"
service_config "$WORK/service.yaml" "$GROUP"
step_scenario "$WORK/scenario.yaml" multihost-multicast 8 16 "$GROUP" 4.0
t0=$(date +%s%N)
start_on service h2 "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
start_on monitor h3 "$MONITOR" --domain "$DOMAIN" --json
wait_for "$WORK/monitor.out" '"type":"health","group_id":"gyro"' 15
t_match=$(( ($(date +%s%N) - t0) / 1000000 ))
start_on sim h1 "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet
wait_for "$WORK/monitor.out" '"group_id":"gyro","state":"NOMINAL"' 15
no_domain_shm
iso=$(wait_for_after "$WORK/monitor.out" 0 '"group_id":"gyro","state":"ISOLATED"' 15)
grep -q '"isolated_channels":\[2\]' <<<"$iso" || fail "isolated something else than channel_id 2: $iso"
grep -q "NOMINAL -> FAULT_DETECTED" "$WORK/service.err" || fail "no NOMINAL -> FAULT_DETECTED in the service log"
wait_exit sim 15
[ "$STOP_STATUS" = 0 ] || fail "fdi-sim exited with $STOP_STATUS"
stop monitor
stop service
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"
log "PASS: sim on h1, service on h2, monitor on h3 (multicast discovery over the bridge, UDPv4 only): health on h3 $t_match ms after the service started, NOMINAL, then channel_id 2 ISOLATED"
