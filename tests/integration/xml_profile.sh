#!/usr/bin/env bash
# GIVEN a Fast DDS XML profiles file in FASTRTPS_DEFAULT_PROFILES_FILE, WHEN it cannot be read
# or parsed, THEN the service, the simulator and the monitor each refuse to start with exit
# status 2 and a message naming the file (Fast DDS alone would log it and go on without it);
# WHEN its default participant profile fixes participantID 37 and UDPv4 only, THEN the service
# runs on participant id 37 with no shared-memory port, and a simulator and monitor on the same
# profile still reach it (NOMINAL).
# usage: xml_profile.sh BUILD_DIR CONFIG_DIR DOMAIN
source "$(dirname "$0")/lib.sh" "$1" "$2" "$3"
GROUP="$CONFIGS/groups/five_main.yaml"
service_config "$WORK/service.yaml" "$GROUP" 500 200
printf '<profiles><participant profile_name="x" is_default_profile="true"><rtps><participantID>3' >"$WORK/broken.xml"
for bad in "$WORK/broken.xml" "$WORK/missing.xml"; do
  for tool in service sim monitor; do
    case $tool in
      service) cmd=("$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN") ;;
      sim) cmd=("$SIM" --domain "$DOMAIN" --duration 1) ;;
      monitor) cmd=("$MONITOR" --domain "$DOMAIN" --duration 1) ;;
    esac
    rc=0
    FASTRTPS_DEFAULT_PROFILES_FILE=$bad timeout 20 "${cmd[@]}" >"$WORK/bad.out" 2>"$WORK/bad.err" || rc=$?
    [ "$rc" = 2 ] || fail "$tool with FASTRTPS_DEFAULT_PROFILES_FILE=$(basename "$bad") exited with $rc, not 2"
    grep -q "FASTRTPS_DEFAULT_PROFILES_FILE=$bad: not a Fast DDS XML profiles file" "$WORK/bad.err" ||
      fail "$tool did not name the profiles file: $(cat "$WORK/bad.err")"
  done
done
cat >"$WORK/profile.xml" <<'XML'
<?xml version="1.0" encoding="UTF-8" ?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor><transport_id>udp_only</transport_id><type>UDPv4</type></transport_descriptor>
  </transport_descriptors>
  <participant profile_name="it_profile" is_default_profile="true">
    <rtps>
      <participantID>37</participantID>
      <userTransports><transport_id>udp_only</transport_id></userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
XML
steady_scenario "$WORK/scenario.yaml" xml-profile 30 3 "$GROUP"
export FASTRTPS_DEFAULT_PROFILES_FILE="$WORK/profile.xml"
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
wait_for "$WORK/service.err" "on domain $DOMAIN \(participant id 37 requested\)" 15
start monitor "$MONITOR" --domain "$DOMAIN" --json
wait_for "$WORK/monitor.out" '"type":"health","group_id":"gyro"' 15
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet
wait_for "$WORK/monitor.out" '"group_id":"gyro","state":"NOMINAL"' 15
# participant 37's shared-memory port would be 7410 + 250 domain + 2 x 37 (its unicast ones)
port=$((7410 + 250 * DOMAIN + 2 * 37))
[ ! -e "/dev/shm/fastrtps_port$port" ] || fail "participant 37 opened a shared-memory port (/dev/shm/fastrtps_port$port): the profile's UDP-only transport was not used"
stop sim
stop monitor
stop service
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"
log "PASS: unreadable profiles refused (exit 2, file named) by service, simulator and monitor; the profile's participantID 37 and UDP-only transport used, NOMINAL over it"
