#!/usr/bin/env bash
# GIVEN a .deb made by CPack from the build tree this test runs in (configured with
# -DCMAKE_INSTALL_PREFIX=/usr, as scripts/run-tests.sh's release build is; no build of its own),
# WHEN it is installed with dpkg -i,
# THEN the dedicated user exists, the unit verifies, the installed fdi-service started without
# arguments reads /etc/fdi/service.yaml, and with the installed fdi-sim (its default scenario)
# and fdi-monitor it isolates gyro sensor 2; dpkg --purge then leaves nothing behind (files,
# config, user).
# Needs root and dpkg; refuses to run over an fdi package someone else installed.
# usage: deb_package.sh SOURCE_DIR DOMAIN BUILD_DIR PACKAGE_DIR
SRC=$(cd "$1" && pwd)
source "$SRC/tests/integration/lib.sh" "$3" "$SRC/configs" "$2"
DEBBUILD=$4
prefix=$(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$BUILD/CMakeCache.txt")
[ "$prefix" = /usr ] || fail "the build tree $BUILD is configured for $prefix: the .deb needs -DCMAKE_INSTALL_PREFIX=/usr (scripts/run-tests.sh's release build; or scripts/make-deb.sh)"
[ "$(id -u)" = 0 ] || fail "needs root (dpkg -i)"
dpkg-query -W -f='${Status}' fdi 2>/dev/null | grep -q 'install ok installed' &&
  fail "a package 'fdi' is already installed on this machine; not touching it"
purge() { dpkg --purge fdi >"$WORK/purge.out" 2>&1 || true; }
trap 'purge; cleanup' EXIT
rm -rf "$DEBBUILD" && mkdir -p "$DEBBUILD"
(cd "$BUILD" && cpack -G DEB -B "$DEBBUILD") >"$WORK/cpack.out" 2>&1 || fail "cpack failed: $(tail -20 "$WORK/cpack.out")"
DEB=$(ls "$DEBBUILD"/fdi_*.deb | head -n 1)
[ -f "$DEB" ] || fail "no .deb in $DEBBUILD"
dpkg-deb -I "$DEB" >"$WORK/deb-info.out"
grep -q 'Depends:.*libfastrtps' "$WORK/deb-info.out" || fail "the package does not depend on Fast DDS: $(cat "$WORK/deb-info.out")"
dpkg-deb -c "$DEB" >"$WORK/deb-contents.out"
grep -q ' \./etc/fdi/service\.yaml$' "$WORK/deb-contents.out" || fail "no /etc/fdi/service.yaml in the package"
LIBDIR=$(dpkg-architecture -qDEB_HOST_MULTIARCH 2>/dev/null || true)
LIBDIR=/usr/lib${LIBDIR:+/$LIBDIR}   # GNUInstallDirs' multiarch libdir for a /usr install
grep -q " \.$LIBDIR/fdi/plugins/fdi_strategy_aux_sensor\.so\$" "$WORK/deb-contents.out" || fail "no plugins in $LIBDIR/fdi/plugins"
grep -q 'fixture' "$WORK/deb-contents.out" && fail "test fixtures in the package"
# what a Debian user and docs/security.md expect: the copyright file, the licence, every doc, the
# PKI script (executable)
for f in /usr/share/doc/fdi/copyright /usr/share/doc/fdi/LICENSE /usr/share/doc/fdi/changelog.md \
         /usr/share/doc/fdi/security.md /usr/share/doc/fdi/service.md /usr/share/doc/fdi/figures/real_flight_step.png; do
  grep -q " \.$f\$" "$WORK/deb-contents.out" || fail "no $f in the package"
done
for d in "$SRC"/docs/*.md; do
  grep -q " \./usr/share/doc/fdi/$(basename "$d")\$" "$WORK/deb-contents.out" || fail "docs/$(basename "$d") is not in the package"
done
grep -qE '^-rwxr-xr-x .* \./usr/share/fdi/scripts/make-pki\.sh$' "$WORK/deb-contents.out" ||
  fail "no executable /usr/share/fdi/scripts/make-pki.sh in the package"
grep -q '^ *Maintainer: .*<.*@.*>' "$WORK/deb-info.out" && ! grep -q '@localhost' "$WORK/deb-info.out" ||
  fail "no real Maintainer field: $(grep Maintainer "$WORK/deb-info.out")"
dpkg -i "$DEB" >"$WORK/dpkg-i.out" 2>&1 || fail "dpkg -i failed: $(tail -10 "$WORK/dpkg-i.out")"
getent passwd fdi >/dev/null || fail "no user fdi after install"
grep -qx '/etc/fdi/service.yaml' /var/lib/dpkg/info/fdi.conffiles || fail "/etc/fdi/service.yaml is not a conffile"
UNIT=/usr/lib/systemd/system/fdi-service.service
[ -f "$UNIT" ] || fail "no unit at $UNIT"
if command -v systemd-analyze >/dev/null; then
  systemd-analyze verify "$UNIT" >"$WORK/verify.out" 2>&1 || fail "systemd-analyze verify: $(cat "$WORK/verify.out")"
  [ -s "$WORK/verify.out" ] && fail "systemd-analyze verify printed: $(cat "$WORK/verify.out")"
fi
head -n 1 /usr/share/doc/fdi/copyright | grep -qx 'Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/' ||
  fail "/usr/share/doc/fdi/copyright is not a DEP-5 copyright file"
[ -x /usr/share/fdi/scripts/make-pki.sh ] || fail "the installed make-pki.sh is not executable"
/usr/bin/fdi-service --version | grep -qE '^fdi-service [0-9]+\.[0-9]+\.[0-9]+ \(' || fail "installed fdi-service --version: $(/usr/bin/fdi-service --version 2>&1)"
/usr/bin/fdi-montecarlo validate /etc/fdi/service.yaml >"$WORK/validate.out" 2>&1 || fail "installed config invalid: $(cat "$WORK/validate.out")"

# the installed tools, each with its defaults (no --config, no --scenario)
SERVICE=/usr/bin/fdi-service SIM=/usr/bin/fdi-sim MONITOR=/usr/bin/fdi-monitor
start service "$SERVICE" --domain "$DOMAIN"
start monitor "$MONITOR" --domain "$DOMAIN" --json
wait_for "$WORK/monitor.out" '"type":"health","group_id":"gyro"' 15
start sim "$SIM" --domain "$DOMAIN" --wait-readers 1 --quiet
wait_exit sim 40
[ "$STOP_STATUS" = 0 ] || fail "installed fdi-sim exited with $STOP_STATUS"
wait_for "$WORK/monitor.out" '"type":"health","group_id":"gyro","state":"ISOLATED"' 5
stop monitor
stop service
[ "$STOP_STATUS" = 0 ] || fail "installed fdi-service exited with $STOP_STATUS"
grep -q '/etc/fdi/service.yaml' "$WORK/service.err" || fail "the service's log does not say it read /etc/fdi/service.yaml"
iso=$(grep -m1 '"type":"health","group_id":"gyro","state":"ISOLATED"' "$WORK/monitor.out")
[ "$(field "$iso" isolated_channel)" = 1 ] || fail "isolated channel $(field "$iso" isolated_channel), expected 1: $iso"

trap cleanup EXIT
dpkg --purge fdi >"$WORK/purge.out" 2>&1 || fail "dpkg --purge failed: $(cat "$WORK/purge.out")"
dpkg-query -W fdi >/dev/null 2>&1 && dpkg-query -W -f='${Status}' fdi | grep -q installed && fail "still installed after purge"
for f in /usr/bin/fdi-service "$LIBDIR/fdi" /etc/fdi "$UNIT" /usr/include/fdi "$LIBDIR/cmake/fdi" /usr/share/fdi /usr/share/doc/fdi /var/lib/fdi; do
  [ -e "$f" ] && fail "$f left after purge"
done
getent passwd fdi >/dev/null && fail "user fdi left after purge"
log "PASS: $(basename "$DEB") installed, ran (sensor 2 isolated, /etc/fdi/service.yaml), purged clean"
