#!/usr/bin/env bash
# Kill/restart cycles of a publisher under one running service: how long until the group is
# NOMINAL again after each restart (docs/wire-contract.md, "Restarts"). A program, not a test.
# usage: bench/restart_cycles.sh BUILD_DIR CYCLES DOMAIN [PINNED_ID]
#   no PINNED_ID: each simulator draws its participant id (what the tools do);
#   PINNED_ID:    every simulator gets an XML profile fixing that participantID, so each restart
#                 takes the killed one's ports: what Fast DDS's lowest free id does after a crash
#                 (the baseline).
# Prints one line per restart, then the median, the 90th percentile and the maximum (nearest
# rank), and the restarts not NOMINAL within 15 s with their 95 % Clopper-Pearson interval
# (`fdi-montecarlo interval`, so the build needs fdi-montecarlo too).
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
[ $# -ge 3 ] || { echo "usage: $0 BUILD_DIR CYCLES DOMAIN [PINNED_ID]" >&2; exit 2; }
build=$1 cycles=$2 domain=$3 pinned=${4:-}
source "$here/../tests/integration/lib.sh" "$build" "$here/../configs" "$domain"
trap - ERR
set +e
GROUP="$CONFIGS/groups/five_main.yaml"
service_config "$WORK/service.yaml" "$GROUP" 1000 200
steady_scenario "$WORK/scenario.yaml" restart-cycles 3600 7 "$GROUP"
profile=()
if [ -n "$pinned" ]; then
  cat >"$WORK/pinned.xml" <<XML
<?xml version="1.0" encoding="UTF-8" ?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="pinned" is_default_profile="true"><rtps><participantID>$pinned</participantID></rtps></participant>
</profiles>
XML
  profile=(env "FASTRTPS_DEFAULT_PROFILES_FILE=$WORK/pinned.xml")
fi
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
start monitor "$MONITOR" --domain "$DOMAIN" --json --recovered-every 1000
wait_for "$WORK/monitor.out" '"type":"health","group_id":"gyro"' 15
times=() lost=0
for i in $(seq 0 "$cycles"); do
  from=$(wc -l <"$WORK/monitor.out")
  t0=$(date +%s%N)
  start sim "${profile[@]}" "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet
  hit=""
  for _ in $(seq 300); do
    hit=$(tail -n +$((from + 1)) "$WORK/monitor.out" | grep -m1 '"group_id":"gyro","state":"NOMINAL"')
    [ -n "$hit" ] && break
    sleep 0.05
  done
  if [ "$i" -gt 0 ]; then   # start 0 is the first start, not a restart
    if [ -n "$hit" ]; then
      ms=$(( ($(field "$hit" received_ns) - t0) / 1000000 ))
      times+=("$ms")
      echo "restart $i: NOMINAL after $ms ms"
    else
      lost=$((lost + 1))
      echo "restart $i: not NOMINAL within 15 s"
    fi
  fi
  sleep 1
  stop sim KILL 2>/dev/null
  sleep 0.3
done
stop monitor
stop service
clean_domain_shm
# median / p90 / max of the recovery times (nearest rank), the lost ones with their interval
printf '%s\n' "${times[@]}" | sort -n | awk -v n="$cycles" 'NF { t[++k] = $1 }
  END { m = k ? t[int(0.5 * (k - 1) + 1.5)] : "-"; p = k ? t[int(0.9 * (k - 1) + 1.5)] : "-"
        printf "restarts: %d; NOMINAL again: median %s ms, p90 %s ms, max %s ms\n", n, m, p, k ? t[k] : "-" }'
echo "not NOMINAL within 15 s: $("$BUILD/bin/fdi-montecarlo" interval "$lost" "$cycles")"
