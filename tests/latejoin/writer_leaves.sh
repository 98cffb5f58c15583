#!/usr/bin/env bash
# "A third-party sample writer that exits cleanly is still counted as matched for
# 7-10 s (the service does not act on its dispose messages); the log says the wrong thing."
# GIVEN a service, WHEN a sample writer that fed channel_id 0 of group gyro for 2 s deletes its
# entities and exits cleanly, THEN within 1 s of its exit the service logs that the writer left
# and which channel it lost ("a writer of fdi/sample left (...): gyro channel_id 0 lost"), and
# the channel is STALE with REASON_NOT_ALIVE (0x4), not "deadline missed" (0x2) alone. For a
# Cyclone writer (below) "within 1 s" is "within its liveliness lease (1 s) + 0.5 s", logged as
# "is not alive (its liveliness lease ran out)".
#   - Fast DDS (fdi-forger, blind channel 0): its writer is unmatched at its deletion;
#   - Cyclone DDS 0.10 (tests/interop/cyclone_forger, built here from idl/fdi.idl): its writer
#     disposes and unregisters its instances at deletion, while Fast DDS 2.9.1 keeps it matched
#     until Cyclone's participant lease (10 s) runs out.
# usage: writer_leaves.sh BUILD_DIR CONFIG_DIR DOMAIN REPO_DIR
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
REPO=$(cd "$4" && pwd)
GROUP="$CONFIGS/groups/aux_sensor.yaml"
service_config "$WORK/service.yaml" "$GROUP" 1000
source "$REPO/tests/interop/cyclone_lib.sh"
cyclone_build cyclone_forger "$REPO/tests/interop/cyclone_forger/cyclone_forger.c"
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
wait_for "$WORK/service.err" "waiting for samples" 20
# the service's log clock (HH:MM:SS.mmm) of a line, in ms of the day
line_ms() { local t; t=$(grep -oE '[0-9]{2}:[0-9]{2}:[0-9]{2}\.[0-9]{3}' <<<"$1" | head -c 12); echo $(( (10#${t:0:2} * 3600 + 10#${t:3:2} * 60 + 10#${t:6:2}) * 1000 + 10#${t:9:3} )); }
now_ms() { line_ms "$(date +%H:%M:%S.%N)"; }
results=()
# Fast DDS: 1 s. Cyclone: its liveliness lease (1 s, from its last write) + 0.5 s: Fast DDS 2.9.1
# does not act on Cyclone's dispose/unregister, and keeps its writer matched until the Cyclone
# participant's lease (10 s), so the service learns it from the writer's liveliness.
declare -A BOUND_MS=([fastdds]=1000 [cyclone]=1500)
for writer in fastdds cyclone; do
  from=$(wc -l <"$WORK/service.err")
  case $writer in
    fastdds) start writer "$BUILD/bin/fdi-forger" --domain "$DOMAIN" --mode channel --channel 0 --blind-from-epoch 0 --offset 0.1 --duration 2 ;;
    cyclone) CYCLONEDDS_URI="file://$WORK/cyclone.xml" start writer "$WORK/cyclone/cyclone_forger" "$DOMAIN" 2 ;;
  esac
  wait_for_after "$WORK/service.err" "$from" "writers of fdi/sample matched: 1 \(change \+1\)" 10 >/dev/null
  wait_for_after "$WORK/service.err" "$from" "channel_id 0 STALE -> OK" 10 >/dev/null  # its samples arrive
  wait_exit writer 20
  [ "$STOP_STATUS" = 0 ] || fail "the $writer writer exited with $STOP_STATUS"
  exit_ms=$(now_ms)
  left=$(wait_for_after "$WORK/service.err" "$from" "a writer of fdi/sample (left|is not alive) \(.*\): gyro channel_id 0 lost" 3)
  stale=$(wait_for_after "$WORK/service.err" "$from" "channel_id 0 (OK -> STALE \(|STALE, now )reasons 0x[0-9a-f]*[4-7cdef]" 3)
  after_ms=$(( $(line_ms "$left") - exit_ms ))
  (( after_ms <= ${BOUND_MS[$writer]} )) || fail "the $writer writer's leaving was logged $after_ms ms after its exit (> ${BOUND_MS[$writer]} ms): $left"
  log "$writer writer left: logged $after_ms ms after its exit: ${left#*] [info] }; ${stale#*] [info] }"
  results+=("$writer ${after_ms} ms")
  sleep 1
done
stop service
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"
log "PASS: writers leaving cleanly logged as gone at once (time from exit, negative: before it): ${results[*]}"
