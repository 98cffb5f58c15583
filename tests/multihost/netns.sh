# Hosts from Linux network namespaces, for the multi-host DDS tests. Sourced after
# tests/integration/lib.sh (it uses $WORK, $DOMAIN, start, stop, fail, log):
#   source "$(dirname "$0")/../integration/lib.sh" BUILD_DIR CONFIG_DIR DOMAIN
#   source "$(dirname "$0")/netns.sh"
#   netns_require                   # exit $NETNS_SKIP (ctest SKIP_RETURN_CODE) if not root / no netns
#   make_hosts 3 [--no-multicast]   # h1..h3, each eth0 = $NETNS_NET.<i>/24, one bridge between them
#   start_on sim h1 "$SIM" ...      # lib.sh's start, inside host h1 (reaped by PID like any other)
#   on h2 ip addr                   # a command in a host, in the foreground
#   cut h1; restore h1              # the host's link down (carrier lost) / up again
# Topology: one "switch" namespace holds a bridge (br0, multicast snooping off: it floods
# multicast, no IGMP querier needed); host i is joined to it by a veth pair, eth0 in the host and
# p<i> in the switch. Nothing is created in the root namespace: every link is created inside the
# switch namespace with its peer moved straight into the host. Names are unique per run
# (fdimh<pid of the test>-h<i>, -sw), and everything is deleted on exit, failed or not.
# Every Fast DDS process gets $NETNS_PROFILE (FASTRTPS_DEFAULT_PROFILES_FILE): UDPv4 only, no
# shared memory. The namespaces share /dev/shm, so Fast DDS's default shared-memory transport
# would carry samples between "hosts" and bypass the links (a cut would cut nothing).

NETNS_SKIP=77                      # the tests' SKIP_RETURN_CODE
NETNS_PREFIX="fdimh$$"
NETNS_NET="10.250.$((DOMAIN % 250))"   # addresses exist only inside this run's namespaces
NETNS_SWITCH="$NETNS_PREFIX-sw"
NETNS_PROFILE="$WORK/udpv4_only.xml"
NETNS_CREATED=()

ns_of() { echo "$NETNS_PREFIX-$1"; }
host_index() { echo "${1#h}"; }
host_ip() { echo "$NETNS_NET.$(host_index "$1")"; }

# netns_require: skips the test (exit 77, with the reason) unless root with working namespaces
netns_require() {
  if [ "$(id -u)" != 0 ]; then
    echo "SKIP: the multi-host tests need root (ip netns), running as uid $(id -u)"
    exit "$NETNS_SKIP"
  fi
  local probe="$NETNS_PREFIX-probe"
  if ! command -v ip >/dev/null || ! ip netns add "$probe" 2>"$WORK/netns_probe.err"; then
    echo "SKIP: network namespaces unavailable ($(cat "$WORK/netns_probe.err" 2>/dev/null))"
    exit "$NETNS_SKIP"
  fi
  ip netns del "$probe"
}

# Namespaces of this harness left by a run that was killed (SIGKILL: no trap ran), whose test
# process is gone: their processes (started by that run) are killed and the namespaces deleted.
netns_sweep_stale() {
  local ns pid p
  for ns in $(ip netns list | awk '{print $1}' | grep -E '^fdimh[0-9]+-' || true); do
    pid=${ns#fdimh}
    pid=${pid%%-*}
    kill -0 "$pid" 2>/dev/null && continue
    for p in $(ip netns pids "$ns" 2>/dev/null); do kill -9 "$p" 2>/dev/null || true; done
    ip netns del "$ns" 2>/dev/null || true
    log "removed the stale namespace $ns (its test, pid $pid, is gone)"
  done
}

netns_cleanup() {
  local ns p
  # processes still inside our namespaces: every one was started by this test (lib.sh's cleanup
  # reaped those it knows by PID; a child such as fastdds discovery's server is caught here)
  for ns in "${NETNS_CREATED[@]}"; do
    for p in $(ip netns pids "$ns" 2>/dev/null); do kill -9 "$p" 2>/dev/null || true; done
  done
  for ns in "${NETNS_CREATED[@]}"; do ip netns del "$ns" 2>/dev/null || true; done
  NETNS_CREATED=()
}
# lib.sh's cleanup first (SIGINT, then SIGKILL, by PID), then the namespaces and their links.
# INT/TERM/HUP exit through the EXIT trap too.
trap 'cleanup; netns_cleanup' EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
trap 'exit 129' HUP

# make_hosts N [--no-multicast]: hosts h1..hN on one bridge. With --no-multicast the switch
# forwards no multicast (mcast_flood off on every port) and the hosts have no multicast route:
# SPDP's multicast announcements reach nobody.
make_hosts() {
  local n=$1 multicast=1 i ns
  [ "${2:-}" = --no-multicast ] && multicast=0
  netns_sweep_stale
  ip netns add "$NETNS_SWITCH"
  NETNS_CREATED+=("$NETNS_SWITCH")
  ip -n "$NETNS_SWITCH" link set lo up
  ip -n "$NETNS_SWITCH" link add br0 type bridge mcast_snooping 0
  ip -n "$NETNS_SWITCH" link set br0 up
  for i in $(seq "$n"); do
    ns=$(ns_of "h$i")
    ip netns add "$ns"
    NETNS_CREATED=("$ns" "${NETNS_CREATED[@]}")
    ip -n "$ns" link set lo up
    ip -n "$NETNS_SWITCH" link add "p$i" type veth peer name eth0 netns "$ns"
    ip -n "$NETNS_SWITCH" link set "p$i" master br0
    ip -n "$NETNS_SWITCH" link set "p$i" up
    ip -n "$ns" addr add "$NETNS_NET.$i/24" dev eth0
    ip -n "$ns" link set eth0 up
    # No multicast: the switch floods no multicast to the port (Fast DDS sets the outgoing
    # interface of its multicast sockets, which needs no route: without this the hosts still
    # discovered each other), and the host has no multicast route.
    if [ "$multicast" = 1 ]; then
      ip -n "$ns" route add 224.0.0.0/4 dev eth0
    else
      ip -n "$NETNS_SWITCH" link set "p$i" type bridge_slave mcast_flood off
    fi
  done
  cat >"$NETNS_PROFILE" <<'XML'
<?xml version="1.0" encoding="UTF-8" ?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor><transport_id>udpv4</transport_id><type>UDPv4</type></transport_descriptor>
  </transport_descriptors>
  <participant profile_name="multihost" is_default_profile="true">
    <rtps>
      <userTransports><transport_id>udpv4</transport_id></userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
XML
  export FASTRTPS_DEFAULT_PROFILES_FILE="$NETNS_PROFILE"
  # every host's link is up (carrier from the bridge), and lib.sh's PID is the command's own
  for i in $(seq "$n"); do
    for _ in $(seq 40); do
      ip -n "$(ns_of "h$i")" link show eth0 | grep -q LOWER_UP && break
      sleep 0.05
    done
    ip -n "$(ns_of "h$i")" link show eth0 | grep -q LOWER_UP || fail "h$i: eth0 has no carrier"
  done
  start_on netns_probe h1 sleep 30
  local pid exe
  pid=$(pid_of netns_probe)
  for _ in $(seq 40); do
    exe=$(readlink "/proc/$pid/exe" 2>/dev/null || true)
    [ "${exe##*/}" = sleep ] && break
    sleep 0.05
  done
  [ "${exe##*/}" = sleep ] || fail "the PID of 'ip netns exec ... sleep' is $exe's, not the command's: start_on would not reap"
  stop netns_probe TERM   # a background job ignores SIGINT (no job control): sleep would take 15 s
  log "hosts h1..h$n in namespaces $NETNS_PREFIX-h*, on $NETNS_NET.0/24$([ "$multicast" = 1 ] || echo ', no multicast route')"
}

# on HOST CMD...: runs CMD inside the host, in the foreground
on() {
  local host=$1
  shift
  ip netns exec "$(ns_of "$host")" "$@"
}

# start_on NAME HOST CMD...: lib.sh's start inside the host. `ip netns exec` execs CMD without
# forking, so the PID start records is CMD's own (make_hosts checks it) and stop/cleanup reap it.
start_on() {
  local name=$1 host=$2
  shift 2
  start "$name" ip netns exec "$(ns_of "$host")" "$@"
}

# cut HOST / restore HOST: the switch's end of the host's veth down / up: the host's eth0 loses
# its carrier and nothing passes either way; its address and routes stay (a down eth0 would
# flush the multicast route), so restore is enough. `cut` with anything but one host name is
# coreutils' cut (lib.sh's log uses it).
cut() {
  if [ $# = 1 ] && [[ $1 =~ ^h[0-9]+$ ]]; then
    ip -n "$NETNS_SWITCH" link set "p$(host_index "$1")" down
  else
    command cut "$@"
  fi
}
restore() { ip -n "$NETNS_SWITCH" link set "p$(host_index "$1")" up; }

# step_scenario FILE NAME DURATION_S SEED GROUP_CONFIG ONSET_S: one group "gyro" (the thesis's
# trajectory), real time, gyro sensor 3 (channel_id 2) steps by 0.1 deg/s at ONSET_S
step_scenario() {
  cat >"$1" <<YAML
scenario:
  name: $2
  duration_s: $3
  real_time: true
  start_delay_s: 0
  seed: $4
  trajectory: thesis_eq_4_1
  groups:
    - id: gyro
      config: $5
      faults: [{type: step, channel: 3, onset_s: $6, magnitude_deg_s: 0.1}]
YAML
}

# no_domain_shm: fails if a shared-memory port of this test's domain exists in /dev/shm (the
# profile's UDPv4-only transport not used: data could pass between hosts outside the links)
no_domain_shm() {
  local lo=$((7400 + 250 * DOMAIN)) hi=$((7400 + 250 * DOMAIN + 249)) f n
  for f in /dev/shm/fastrtps_port*; do
    [ -e "$f" ] || continue
    n=$(basename "$f" | sed -n 's/^fastrtps_port\([0-9]*\).*/\1/p')
    [ -n "$n" ] && [ "$n" -ge "$lo" ] && [ "$n" -le "$hi" ] &&
      fail "shared-memory port $f of domain $DOMAIN: a process did not use $NETNS_PROFILE (UDPv4 only)"
  done
  return 0
}

# stop_tree NAME [SIGNAL]: lib.sh's stop, after the same signal to NAME's children (`fastdds
# discovery` is a Python script that runs fast-discovery-server as its child: a signal to the
# script's PID alone would leave the server running)
stop_tree() {
  local name=$1 sig=${2:-INT} pid c
  pid=$(pid_of "$name")
  for c in $(cat /proc/"$pid"/task/*/children 2>/dev/null || true); do kill -s "$sig" "$c" 2>/dev/null || true; done
  stop "$name" "$sig"
}
