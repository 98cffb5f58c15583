#!/usr/bin/env bash
# Writes the configs of a sharded fleet (docs/service.md, "Fleets and sharding"): one scenario
# with a `fleet:` block of COUNT vehicles (ids PREFIX001.. as fdi-sim numbers them) and SHARDS
# service configs, each serving a contiguous block of the vehicles (the last block takes the
# remainder). Every service config names the same group config, relative to OUT.
#   scripts/fleet-configs.sh --count 100 --shards 2 --out configs/fleet
# Options: --count N (100), --shards K (2), --prefix P (veh), --domain D (0), --rate HZ (the
# group's own), --duration S (30), --group-config PATH (../groups/aux_sensor.yaml, as seen from
# OUT), --out DIR (required), --name NAME (fleet_N), --group-filter true|false (true).
set -euo pipefail
count=100 shards=2 prefix=veh domain=0 rate="" duration=30 group=../groups/aux_sensor.yaml out="" name="" filter=true
usage() { sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --count) count=$2; shift 2 ;;
    --shards) shards=$2; shift 2 ;;
    --prefix) prefix=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --rate) rate=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --group-config) group=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --name) name=$2; shift 2 ;;
    --group-filter) filter=$2; shift 2 ;;
    -h|--help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "fleet-configs.sh: unknown option '$1'" >&2; usage ;;
  esac
done
[ -n "$out" ] || { echo "fleet-configs.sh: --out DIR is required" >&2; usage; }
for v in count shards domain duration; do
  [[ "${!v}" =~ ^[0-9]+$ ]] || { echo "fleet-configs.sh: --$v '${!v}' is not a whole number" >&2; exit 2; }
done
[ "$count" -ge 1 ] && [ "$shards" -ge 1 ] && [ "$shards" -le "$count" ] ||
  { echo "fleet-configs.sh: need 1 <= --shards ($shards) <= --count ($count)" >&2; exit 2; }
[[ "$filter" == true || "$filter" == false ]] || { echo "fleet-configs.sh: --group-filter is true or false" >&2; exit 2; }
name=${name:-fleet_$count}
digits=${#count}
mkdir -p "$out"
id_of() { printf "%s%0${digits}d" "$prefix" "$1"; }

{
  echo "# Written by scripts/fleet-configs.sh: $count vehicles, one group each (ids $(id_of 1)..$(id_of "$count"))."
  echo "scenario:"
  echo "  name: $name"
  echo "  duration_s: $duration"
  echo "  real_time: true"
  [ -n "$rate" ] && echo "  rate_hz: $rate"
  echo "  start_delay_s: 2.0"
  echo "  seed: 16"
  echo "  trajectory: thesis_eq_4_1"
  echo "  fleet: {count: $count, id: $prefix, quantity: angular_rate, config: $group}"
} >"$out/scenario.yaml"

per=$((count / shards))
for k in $(seq 1 "$shards"); do
  first=$(((k - 1) * per + 1))
  last=$((k == shards ? count : k * per))
  f="$out/service_$k.yaml"
  {
    echo "# Written by scripts/fleet-configs.sh: shard $k of $shards, vehicles $(id_of "$first")..$(id_of "$last")."
    echo "service:"
    echo "  name: fleet-shard-$k"
    echo "  domain_id: $domain"
    echo "  log_level: info"
    echo "  heartbeat_ms: 1000"
    echo "  deadline_ms: 200"
    echo "  liveliness_lease_ms: 1000"
    echo "  group_filter: $filter     # receive only these groups (false: all, the others count as unknown_group)"
    echo "  groups:"
    for n in $(seq "$first" "$last"); do echo "    - {id: $(id_of "$n"), quantity: angular_rate, config: $group}"; done
  } >"$f"
done
echo "fleet-configs.sh: $out/scenario.yaml and $shards service config(s) for $count vehicles"
