#!/usr/bin/env bash
# The configured systemd unit passes `systemd-analyze verify`. The unit runs as User=fdi,
# which the .deb creates: on a machine without that user, verify is run on a copy with
# User=root/Group=root (the only line changed) and the real unit is still checked for the
# settings this project relies on. Nothing is installed and no user is created.
# usage: systemd_unit_verify.sh CONFIGURED_UNIT BIN_DIR
set -euo pipefail
UNIT=$1
BIN=$2
fail() { echo "FAIL: $*"; exit 1; }
[ -f "$UNIT" ] || fail "no configured unit at $UNIT"
command -v systemd-analyze >/dev/null || { echo "SKIP: no systemd-analyze"; exit 0; }
for want in '^Type=notify$' '^User=fdi$' '^Group=fdi$' '^Restart=on-failure$' '^WatchdogSec=5s$' \
            "^ExecStart=$BIN/fdi-service\$" '^StateDirectory=fdi$' '^ConfigurationDirectory=fdi$' '^ReadWritePaths=/dev/shm$'; do
  grep -Eq -- "$want" "$UNIT" || fail "$UNIT lacks /$want/"
done
for bad in '^DynamicUser=' '^PrivateDevices=yes' '^PrivateIPC=yes' '@'; do
  grep -v '^#' "$UNIT" | grep -Eq -- "$bad" && fail "$UNIT has /$bad/ (unconfigured, or breaks Fast DDS shared memory)"
done
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
cp "$UNIT" "$W/fdi-service.service"
if ! getent passwd fdi >/dev/null; then
  sed -i 's/^User=fdi$/User=root/; s/^Group=fdi$/Group=root/' "$W/fdi-service.service"
  note="(on a copy with User=root: no fdi user here)"
fi
# verify checks ExecStart's binary exists: the build's, by its configured path when installed
if [ ! -x "$BIN/fdi-service" ]; then
  [ -n "${FDI_SERVICE_BINARY:-}" ] || fail "$BIN/fdi-service not installed and FDI_SERVICE_BINARY not given"
  sed -i "s#^ExecStart=$BIN/fdi-service#ExecStart=$FDI_SERVICE_BINARY#" "$W/fdi-service.service"
fi
out=$(SYSTEMD_LOG_LEVEL=notice systemd-analyze verify "$W/fdi-service.service" 2>&1) || fail "systemd-analyze verify: $out"
# verify exits 0 on some problems: any message about our unit is a failure
if grep -q "fdi-service.service" <<<"$out"; then fail "systemd-analyze verify: $out"; fi
echo "PASS: systemd-analyze verify ${note:-}"
