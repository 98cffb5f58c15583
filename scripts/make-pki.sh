#!/usr/bin/env bash
# Makes a DDS Security PKI for the FDI processes (docs/security.md): one CA, one identity per
# role, the signed governance and the signed permissions of each role, and one `security:` YAML
# per role. OpenSSL only. Run with --help for the options.
set -euo pipefail

usage() {
  cat <<'EOF'
usage: scripts/make-pki.sh OUTDIR [--domain N | --domains LO-HI] [--days N] [--ca-cn NAME] [--force]
                                  [--in-repo] [--expired ROLE] [--not-yet-valid ROLE]

Makes in OUTDIR (created, mode 700) the DDS Security files of the FDI processes:
  ca.pem, ca.key             the CA (ECDSA P-256, self-signed, subject "C=BR, O=FDI, CN=<--ca-cn>"),
                             used both as identity CA and as permissions CA
  <role>.pem, <role>.key     one identity per role, signed by the CA (ECDSA P-256), subject
                             "C=BR, O=FDI, CN=fdi-<role>":
                               sensor    publishes fdi/sample, fdi/unit_sample         (fdi-sim)
                               service   subscribes fdi/sample, fdi/unit_sample, fdi/command,
                                         fdi/standby and fdi/health (hot standby: who owns
                                         each group); publishes fdi/health, fdi/recovered,
                                         fdi/calibration, fdi/command_reply, fdi/standby,
                                         rt/diagnostics, rt/fdi/* (ROS 2)              (fdi-service)
                               monitor   subscribes fdi/health, fdi/recovered, fdi/calibration,
                                         fdi/command_reply; publishes nothing          (fdi-monitor)
                               operator  what monitor does, plus publishes fdi/command (fdi-ctl)
  governance.xml, .p7s       the domain's rules, signed by the CA (S/MIME): only authenticated
                             participants, join access control, discovery and liveliness
                             encrypted, RTPS messages signed, every topic's data and metadata
                             encrypted with read and write access control
  permissions_<role>.xml, .p7s  each role's grant (default DENY), signed by the CA, valid as long
                             as the role's certificate
  <role>.yaml                `security:` mapping with the six files, relative to it: give it to
                             fdi-service/fdi-sim/fdi-monitor with --security OUTDIR/<role>.yaml

options:
  --domain N          governance and permissions for DDS domain N only
  --domains LO-HI     governance and permissions for domains LO to HI (default 0-232)
  --days N            certificates valid for N days from now (default 3650)
  --ca-cn NAME        the CA's common name (default "FDI CA")
  --force             replace a PKI already in OUTDIR (otherwise refused)
  --in-repo           allow OUTDIR inside this repository (e.g. the ignored build/ folder)
for tests:
  --expired ROLE      ROLE's certificate (and its permissions) valid from 30 days ago to 1 day ago
  --not-yet-valid ROLE  ROLE's certificate (and its permissions) valid from 1 day ahead only
                      (each may be given more than once)
EOF
}

fail() { echo "make-pki: $*" >&2; exit 2; }

out="" lo=0 hi=232 days=3650 ca_cn="FDI CA" force=0 in_repo=0 expired="" future=""
roles=(sensor service monitor operator)
is_role() { local r; for r in "${roles[@]}"; do [ "$r" = "$1" ] && return 0; done; return 1; }
while [ $# -gt 0 ]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --domain) [ $# -ge 2 ] && [[ "$2" =~ ^[0-9]+$ ]] || fail "--domain needs a domain id"; lo=$2 hi=$2; shift 2 ;;
    --domains) [ $# -ge 2 ] && [[ "$2" =~ ^([0-9]+)-([0-9]+)$ ]] || fail "--domains needs LO-HI"
      lo=${BASH_REMATCH[1]} hi=${BASH_REMATCH[2]}; [ "$lo" -le "$hi" ] || fail "--domains $2: LO > HI"; shift 2 ;;
    --days) [ $# -ge 2 ] && [[ "$2" =~ ^[1-9][0-9]*$ ]] || fail "--days needs a positive number"; days=$2; shift 2 ;;
    --ca-cn) [ $# -ge 2 ] && [ -n "$2" ] || fail "--ca-cn needs a name"; ca_cn=$2; shift 2 ;;
    --force) force=1; shift ;;
    --in-repo) in_repo=1; shift ;;
    --expired) [ $# -ge 2 ] && is_role "$2" || fail "--expired needs a role (${roles[*]})"; expired+=" $2 "; shift 2 ;;
    --not-yet-valid) [ $# -ge 2 ] && is_role "$2" || fail "--not-yet-valid needs a role (${roles[*]})"; future+=" $2 "; shift 2 ;;
    -*) fail "unknown option $1 (see --help)" ;;
    *) [ -z "$out" ] || fail "one OUTDIR only (see --help)"; out=$1; shift ;;
  esac
done
[ -n "$out" ] || { usage >&2; exit 2; }
[ "$hi" -le 232 ] || fail "DDS domain ids go up to 232 (got $hi)"
command -v openssl >/dev/null || fail "openssl not found (apt-get install openssl)"

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd -P)
out=$(realpath -m "$out")
case "$out/" in
  "$repo"/*) [ "$in_repo" = 1 ] || fail "$out is inside the repository: keys never land there (give --in-repo for an ignored folder such as build/)" ;;
esac
mkdir -p "$out"
chmod 700 "$out"
[ "$force" = 1 ] || [ ! -e "$out/ca.pem" ] || fail "$out already holds a PKI (ca.pem): give --force to replace it"

umask 077
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The CA: self-signed, ECDSA P-256, SHA-256 (what Fast DDS's PKI-DH accepts).
openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$out/ca.key" 2>/dev/null
cat >"$work/ca_req.cnf" <<EOF
[ req ]
distinguished_name = dn
x509_extensions = ca_ext
prompt = no
[ dn ]
C = BR
O = FDI
CN = $ca_cn
[ ca_ext ]
basicConstraints = critical, CA:TRUE
keyUsage = critical, keyCertSign, cRLSign, digitalSignature
subjectKeyIdentifier = hash
EOF
openssl req -x509 -new -config "$work/ca_req.cnf" -key "$out/ca.key" -sha256 -days "$days" -out "$out/ca.pem"

# `openssl ca` signs the identities: it alone sets any start and end date (the tests' expired
# and not-yet-valid certificates; faketime is not available).
mkdir -p "$work/newcerts"
: >"$work/index.txt"
echo 01 >"$work/serial"
cat >"$work/ca.cnf" <<EOF
[ ca ]
default_ca = fdi_ca
[ fdi_ca ]
dir = $work
database = \$dir/index.txt
new_certs_dir = \$dir/newcerts
serial = \$dir/serial
certificate = $out/ca.pem
private_key = $out/ca.key
default_md = sha256
policy = policy_any
unique_subject = no
copy_extensions = none
email_in_dn = no
x509_extensions = identity_ext
[ policy_any ]
countryName = optional
organizationName = optional
commonName = supplied
[ identity_ext ]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature, keyAgreement
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid
EOF

stamp() { date -u -d "$1" +%Y%m%d%H%M%SZ; }
# The certificate's notBefore / notAfter as the permissions' xs:dateTime (UTC).
cert_date() { date -u -d "$(openssl x509 -in "$1" -noout "-$2" | cut -d= -f2-)" +%Y-%m-%dT%H:%M:%S; }

for role in "${roles[@]}"; do
  openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$out/$role.key" 2>/dev/null
  openssl req -new -key "$out/$role.key" -subj "/C=BR/O=FDI/CN=fdi-$role" -out "$work/$role.csr"
  if [[ "$expired" == *" $role "* ]]; then
    dates=(-startdate "$(stamp '30 days ago')" -enddate "$(stamp '1 day ago')")
  elif [[ "$future" == *" $role "* ]]; then
    dates=(-startdate "$(stamp '1 day')" -enddate "$(stamp "$((days + 1)) days")")
  else
    dates=(-days "$days")
  fi
  openssl ca -batch -config "$work/ca.cnf" -preserveDN -notext "${dates[@]}" -in "$work/$role.csr" -out "$out/$role.pem" \
    2>"$work/ca.log" || { cat "$work/ca.log" >&2; fail "openssl ca could not sign the $role certificate"; }
done

topics() {  # topics TOPIC...: a <topics> list
  local t
  echo "          <topics>"
  for t in "$@"; do echo "            <topic>$t</topic>"; done
  echo "          </topics>"
}
domains_xml() { echo "<domains><id_range><min>$lo</min><max>$hi</max></id_range></domains>"; }

# Governance: nobody joins unauthenticated; discovery and liveliness are encrypted; each RTPS
# message is signed (origin authentication of every submessage, heartbeats and acknacks too;
# ENCRYPT would encrypt payloads and metadata a second time: they are encrypted per topic below).
cat >"$out/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- made by scripts/make-pki.sh (docs/security.md) -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $(domains_xml)
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
sign() { openssl smime -sign -text -in "$1" -out "$2" -signer "$out/ca.pem" -inkey "$out/ca.key"; }
sign "$out/governance.xml" "$out/governance.p7s"

permissions() {  # permissions ROLE: the allow rule's <publish>/<subscribe> on stdout
  local sub_health=(fdi/health fdi/recovered fdi/calibration fdi/command_reply rt/diagnostics)
  case "$1" in
    sensor) echo "        <publish>"; topics fdi/sample fdi/unit_sample; echo "        </publish>" ;;
    service)
      echo "        <publish>"; topics fdi/health fdi/recovered fdi/calibration fdi/command_reply fdi/standby rt/diagnostics 'rt/fdi/*'; echo "        </publish>"
      echo "        <subscribe>"; topics fdi/sample fdi/unit_sample fdi/command fdi/health fdi/standby; echo "        </subscribe>" ;;
    monitor) echo "        <subscribe>"; topics "${sub_health[@]}"; echo "        </subscribe>" ;;
    operator)
      echo "        <publish>"; topics fdi/command; echo "        </publish>"
      echo "        <subscribe>"; topics "${sub_health[@]}"; echo "        </subscribe>" ;;
  esac
}

for role in "${roles[@]}"; do
  # the subject as Fast DDS compares it with the certificate's (RFC 2253 order: CN first)
  subject=$(openssl x509 -in "$out/$role.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  cat >"$out/permissions_$role.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- made by scripts/make-pki.sh (docs/security.md): what the $role identity may do -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="fdi-$role">
      <subject_name>$subject</subject_name>
      <validity>
        <not_before>$(cert_date "$out/$role.pem" startdate)</not_before>
        <not_after>$(cert_date "$out/$role.pem" enddate)</not_after>
      </validity>
      <allow_rule>
        $(domains_xml)
$(permissions "$role")
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  sign "$out/permissions_$role.xml" "$out/permissions_$role.p7s"
  cat >"$out/$role.yaml" <<EOF
# made by scripts/make-pki.sh: the DDS Security files of the $role identity (docs/security.md);
# paths are relative to this file
security:
  identity_ca: ca.pem
  certificate: $role.pem
  private_key: $role.key
  permissions_ca: ca.pem
  governance: governance.p7s
  permissions: permissions_$role.p7s
EOF
done
chmod 600 "$out"/*.key
chmod 644 "$out"/*.pem "$out"/*.xml "$out"/*.p7s "$out"/*.yaml
echo "make-pki: $out: CA \"$ca_cn\", identities ${roles[*]}; domains $lo-$hi" >&2
