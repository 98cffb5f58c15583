#!/usr/bin/env bash
# GIVEN four hosts with no multicast route (a network without multicast; UDPv4 only), WHEN
# fdi-service (h2) and fdi-monitor (h3) run with Fast DDS's default discovery, THEN they never
# match (no health on h3 in 4 s: SPDP's multicast reaches nobody). WHEN a Fast DDS Discovery
# Server runs on h4 (`fastdds discovery -i 0 -l <h4> -p 11811`) and every process is its client
# (ROS_DISCOVERY_SERVER=<h4>:11811), THEN fdi-sim on h1, the service and the monitor match through
# it, the monitor sees NOMINAL, then gyro sensor 3's step ISOLATED (channel_id 2).
# usage: discovery_server.sh BUILD_DIR CONFIG_DIR DOMAIN
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
source "$(dirname "$0")/netns.sh"
netns_require
command -v fastdds >/dev/null || fail "no fastdds tool (Debian package fastdds-tools)"
make_hosts 4 --no-multicast
GROUP="$CONFIGS/groups/aux_sensor.yaml"
service_config "$WORK/service.yaml" "$GROUP"
step_scenario "$WORK/scenario.yaml" multihost-discovery-server 8 17 "$GROUP" 4.0
unset ROS_DISCOVERY_SERVER

# ---- without the server: nothing matches
start_on service0 h2 "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
start_on monitor0 h3 "$MONITOR" --domain "$DOMAIN" --json
sleep 4
grep -q '"type":"health"' "$WORK/monitor0.out" && fail "the monitor matched the service without multicast and without a server: $(tail -n 1 "$WORK/monitor0.out")"
stop monitor0
stop service0
[ "$STOP_STATUS" = 0 ] || fail "fdi-service (no server) exited with $STOP_STATUS"
log "without a discovery server: no health on h3 in 4 s"

# ---- with the server on h4: every process its client
SERVER="$(host_ip h4):11811"
start_on server h4 fastdds discovery -i 0 -l "$(host_ip h4)" -p 11811
wait_for "$WORK/server.out" "Server is running" 10
export ROS_DISCOVERY_SERVER="$SERVER"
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
wait_exit sim 15
[ "$STOP_STATUS" = 0 ] || fail "fdi-sim exited with $STOP_STATUS"
stop monitor
stop service
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"
stop_tree server
grep -q "Server shut down" "$WORK/server.out" || fail "the discovery server did not shut down on SIGINT"
log "PASS: no multicast: no match without a server; with fastdds discovery on h4 ($SERVER): health on h3 $t_match ms after the service started, NOMINAL, channel_id 2 ISOLATED"
