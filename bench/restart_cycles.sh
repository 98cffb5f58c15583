#!/usr/bin/env bash
# Kill/restart cycles of a publisher under one running service: how long until the group is
# NOMINAL again after each restart (docs/wire-contract.md, "Restarts"). A program, not a test.
# usage: bench/restart_cycles.sh BUILD_DIR CYCLES DOMAIN [PINNED_ID]
#   no PINNED_ID: each simulator draws its participant id (what the tools do);
#   PINNED_ID:    every simulator gets an XML profile fixing that participantID, so each restart
#                 takes the killed one's ports: what Fast DDS's lowest free id does after a crash
#                 (the baseline).
# Prints one line per restart, then the median, the 90th percentile, the maximum, and the
# restarts not NOMINAL within 15 s, with their 95 % Clopper-Pearson interval.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
[ $# -ge 3 ] || { echo "usage: $0 BUILD_DIR CYCLES DOMAIN [PINNED_ID]" >&2; exit 2; }
build=$1 cycles=$2 domain=$3 pinned=${4:-}
source "$here/../tests/integration/lib.sh" "$build" "$here/../configs" "$domain"
trap - ERR
set +e
GROUP="$CONFIGS/groups/five_main.yaml"
service_config "$WORK/service.yaml" "$GROUP" 1000 200
cat >"$WORK/scenario.yaml" <<YAML
scenario:
  name: restart-cycles
  duration_s: 3600
  real_time: true
  start_delay_s: 0
  seed: 7
  trajectory: {constant_deg_s: [0.1, 0.2, 0.3]}
  groups:
    - {id: gyro, config: $GROUP}
YAML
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
wait_for "$WORK/monitor.out" '"type":"health","group":"gyro"' 15
times=() lost=0
for i in $(seq 0 "$cycles"); do
  from=$(wc -l <"$WORK/monitor.out")
  t0=$(date +%s%N)
  start sim "${profile[@]}" "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet
  hit=""
  for _ in $(seq 300); do
    hit=$(tail -n +$((from + 1)) "$WORK/monitor.out" | grep -m1 '"group":"gyro","state":"NOMINAL"')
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
printf '%s\n' "${times[@]}" | python3 -c '
import sys, math
t = sorted(int(x) for x in sys.stdin.read().split())
n_lost, n = int(sys.argv[1]), int(sys.argv[2])
def q(p): return t[min(len(t) - 1, int(round(p * (len(t) - 1))))] if t else float("nan")
def cdf(k, n, p): return sum(math.comb(n, i) * p**i * (1 - p)**(n - i) for i in range(k + 1))
def solve(f, target):  # f increasing in p on [0, 1]
    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if f(mid) < target else (lo, mid)
    return (lo + hi) / 2
lo = 0.0 if n_lost == 0 else solve(lambda p: 1 - cdf(n_lost - 1, n, p), 0.025)
hi = 1.0 if n_lost == n else solve(lambda p: -cdf(n_lost, n, p), -0.025)
print(f"restarts: {n}; NOMINAL again: median {q(0.5)} ms, p90 {q(0.9)} ms, max {t[-1] if t else 0} ms")
print(f"not NOMINAL within 15 s: {n_lost} of {n} = {100 * n_lost / n:.1f} % [95 % CP {100 * lo:.1f}, {100 * hi:.1f}]")
' "$lost" "$cycles"
