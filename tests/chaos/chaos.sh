#!/usr/bin/env bash
# Chaos. GIVEN four hosts from network namespaces (tests/multihost/netns.sh):
# fdi-sim on h1, a primary fdi-service on h2 (ownership strength 20, state_dir), a hot standby
# on h3 (10, its own state_dir), fdi-monitor --json on h4, and gyro sensor 3 (channel_id 2)
# isolated after a step early in the run (latched), WHEN a seeded random sequence of events
# runs, each of: SIGKILL + restart of the primary, the standby, the monitor or the simulator (a
# restarted simulator's sensor 3 is faulty from its first epoch), a link flap (cut 2 s, then
# restored) of h1, h2 or h3, THEN after every event, once it is over (restarted / restored),
# within the health deadline (2 x heartbeat_ms + 1 s):
#   - health from some instance arrives at the monitor (the time is printed);
#   - no crash: every process not killed by the test is alive (and the killed exit 137);
#   - no isolation lost: every health line any monitor printed since the isolation lists
#     channel_id 2 in isolated_channels (its state may be STALE while the samples are cut);
#   - every state change logged: each state the monitor got from an instance ('from') other
#     than the start's STALE is the target of a "group gyro: A -> B" line in that instance's
#     logs, or of its restored / adopted isolation.
# One line per event. At the end every process stops on SIGINT with exit status 0.
# The seed is printed (FDI_CHAOS_SEED=N repeats a sequence). FDI_CHAOS_BROKEN=1 runs the
# same events against a deployment the invariants must catch: one instance, no state_dir, no
# standby (strength 0): a restarted service forgets the isolation (the test must fail).
# Root only (ip netns): otherwise SKIP, exit 77.
# usage: chaos.sh BUILD_DIR CONFIG_DIR DOMAIN
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
source "$(dirname "$0")/../multihost/netns.sh"
netns_require
SEED=${FDI_CHAOS_SEED:-$(( $(date +%s%N) % 100000 ))}
BROKEN=${FDI_CHAOS_BROKEN:-0}
RANDOM=$SEED
log "chaos: seed $SEED (FDI_CHAOS_SEED=$SEED repeats this sequence)$([ "$BROKEN" = 1 ] && echo ', BROKEN deployment: one instance, no state_dir')"
make_hosts 4
GROUP="$CONFIGS/groups/aux_sensor.yaml"
HEARTBEAT_MS=500
DEADLINE_MS=$(( 2 * HEARTBEAT_MS + 1000 ))
FLAP_S=2

instance_config() {  # instance_config FILE NAME STRENGTH
  service_config "$1" "$GROUP" "$HEARTBEAT_MS"
  sed -i "s/name: it-service/name: $2/" "$1"
  if [ "$BROKEN" = 1 ]; then return 0; fi
  mkdir -p "$WORK/state-$2"
  cat >>"$1" <<YAML
  ownership_strength: $3
  takeover_warmup_ms: 1000
  state_dir: state-$2
YAML
}
instance_config "$WORK/primary.yaml" primary 20
instance_config "$WORK/standby.yaml" standby 10
# the first simulator: sensor 3 steps at 1.5 s; a restarted one: the sensor is still broken
step_scenario "$WORK/scenario.yaml" chaos 300 "$SEED" "$GROUP" 1.5
step_scenario "$WORK/scenario_restart.yaml" chaos-restart 300 "$((SEED + 1))" "$GROUP" 0.0

declare -A HOST=([sim]=h1 [primary]=h2 [standby]=h3 [monitor]=h4)
declare -A GEN=([sim]=0 [primary]=0 [standby]=0 [monitor]=0)
ROLES=(sim primary standby monitor)
[ "$BROKEN" = 1 ] && ROLES=(sim primary monitor)
has_role() { [[ " ${ROLES[*]} " == *" $1 "* ]]; }
cur() { echo "$1_${GEN[$1]}"; }          # lib.sh name of the role's running process
MON_OUT() { echo "$WORK/$(cur monitor).out"; }

launch() {  # launch ROLE: a new incarnation of the role on its host
  local role=$1
  GEN[$role]=$(( GEN[$role] + 1 ))
  case $role in
    primary | standby) start_on "$(cur "$role")" "${HOST[$role]}" "$SERVICE" --config "$WORK/$role.yaml" --domain "$DOMAIN" ;;
    monitor) start_on "$(cur monitor)" h4 "$MONITOR" --domain "$DOMAIN" --json --recovered-every 10 ;;
    sim)
      if [ "${GEN[sim]}" = 1 ]; then
        start_on "$(cur sim)" h1 "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers "$(( ${#ROLES[@]} - 2 ))" --quiet
      else
        start_on "$(cur sim)" h1 "$SIM" --scenario "$WORK/scenario_restart.yaml" --domain "$DOMAIN" --quiet
      fi ;;
  esac
}

# all health lines of every monitor so far: "file received_ns from state [isolated]"
health_rows() {
  local f
  for f in "$WORK"/monitor_*.out; do
    grep '"type":"health","group_id":"gyro"' "$f" |
      sed -E "s|.*\"state\":\"([A-Z_]+)\".*\"received_ns\":([0-9]+).*\"isolated_channels\":\[([0-9,]*)\].*\"from\":\"([^\"]*)\".*|$(basename "$f") \2 \4 \1 [\3]|" || true
  done
}

ISOLATED_NS=0   # received_ns of the first health saying channel_id 2 is isolated
check_invariants() {  # check_invariants EVENT_TEXT: fails with what broke
  local what=$1 role name rows bad state from states logs s
  for role in "${ROLES[@]}"; do
    name=$(cur "$role")
    kill -0 "$(pid_of "$name")" 2>/dev/null || fail "after '$what': $name (not killed by the test) is gone: $(tail -n 3 "$WORK/$name.err")"
  done
  rows=$(health_rows)
  bad=$(awk -v t="$ISOLATED_NS" '$2 >= t && $5 !~ /(\[|,)2(,|\])/' <<<"$rows")
  [ -z "$bad" ] || fail "after '$what': isolation lost, health without channel_id 2 isolated (file received_ns from state isolated): $(head -n 5 <<<"$bad")"
  # every state the monitor got from an instance is one that instance logged a change to
  for from in $(awk '{print $3}' <<<"$rows" | sort -u); do
    case $from in primary | standby) ;; *) fail "after '$what': health from an unknown writer '$from'" ;; esac
    logs=$(cat "$WORK/$from"_*.err)
    states=$(awk -v w="$from" '$3 == w {print $4}' <<<"$rows" | sort -u)
    for s in $states; do
      [ "$s" = STALE ] && continue
      grep -Eq "group gyro: [A-Z_]+ -> $s( |$)" <<<"$logs" && continue
      [ "$s" = ISOLATED ] && grep -Eq "group gyro: (restored|adopted) (the )?isolation" <<<"$logs" && continue
      fail "after '$what': the monitor got $s from '$from', which no log of '$from' says the group changed to"
    done
  done
}

# ---- start: services, monitor, simulator; the fault isolated by every instance
for role in primary standby monitor; do has_role "$role" && launch "$role"; done
wait_for "$(MON_OUT)" '"type":"health","group_id":"gyro"' 20
launch sim
wait_for "$(MON_OUT)" '"group_id":"gyro","state":"ISOLATED"' 20
for role in primary standby; do
  has_role "$role" && wait_for "$WORK/$(cur "$role").err" "isolated sensor 3 \(channel_id 2\)" 10
done
no_domain_shm
# (one grep -m1 reading the file: under pipefail, a writer cut off by an early exit fails the line)
ISOLATED_NS=$(grep -E -m1 '"type":"health","group_id":"gyro".*"isolated_channels":\[([0-9]+,)*2[],]' "$(MON_OUT)" | sed -E 's/.*"received_ns":([0-9]+).*/\1/')
[ -n "$ISOLATED_NS" ] || fail "no health with channel_id 2 isolated"
check_invariants start
log "chaos: sensor 3 (channel_id 2) isolated; hosts: sim h1, primary h2, standby h3, monitor h4"

# ---- the sequence: each kind once, in a seeded order, then 2-4 more drawn at random
KINDS=(kill_primary kill_standby kill_monitor kill_sim flap_h1 flap_h2 flap_h3)
EVENTS=()
pool=("${KINDS[@]}")
while [ ${#pool[@]} -gt 0 ]; do
  i=$(( RANDOM % ${#pool[@]} ))
  EVENTS+=("${pool[$i]}")
  pool=("${pool[@]:0:$i}" "${pool[@]:$((i + 1))}")
done
extra=$(( 2 + RANDOM % 3 ))  # here, not in a $(...): a subshell draws from a reseeded generator
for _ in $(seq "$extra"); do EVENTS+=("${KINDS[$(( RANDOM % ${#KINDS[@]} ))]}"); done
log "chaos: ${#EVENTS[@]} events: ${EVENTS[*]}"

n=0
for ev in "${EVENTS[@]}"; do
  n=$(( n + 1 ))
  role=""
  case $ev in
    kill_*)
      role=${ev#kill_}
      if ! has_role "$role"; then
        log "event $n/${#EVENTS[@]} $ev: no $role in this deployment, skipped"
        continue
      fi
      old=$(cur "$role")
      stop "$old" KILL
      [ "$STOP_STATUS" = 137 ] || fail "$old exited with $STOP_STATUS before its SIGKILL took effect (137 expected)"
      launch "$role" ;;
    flap_*)
      host=${ev#flap_}
      cut "$host"
      sleep "$FLAP_S"
      restore "$host" ;;
  esac
  t_over=$(date +%s%N)
  mon=$(MON_OUT)
  # the first health received after the event is over (a restarted monitor: its first line)
  hit=""
  while (( ($(date +%s%N) - t_over) / 1000000 <= DEADLINE_MS * TIME_SCALE )); do
    hit=$(grep '"type":"health","group_id":"gyro"' "$mon" 2>/dev/null | awk -v t="$t_over" -F'"received_ns":' '{split($2, a, ","); if (a[1] > t) {print; exit}}' || true)
    [ -n "$hit" ] && break
    sleep 0.05
  done
  [ -n "$hit" ] || fail "event $n $ev: no health at the monitor within the deadline ($DEADLINE_MS ms) after the event was over"
  after_ms=$(( ($(field "$hit" received_ns) - t_over) / 1000000 ))
  # the deadline's whole window given, then the checks
  while (( ($(date +%s%N) - t_over) / 1000000 < DEADLINE_MS )); do sleep 0.05; done
  check_invariants "event $n $ev"
  log "event $n/${#EVENTS[@]} $ev: health ${after_ms} ms after it was over, from $(field "$hit" from) ($(field "$hit" state)); all alive, isolation kept ($(health_rows | wc -l) health lines), state changes logged"
  sleep "$(( RANDOM % 2 )).$(( RANDOM % 10 ))"
done

# ---- the end: the group served again (the last event may have cut the samples), then everyone
# stops cleanly
wait_for_after "$(MON_OUT)" "$(wc -l <"$(MON_OUT)")" '"type":"health","group_id":"gyro","state":"ISOLATED"' 10 >/dev/null
check_invariants end
for role in sim monitor standby primary; do
  has_role "$role" || continue
  stop "$(cur "$role")" INT
  [ "$STOP_STATUS" = 0 ] || fail "$(cur "$role") exited with $STOP_STATUS on SIGINT"
done
log "PASS: seed $SEED, ${#EVENTS[@]} events (${EVENTS[*]}): after each, health within $DEADLINE_MS ms, no crash, channel_id 2 isolated in all $(health_rows | wc -l) health lines, every state change logged"
