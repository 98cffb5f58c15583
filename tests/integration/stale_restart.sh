#!/usr/bin/env bash
# GIVEN a running simulator and service (deadline 200 ms), WHEN the simulator is killed with
# SIGKILL, THEN the group turns STALE within the deadline (plus processing slack); WHEN it is
# restarted (epochs from 0 again) while the service still holds the dead participant (for
# its 1 s lease), THEN the group is NOMINAL again within 10 s. Three kills and restarts.
# Each restarted simulator must also have drawn a participant id other than the killed one's
# (all 3 may not, by chance, 1 in 100 each: at least 2 of 3 must). With Fast DDS's lowest free
# id it took the dead one's ports, was matched only after 1-5 s, and now and then never
# (docs/wire-contract.md, "Restarts"; bench/restart_cycles.sh measures both).
# usage: stale_restart.sh BUILD_DIR CONFIG_DIR DOMAIN
source "$(dirname "$0")/lib.sh" "$1" "$2" "$3"
GROUP="$CONFIGS/groups/five_main.yaml"
DEADLINE_MS=200
service_config "$WORK/service.yaml" "$GROUP" 1000 "$DEADLINE_MS"
steady_scenario "$WORK/scenario.yaml" stale-restart 60 7 "$GROUP"
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
start monitor "$MONITOR" --domain "$DOMAIN" --json --recovered-every 1000
wait_for "$WORK/monitor.out" '"type":"health","group_id":"gyro"' 15
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet
wait_for "$WORK/monitor.out" '"group_id":"gyro","state":"NOMINAL"' 15
# the participant id a simulator asked for (its first log line)
sim_id() {
  wait_for "$WORK/sim.err" 'participant id -?[0-9]+ requested' 10
  grep -oE 'participant id -?[0-9]+ requested' "$WORK/sim.err" | grep -oE -- '-?[0-9]+'
}
ids=("$(sim_id)")
recoveries_ms=()
for round in 1 2 3; do
  sleep 1
  lines_before=$(wc -l <"$WORK/monitor.out")
  t_kill=$(date +%s%N)
  stop sim KILL
  # A kill in the middle of an epoch leaves it incomplete: the alignment timeout (50 ms) closes
  # it and the group is STALE at once, its missing channels with REASON_TIMEOUT (1) or, after a
  # gap, REASON_WARMING_UP (2048). Whichever comes first must say why, and the deadline-missed
  # reason (2) must follow within the deadline.
  first=$(wait_for_after "$WORK/monitor.out" "$lines_before" '"group_id":"gyro","state":"STALE"' 5)
  grep -qE '"reason_mask":[1-9]' <<<"$first" || fail "round $round: STALE health without any channel's reason: $first"
  if grep -q '"reason_mask":2,' <<<"$first"; then order="DDS deadline first"; else order="own timer first, deadline reason published after"; fi
  stale=$(wait_for_after "$WORK/monitor.out" "$lines_before" '"group_id":"gyro","state":"STALE".*"reason_mask":2,' 5)
  rx=$(field "$stale" received_ns)
  ms=$(( (rx - t_kill) / 1000000 ))
  (( ms <= DEADLINE_MS + 300 )) || fail "round $round: STALE with the deadline-missed reason seen $ms ms after the kill (deadline $DEADLINE_MS ms)"
  log "round $round: STALE $ms ms after SIGKILL ($order)"
  lines_before=$(wc -l <"$WORK/monitor.out")
  t_start=$(date +%s%N)
  start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet
  back=$(wait_for_after "$WORK/monitor.out" "$lines_before" '"group_id":"gyro","state":"NOMINAL"' 10)
  rec=$(( ($(field "$back" received_ns) - t_start) / 1000000 ))
  ids+=("$(sim_id)")
  log "round $round: NOMINAL $rec ms after the restart (participant id ${ids[round - 1]} killed, ${ids[round]} started)"
  recoveries_ms+=("$rec")
done
same=0
for round in 1 2 3; do [ "${ids[round]}" = "${ids[round - 1]}" ] && same=$((same + 1)); done
(( same <= 1 )) || fail "$same of 3 restarted simulators asked for the killed one's participant id (ids ${ids[*]})"
stop sim
stop monitor
stop service
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"
clean_domain_shm
log "PASS: 3 kills, each STALE within the deadline ($DEADLINE_MS ms); NOMINAL again ${recoveries_ms[*]} ms after each restart; participant ids ${ids[*]}"
