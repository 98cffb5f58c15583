#!/usr/bin/env bash
# GIVEN security files that Fast DDS would refuse (a certificate from another CA, an expired
# certificate, a governance file whose signed content was changed by one byte, permissions for
# another subject, a private key of another identity), WHEN fdi-service, fdi-monitor or fdi-sim
# starts with them, THEN it exits 2 before Fast DDS is asked, with exactly one stderr line that
# names the file and the problem. And a `security:` mapping with a missing key or an unreadable
# file is a config error: exit 2, file:line and the key.
# usage: startup_refused.sh BUILD_DIR CONFIG_DIR DOMAIN
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
MAKE_PKI="$(cd "$(dirname "$0")/../.." && pwd)/scripts/make-pki.sh"
GROUP="$CONFIGS/groups/aux_sensor.yaml"
service_config "$WORK/service.yaml" "$GROUP"
steady_scenario "$WORK/scenario.yaml" refused 2 1 "$GROUP"

bash "$MAKE_PKI" "$WORK/pki" --domain "$DOMAIN" 2>/dev/null
bash "$MAKE_PKI" "$WORK/other" --domain "$DOMAIN" --ca-cn "Other CA" 2>/dev/null
bash "$MAKE_PKI" "$WORK/expired" --domain "$DOMAIN" --expired service --expired sensor 2>/dev/null
P=$WORK/pki

# security_yaml FILE KEY=PATH...: the role's six files from $P, some replaced
security_yaml() {
  local file=$1 role=$2
  shift 2
  declare -A f=([identity_ca]=$P/ca.pem [certificate]=$P/$role.pem [private_key]=$P/$role.key
                [permissions_ca]=$P/ca.pem [governance]=$P/governance.p7s [permissions]=$P/permissions_$role.p7s)
  local kv
  for kv in "$@"; do f[${kv%%=*}]=${kv#*=}; done
  {
    echo "security:"
    for k in identity_ca certificate private_key permissions_ca governance permissions; do echo "  $k: ${f[$k]}"; done
  } >"$file"
}

# refused NAME PATTERN CMD...: CMD exits 2 at once with one stderr line matching PATTERN
refused() {
  local name=$1 pattern=$2 status=0
  shift 2
  timeout 20 "$@" >"$WORK/$name.out" 2>"$WORK/$name.err" || status=$?
  [ "$status" = 2 ] || fail "$name: exit status $status, not 2"
  local lines
  lines=$(wc -l <"$WORK/$name.err")
  [ "$lines" = 1 ] || fail "$name: $lines stderr lines, not 1"
  grep -Eq -- "$pattern" "$WORK/$name.err" || fail "$name: stderr does not match /$pattern/: $(cat "$WORK/$name.err")"
  log "$name: $(cat "$WORK/$name.err")"
}

# a certificate and key of the other CA, checked against ours
security_yaml "$WORK/other_ca.yaml" service certificate="$WORK/other/service.pem" private_key="$WORK/other/service.key"
refused service_other_ca "^fdi-service: certificate $WORK/other/service.pem .*issued by another CA \(\"CN=Other CA,O=FDI,C=BR\"\), not by identity CA $P/ca.pem \(\"CN=FDI CA,O=FDI,C=BR\"\)" \
  "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN" --security "$WORK/other_ca.yaml"
# the same but the CA has our CA's name: the signature is what fails
bash "$MAKE_PKI" "$WORK/samename" --domain "$DOMAIN" 2>/dev/null
security_yaml "$WORK/samename.yaml" monitor certificate="$WORK/samename/monitor.pem" private_key="$WORK/samename/monitor.key"
refused monitor_other_ca_same_name "^fdi-monitor: certificate $WORK/samename/monitor.pem .*does not verify against identity CA $P/ca.pem" \
  "$MONITOR" --domain "$DOMAIN" --security "$WORK/samename.yaml" --duration 5

# expired
refused service_expired "^fdi-service: certificate $WORK/expired/service.pem \(\"CN=fdi-service,O=FDI,C=BR\"\): expired on 20[0-9-]+ [0-9:]+ UTC$" \
  "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN" --security "$WORK/expired/service.yaml"
refused sim_expired "^fdi-sim: certificate $WORK/expired/sensor.pem .*: expired on " \
  "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --security "$WORK/expired/sensor.yaml" --quiet

# governance: one byte of the signed content changed (SIGN -> SIGM)
cp "$P/governance.p7s" "$WORK/governance_broken.p7s"
sed -i 's|<rtps_protection_kind>SIGN<|<rtps_protection_kind>SIGM<|' "$WORK/governance_broken.p7s"
cmp -s "$P/governance.p7s" "$WORK/governance_broken.p7s" && fail "the governance file was not changed"
security_yaml "$WORK/gov.yaml" service governance="$WORK/governance_broken.p7s"
refused service_governance_broken "^fdi-service: governance $WORK/governance_broken.p7s: signature does not verify against permissions CA $P/ca.pem" \
  "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN" --security "$WORK/gov.yaml"
# the same file as permissions of the sensor, for fdi-sim
cp "$P/permissions_sensor.p7s" "$WORK/permissions_broken.p7s"
sed -i 's|<topic>fdi/sample</topic>|<topic>fdi/health</topic>|' "$WORK/permissions_broken.p7s"
security_yaml "$WORK/perm_broken.yaml" sensor permissions="$WORK/permissions_broken.p7s"
refused sim_permissions_broken "^fdi-sim: permissions $WORK/permissions_broken.p7s: signature does not verify against permissions CA" \
  "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --security "$WORK/perm_broken.yaml" --quiet

# permissions of another subject (the monitor's, given to the service)
security_yaml "$WORK/perm_other.yaml" service permissions="$P/permissions_monitor.p7s"
refused service_permissions_other_subject "^fdi-service: permissions $P/permissions_monitor.p7s: no grant for the subject \"CN=fdi-service,O=FDI,C=BR\" of certificate $P/service.pem \(it grants \"CN=fdi-monitor,O=FDI,C=BR\"\)$" \
  "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN" --security "$WORK/perm_other.yaml"
security_yaml "$WORK/mon_perm_other.yaml" monitor permissions="$P/permissions_operator.p7s"
refused monitor_permissions_other_subject "^fdi-monitor: permissions $P/permissions_operator.p7s: no grant for the subject \"CN=fdi-monitor" \
  "$MONITOR" --domain "$DOMAIN" --security "$WORK/mon_perm_other.yaml" --duration 5

# a PKI for this domain, used on the next one: Fast DDS 2.9 would create the participant and
# refuse each reader and writer
refused service_other_domain "^fdi-service: governance $P/governance.p7s: no domain rule for DDS domain $((DOMAIN + 1)) \(its domains: $DOMAIN-$DOMAIN\)$" \
  "$SERVICE" --config "$WORK/service.yaml" --domain "$((DOMAIN + 1))" --security "$P/service.yaml"
refused monitor_other_domain "^fdi-monitor: governance $P/governance.p7s: no domain rule for DDS domain $((DOMAIN + 1))" \
  "$MONITOR" --domain "$((DOMAIN + 1))" --security "$P/monitor.yaml" --duration 5

# the private key of another identity
security_yaml "$WORK/key.yaml" service private_key="$P/monitor.key"
refused service_key_mismatch "^fdi-service: private key $P/monitor.key: does not match certificate $P/service.pem" \
  "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN" --security "$WORK/key.yaml"

# config errors: the service config's own security: mapping, a key missing / a file unreadable
cp "$WORK/service.yaml" "$WORK/missing_key.yaml"
printf '  security:\n    identity_ca: %s\n    certificate: %s\n' "$P/ca.pem" "$P/service.pem" >>"$WORK/missing_key.yaml"
refused config_missing_key "^fdi-service: $WORK/missing_key.yaml:[0-9]+: .*(private_key|permissions_ca|governance|permissions)" \
  "$SERVICE" --config "$WORK/missing_key.yaml" --domain "$DOMAIN"
cp "$WORK/service.yaml" "$WORK/unreadable.yaml"
printf '  security:\n' >>"$WORK/unreadable.yaml"
security_yaml /dev/stdout service governance="$WORK/no_such_governance.p7s" | tail -n +2 | sed 's/^/  /' >>"$WORK/unreadable.yaml"
refused config_unreadable_file "^fdi-service: $WORK/unreadable.yaml:[0-9]+: .*governance.*no_such_governance.p7s" \
  "$SERVICE" --config "$WORK/unreadable.yaml" --domain "$DOMAIN"
log "PASS: every bad security set refused at start with one line and exit 2"
