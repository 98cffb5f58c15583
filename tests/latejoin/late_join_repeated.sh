#!/usr/bin/env bash
# Late joiners get the state within 200 ms of matching, every time.
# GIVEN a service running with a simulator (one group, NOMINAL) whose application heartbeat is
# 10 min (so health is written once, and a late joiner can only get it from the writer's
# TRANSIENT_LOCAL history: the reliability protocol alone must deliver it), WHEN a reader joins
# late JOINS times in a row, each time a new participant, THEN every join gets the group's health
# within 200 ms of its subscription-matched callback (after_match_ms) and its state is NOMINAL;
# the creation-to-sample time (after_create_ms) is printed too, with the max and median.
#   fastdds: tests/tools/latejoin_probe (Domain::make_health_reader: the contract's QoS)
#   cyclone: tests/latejoin/cyclone_latejoin.c, Cyclone DDS 0.10 in C, its types generated here
#            by idlc from idl/fdi.idl alone; reliable, transient-local, keep-last 1, and the
#            ownership kind of the contract's health reader (`contract`, the default: asked of
#            fdi-latejoin-probe --print-ownership, from dds/src/wire.cpp), or the one given:
#            an EXCLUSIVE reader never matches a SHARED writer, nor the reverse
# Before the fix (Fast DDS's 3 s default heartbeat period on the health writer) a join whose
# writer's first heartbeat came before the reader knew the writer waited for the next one.
# usage: late_join_repeated.sh BUILD_DIR CONFIG_DIR DOMAIN fastdds|cyclone JOINS REPO_DIR [contract|shared|exclusive]
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
READER=$4
JOINS=$5
REPO=$(cd "$6" && pwd)
# cyclone: the readers' QoS, a comma-separated list, JOINS joins with each:
#   contract  the contract's health reader (RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1; its ownership
#             kind asked of fdi-latejoin-probe --print-ownership); shared, exclusive: that kind
#   default   Cyclone's default reader QoS (BEST_EFFORT, VOLATILE: no stored sample; the service
#             republishes the health when it sees a reader match)
#   ros2      ROS 2's default profile (RELIABLE, VOLATILE, KEEP_LAST 10)
QOS_LIST=${7:-contract}
LIMIT_MS=200
GROUP="$CONFIGS/groups/aux_sensor.yaml"
service_config "$WORK/service.yaml" "$GROUP" 600000
steady_scenario "$WORK/scenario.yaml" late-join 120 11 "$GROUP"

if [ "$READER" = cyclone ]; then
  source "$REPO/tests/interop/cyclone_lib.sh"
  cyclone_build cyclone_latejoin "$REPO/tests/latejoin/cyclone_latejoin.c"
fi

start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet
wait_for "$WORK/service.err" "group gyro: .* -> NOMINAL" 20
sleep 1   # settled: with a 10 min heartbeat nothing is written any more
get() { grep -oE "(^| )$1=[^ ]*" <<<"$2" | cut -d= -f2; }
# series K: one probe run of JOINS joins, output in $WORK/probe.out; sets summary
series() {
  case "$READER" in
    fastdds) start probe "$BUILD/bin/fdi-latejoin-probe" --domain "$DOMAIN" --joins "$JOINS" --limit-ms "$LIMIT_MS" ;;
    cyclone) CYCLONEDDS_URI="file://$WORK/cyclone.xml" start probe "$WORK/cyclone/cyclone_latejoin" "$DOMAIN" "$JOINS" "$LIMIT_MS" "$QOS" ;;
    *) fail "unknown reader $READER" ;;
  esac
  wait_exit probe $((JOINS * 6 + 10))
  probe_status=$STOP_STATUS
  grep -E 'join [0-9]+' "$WORK/probe.out" || true
  summary=$(grep 'summary' "$WORK/probe.out") || fail "the $READER probe printed no summary (status $probe_status)"
  log "$READER ($QOS_NAME), series $1: $summary"
  [ "$probe_status" = 0 ] || fail "the $READER probe exited with $probe_status: $(get missing "$summary") of $JOINS joins got no health"
  [ "$(get joins "$summary")" = "$JOINS" ] || fail "the $READER probe made $(get joins "$summary") joins, not $JOINS"
  if grep -E 'join [0-9]+' "$WORK/probe.out" | grep -vq 'state=NOMINAL'; then fail "a late joiner got a state other than NOMINAL"; fi
  stop probe
}
passed=()
for QOS in ${QOS_LIST//,/ }; do
  [ "$QOS" = contract ] && { QOS=$("$BUILD/bin/fdi-latejoin-probe" --print-ownership) || fail "fdi-latejoin-probe --print-ownership failed"; }
  case "$READER:$QOS" in
    fastdds:*) QOS_NAME="the contract's QoS" ;;
    *:default) QOS_NAME="Cyclone's default QoS" ;;
    *:ros2) QOS_NAME="ROS 2's default QoS" ;;
    *) QOS_NAME="the contract's QoS, $QOS ownership" ;;
  esac
  series 1
  # A join over the limit in one series of 20 was seen about once in seven runs on a loaded
  # 2-core machine (a starved process, not the 3 s wait this test catches: before the fix 4 of
  # 20 Fast DDS and 17 of 20 Cyclone joins were over, in every series). One more series then, and
  # the test fails if that one has a join over the limit too; both series are in the log.
  if [ "$(get over_limit "$summary")" != 0 ]; then
    log "series 1: $(get over_limit "$summary") of $JOINS joins over $LIMIT_MS ms; a second series of $JOINS"
    cp "$WORK/probe.out" "$WORK/probe.series1.out"
    series 2
  fi
  [ "$(get over_limit "$summary")" = 0 ] ||
    fail "$(get over_limit "$summary") of $JOINS late joins ($READER) got the health more than $LIMIT_MS ms after matching, in two series in a row: $summary"
  passed+=("$QOS_NAME: $summary")
  [ "$READER" = fastdds ] && break
done
stop sim
stop service
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"
log "PASS: $JOINS late $READER joins of each QoS each got the state within $LIMIT_MS ms of matching: $(printf '%s; ' "${passed[@]}")"
