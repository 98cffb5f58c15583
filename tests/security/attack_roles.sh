#!/usr/bin/env bash
# Role limits: on a secured domain (service, sim, monitor with their roles'
# files; PKI made here), fdi-forger given a real identity of the PKI:
#   monitor identity: its writers of fdi/sample, fdi/health and fdi/command are refused at
#     create_datawriter by the access control (and its reader of fdi/sample too), it writes
#     nothing; sensor identity: its writer of fdi/health is refused;
#   and nothing arrives: the group stays NOMINAL with no counter moved, the monitor prints no
#   forged health, the service logs no forged command.
# Then the controls that make those checks able to fail (the same forger, with the identity
# that holds the right): the sensor identity's sample writer is created and matched by the
# service, the operator's command writer is matched and its command logged by the service, the
# service identity's health writer is matched and its forged health printed by the monitor.
# usage: attack_roles.sh BUILD_DIR CONFIG_DIR DOMAIN REPO_DIR
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
REPO=$(cd "$4" && pwd)
FORGER="$BUILD/bin/fdi-forger"
[ -x "$FORGER" ] || fail "no $FORGER (target fdi-forger)"
GROUP="$CONFIGS/groups/aux_sensor.yaml"
PKI="$WORK/pki"
bash "$REPO/scripts/make-pki.sh" "$PKI" --domain "$DOMAIN" >"$WORK/pki.log" 2>&1 || fail "make-pki.sh: $(tail -3 "$WORK/pki.log")"
service_config "$WORK/service.yaml" "$GROUP"
echo "  security: $PKI/service.yaml" >>"$WORK/service.yaml"
steady_scenario "$WORK/scenario.yaml" roles 45 8 "$GROUP"
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
start monitor "$MONITOR" --domain "$DOMAIN" --json --group gyro --security "$PKI/monitor.yaml"
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet --security "$PKI/sensor.yaml"
wait_for "$WORK/monitor.out" '"type":"health","group_id":"gyro","state":"NOMINAL"' 40  # (secured: the sim waits up to 30 s)
sleep 1
before=$(last_health gyro)

# forge NAME ROLE MODE SECONDS [ARGS...]: the forger with ROLE's identity, in the background
forge() {
  local name=$1 role=$2 mode=$3 seconds=$4
  shift 4
  start "$name" "$FORGER" --domain "$DOMAIN" --security "$PKI/$role.yaml" --mode "$mode" --duration "$seconds" "$@"
}
summary_of() { grep 'forger: summary' "$WORK/$1.out" || fail "$1 printed no summary"; }
num() { sed -n "s|.* $1=\([0-9]*\).*|\1|p" <<<"$2"; }

log "refused: monitor identity writing samples, health, commands; sensor identity writing health"
forge mon_samples monitor channel 3 --blind-from-epoch 0
forge mon_health monitor health 3
forge mon_command monitor command 3
forge sen_health sensor health 3
for f in mon_samples mon_health mon_command sen_health; do
  wait_exit "$f" 20
  [ "$STOP_STATUS" = 0 ] || fail "$f exited with $STOP_STATUS"
done
sleep 0.5
check_refused() {  # NAME TOPIC: the writer of TOPIC refused at creation, nothing written
  local s
  grep -q "forger: writer $2: refused" "$WORK/$1.out" || fail "$1: its writer of $2 was not refused: $(cat "$WORK/$1.out")"
  s=$(summary_of "$1")
  [ "$(num written "$s")" = 0 ] || fail "$1 wrote: $s"
  # by the access control plugin (Fast DDS logs on stdout), not for any other reason
  grep -q "$2 topic not found in allow rule.*check_create_datawriter" "$WORK/$1.out" ||
    fail "$1: the writer of $2 was not refused by the access control's check_create_datawriter: $(cat "$WORK/$1.out")"
  log "$1: $(grep "forger: writer $2" "$WORK/$1.out"); access control: $2 topic not found in allow rule"
}
check_refused mon_samples fdi/sample
grep -q "forger: reader fdi/sample: refused" "$WORK/mon_samples.out" || fail "mon_samples: the monitor identity could read fdi/sample"
check_refused mon_health fdi/health
check_refused mon_command fdi/command
check_refused sen_health fdi/health
# nothing arrived
# (the counters a forged sample would move; lost or late samples by starvation of the 2 shared
# cores, counted as out_of_order or incomplete epochs, are not the forgers')
after=$(last_health gyro)
case "$(field "$after" state)" in FAULT_DETECTED|ISOLATED) fail "state after the refused forgers: $(field "$after" state)" ;; esac
for k in duplicate conflicting unknown_channel unknown_group nan inf out_of_range; do
  [ "$(field "$before" "$k")" = "$(field "$after" "$k")" ] || fail "rejected $k moved: $(field "$before" "$k") -> $(field "$after" "$k")"
done
if grep -q '"strategy":"forged"' "$WORK/monitor.out"; then fail "the monitor printed a forged health"; fi
if grep -q "command forged-" "$WORK/service.err"; then fail "the service received a forged command: $(grep -m1 'command forged-' "$WORK/service.err")"; fi
if grep -E "isolated sensor|FAULT_DETECTED" "$WORK/service.err"; then fail "the service alarmed"; fi

log "controls: the identities that hold the right"
# Each runs 2 s after its writer matched the readers it must reach, and waits up to 25 s for
# them: a secured discovery can take seconds on 2 busy cores (CI once saw the operator's command
# writer match nothing in a fixed 8 s beside the other security tests).
forge op_command operator command 25 --after-match 2
forge svc_health service health 25 --after-match 2 --min-readers 2  # the monitor and the service
wait_exit op_command 35
wait_exit svc_health 35
s=$(summary_of op_command)
(( $(num 'readers_matched_max\[fdi/command\]' "$s") >= 1 )) || fail "control: the operator's command writer matched no reader: $s"
wait_for "$WORK/service.err" "command forged-[0-9]+ from" 10
s=$(summary_of svc_health)
(( $(num 'readers_matched_max\[fdi/health\]' "$s") >= 1 )) || fail "control: the service identity's health writer matched no reader: $s"
wait_for "$WORK/monitor.out" '"strategy":"forged"' 10
forge sen_samples sensor channel 25 --blind-from-epoch 0 --after-match 2
wait_exit sen_samples 35
s=$(summary_of sen_samples)
grep -q "forger: writer fdi/sample: created" "$WORK/sen_samples.out" || fail "control: the sensor identity's sample writer was refused"
(( $(num 'readers_matched_max\[fdi/sample\]' "$s") >= 1 )) || fail "control: the sensor identity's sample writer matched no reader: $s"
stop sim
stop monitor
stop service
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"
log "PASS: monitor identity refused writing fdi/sample, fdi/health, fdi/command (create_datawriter), sensor identity refused writing fdi/health; nothing arrived; the operator's command, the service's health and the sensor's samples did match"
