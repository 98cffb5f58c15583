#!/usr/bin/env bash
# What users of any open-source tool expect.
# GIVEN every executable, WHEN run with --version, THEN it prints "<name> <version> (<revision>)"
# and exits 0. GIVEN the DDS tools, THEN the domain id comes from --domain, else FDI_DOMAIN_ID,
# else the service config's domain_id, else 0; a bad FDI_DOMAIN_ID is one line and exit 2.
# A service, a simulator and a monitor given their domain only by FDI_DOMAIN_ID (the service's
# config naming another) meet. fdi-monitor --duration exits 1 when no health came; --expect
# STATE exits 0 once every group seen is in STATE, else 1; fdi-sim --wait-readers exits 1 when
# the readers did not match; fdi-ctl --json prints one schema-1 object per reply.
# usage: version_and_domain.sh BUILD_DIR CONFIG_DIR DOMAIN   (uses DOMAIN, DOMAIN+1, DOMAIN+2)
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
SRC=$(cd "$CONFIGS/.." && pwd)
VERSION=$(sed -nE 's/^project\([^ ]+ VERSION ([0-9.]+).*/\1/p' "$SRC/CMakeLists.txt")
[ -n "$VERSION" ] || fail "no project VERSION in $SRC/CMakeLists.txt"
OTHER=$(( (DOMAIN + 1) % 233 ))
EMPTY=$(( (DOMAIN + 2) % 233 ))
CTL="$BUILD/bin/fdi-ctl"

# --version, every executable
for tool in fdi-service fdi-sim fdi-monitor fdi-ctl fdi-montecarlo fdi-geometry fdi-bench fdi-bench-dds; do
  rc=0
  out=$("$BUILD/bin/$tool" --version 2>&1) || rc=$?
  [ "$rc" = 0 ] || fail "$tool --version exited $rc: $out"
  [[ "$out" =~ ^$tool\ ${VERSION//./\\.}\ \(.+\)$ ]] || fail "$tool --version printed '$out', expected '$tool $VERSION (<revision>)'"
done
log "--version: ok ($("$BUILD/bin/fdi-service" --version))"

# a bad FDI_DOMAIN_ID: one line naming it, exit 2, on every DDS tool
for bad in abc 233 -1 1.5 0x10; do
  for cmd in "$MONITOR --duration 1" "$SIM --duration 1 --quiet" "$CTL --timeout 1 clear gyro" "$SERVICE" \
             "$BUILD/bin/fdi-bench-dds drive --duration 1"; do
    rc=0
    # shellcheck disable=SC2086
    FDI_DOMAIN_ID=$bad timeout 20 $cmd >"$WORK/bad.out" 2>"$WORK/bad.err" || rc=$?
    tool=$(basename "${cmd%% *}")
    [ "$rc" = 2 ] || fail "$tool with FDI_DOMAIN_ID=$bad exited $rc, not 2: $(cat "$WORK/bad.err")"
    [ "$(wc -l <"$WORK/bad.err")" = 1 ] && grep -q "^$tool: FDI_DOMAIN_ID: expected a DDS domain id from 0 to 232, got '$bad'$" "$WORK/bad.err" ||
      fail "$tool with FDI_DOMAIN_ID=$bad: not one line naming the variable: $(cat "$WORK/bad.err")"
  done
done
log "bad FDI_DOMAIN_ID: exit 2, one line"

# --duration with nothing on the domain: exit 1 and one line; the domain from FDI_DOMAIN_ID
rc=0
FDI_DOMAIN_ID=$EMPTY timeout 20 "$MONITOR" --duration 2 >"$WORK/empty.out" 2>"$WORK/empty.err" || rc=$?
[ "$rc" = 1 ] || fail "fdi-monitor --duration 2 on an empty domain exited $rc, not 1"
grep -q "^fdi-monitor: domain $EMPTY," "$WORK/empty.out" || fail "FDI_DOMAIN_ID=$EMPTY not used: $(head -n 1 "$WORK/empty.out")"
grep -q "^fdi-monitor: no health message on domain $EMPTY within 2 s$" "$WORK/empty.err" || fail "no message: $(cat "$WORK/empty.err")"
# --domain wins over FDI_DOMAIN_ID (even a bad one: it is not read)
rc=0
FDI_DOMAIN_ID=abc timeout 20 "$MONITOR" --domain "$EMPTY" --duration 1 >"$WORK/empty.out" 2>"$WORK/empty.err" || rc=$?
[ "$rc" = 1 ] && grep -q "^fdi-monitor: domain $EMPTY," "$WORK/empty.out" || fail "--domain $EMPTY with FDI_DOMAIN_ID=abc: rc $rc, $(cat "$WORK/empty.out" "$WORK/empty.err")"
# --expect with nothing: 1 at the end of --duration
rc=0
FDI_DOMAIN_ID=$EMPTY timeout 20 "$MONITOR" --expect NOMINAL --duration 2 >/dev/null 2>"$WORK/empty.err" || rc=$?
[ "$rc" = 1 ] && grep -q "no health message" "$WORK/empty.err" || fail "--expect NOMINAL on an empty domain: rc $rc, $(cat "$WORK/empty.err")"
log "empty domain: --duration and --expect exit 1"

# fdi-sim --wait-readers with no reader: exit 1 after its --wait-timeout (10 s by default), one line
steady_scenario "$WORK/scenario.yaml" steady 30 7 "$CONFIGS/groups/aux_sensor.yaml"
rc=0
FDI_DOMAIN_ID=$EMPTY timeout 40 "$SIM" --scenario "$WORK/scenario.yaml" --wait-readers 1 --wait-timeout 2 --quiet >/dev/null 2>"$WORK/sim_alone.err" || rc=$?
[ "$rc" = 1 ] || fail "fdi-sim --wait-readers 1 with no reader exited $rc, not 1"
grep -q "^fdi-sim: only 0 of 1 sample readers matched within 2 s on domain $EMPTY; nothing published$" "$WORK/sim_alone.err" ||
  fail "fdi-sim --wait-readers: no clear line: $(cat "$WORK/sim_alone.err")"
log "fdi-sim --wait-readers 1 alone: exit 1"

# the round trip on DOMAIN given only by FDI_DOMAIN_ID; the service's config says OTHER
service_config "$WORK/service.yaml" "$CONFIGS/groups/aux_sensor.yaml"
printf '  domain_id: %s\n  allow_unsecured_commands: true\n' "$OTHER" >>"$WORK/service.yaml"
export FDI_DOMAIN_ID=$DOMAIN
start service "$SERVICE" --config "$WORK/service.yaml"
start sim "$SIM" --scenario "$WORK/scenario.yaml" --wait-readers 1 --quiet
rc=0
timeout 40 "$MONITOR" --json --expect NOMINAL --duration 20 >"$WORK/monitor.out" 2>"$WORK/expect.err" || rc=$?
[ "$rc" = 0 ] || fail "fdi-monitor --expect NOMINAL with FDI_DOMAIN_ID=$DOMAIN exited $rc: $(cat "$WORK/expect.err")"
grep -q '^{"schema":1,"type":"health","group_id":"gyro","state":"NOMINAL","message_seq":' "$WORK/monitor.out" ||
  fail "no schema-1 NOMINAL health of gyro: $(head -c 600 "$WORK/monitor.out")"
grep -q '"channels":\[{"channel_id":0,"state":"OK","reason_mask":0,"rejected_samples":0,' "$WORK/monitor.out" ||
  fail "channels not by their IDL names: $(head -c 600 "$WORK/monitor.out")"
grep -q '"fault":{"channel_id":-1,"fault_class":"none"' "$WORK/monitor.out" || fail "fault not by its IDL names"
grep -q '^{"schema":1,"type":"recovered","group_id":"gyro",' "$WORK/monitor.out" || fail "no schema-1 recovered line"
grep -q "on domain $DOMAIN (" "$WORK/sim.err" || fail "fdi-sim not on FDI_DOMAIN_ID's domain: $(head -n 3 "$WORK/sim.err")"
# the state is NOMINAL: --expect ISOLATED is 1 at the end of --duration, naming what it saw
rc=0
timeout 20 "$MONITOR" --expect ISOLATED --group gyro --duration 2 >/dev/null 2>"$WORK/expect.err" || rc=$?
[ "$rc" = 1 ] || fail "--expect ISOLATED on a NOMINAL group exited $rc, not 1"
grep -q "^fdi-monitor: group gyro not ISOLATED on domain $DOMAIN within 2 s; last seen: gyro NOMINAL$" "$WORK/expect.err" ||
  fail "--expect ISOLATED: $(cat "$WORK/expect.err")"
# a group that is not there
rc=0
timeout 20 "$MONITOR" --expect NOMINAL --group nosuch --duration 2 >/dev/null 2>/dev/null || rc=$?
[ "$rc" = 1 ] || fail "--expect NOMINAL --group nosuch exited $rc, not 1"
# a plain --duration with health received: 0
rc=0
timeout 20 "$MONITOR" --duration 2 >/dev/null 2>&1 || rc=$?
[ "$rc" = 0 ] || fail "fdi-monitor --duration 2 with a service on the domain exited $rc, not 0"
# --domain beats FDI_DOMAIN_ID: nothing on OTHER (the service's config's id is not used)
rc=0
timeout 20 "$MONITOR" --domain "$OTHER" --duration 2 >/dev/null 2>&1 || rc=$?
[ "$rc" = 1 ] || fail "the service went to its config's domain $OTHER (monitor there exited $rc) instead of FDI_DOMAIN_ID's"
log "round trip on FDI_DOMAIN_ID=$DOMAIN: ok"

# fdi-ctl --json: one schema-1 object per reply (aux_sensor does not calibrate: refused, exit 1)
rc=0
timeout 20 "$CTL" --json --timeout 10 recalibrate gyro >"$WORK/ctl.out" 2>"$WORK/ctl.err" || rc=$?
[ "$rc" = 1 ] || fail "fdi-ctl --json recalibrate gyro exited $rc, not 1: $(cat "$WORK/ctl.out" "$WORK/ctl.err")"
[ "$(wc -l <"$WORK/ctl.out")" = 1 ] && grep -qE '^\{"schema":1,"request_id":"[^"]+","service":"it-service","group_id":"gyro","kind":"RECALIBRATE","result":"COMMAND_REFUSED","reason":"[^"]*calibrate[^"]*","sender":"","timestamp_ns":[0-9]+\}$' "$WORK/ctl.out" ||
  fail "fdi-ctl --json: $(cat "$WORK/ctl.out")"
unset FDI_DOMAIN_ID
log "fdi-ctl --json: ok"

stop sim
stop service
[ "$STOP_STATUS" = 0 ] || fail "the service exited $STOP_STATUS"
log "PASS"
