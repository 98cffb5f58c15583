#!/usr/bin/env bash
# GIVEN the project installed with `cmake --install` into a fresh root (DESTDIR) at the build's
# own prefix (/usr for scripts/run-tests.sh's release build, whose tree makes the .deb too), and
# that root then moved to another folder,
# THEN nothing installed names the build or the source tree, the installed tools find their
# plugins and configs from where they are, a third-party strategy (examples/strategy_plugin)
# builds against the moved prefix alone with find_package(fdi), and the installed fdi-service
# loads it by name and isolates a step with it end to end over DDS (installed fdi-sim and
# fdi-monitor).
# usage: install_tree.sh BUILD_DIR SOURCE_DIR DOMAIN
BUILD_ARG=$1 SRC=$(cd "$2" && pwd)
source "$SRC/tests/integration/lib.sh" "$BUILD_ARG" "$SRC/configs" "$3"
cache() { sed -n "s/^$1:[A-Z]*=//p" "$BUILD/CMakeCache.txt"; }
PREFIX=$(cache CMAKE_INSTALL_PREFIX) LIB=$(cache CMAKE_INSTALL_LIBDIR)
[[ "$PREFIX" = /* && -n "$LIB" ]] || fail "no CMAKE_INSTALL_PREFIX / CMAKE_INSTALL_LIBDIR in $BUILD/CMakeCache.txt"
# a /usr install's config is the system's /etc/fdi (packaging/CMakeLists.txt), else <prefix>/etc
if [ "$PREFIX" = /usr ]; then ETC=etc/fdi; else ETC=${PREFIX#/}/etc/fdi; fi
R1="$WORK/root" R2="$WORK/moved/fdi root"   # a space on purpose
P1="$R1$PREFIX"
DESTDIR="$R1" cmake --install "$BUILD" >"$WORK/install.out" 2>&1 || fail "cmake --install failed: $(tail -3 "$WORK/install.out")"
for f in bin/fdi-service bin/fdi-sim bin/fdi-monitor bin/fdi-montecarlo bin/fdi-geometry include/fdi/plugin_sdk.h \
         include/fdi/plugin_params.hpp include/fdi/runtime/parity.hpp "$LIB/cmake/fdi/fdi-config.cmake" \
         "$LIB/cmake/fdi/FdiStrategyPlugin.cmake" "$LIB/fdi/plugins/fdi_strategy_parity_glr.so" share/fdi/configs/service.yaml \
         share/fdi/idl/fdi.idl share/doc/fdi/service.md share/doc/fdi/sdk.md lib/systemd/system/fdi-service.service; do
  [ -e "$P1/$f" ] || fail "not installed: $f"
done
[ -e "$R1/$ETC/service.yaml" ] || fail "not installed: /$ETC/service.yaml"
ls "$P1/$LIB"/fdi/plugins | grep -q fixture && fail "test fixtures were installed"
# no build or source path inside anything installed (binaries, plugins, CMake files, configs)
hits=$(find "$R1" -type f -print0 | xargs -0 grep -l -F -e "$BUILD" -e "$SRC" 2>/dev/null || true)
[ -z "$hits" ] || fail "build or source paths in installed files: $hits"
for b in "$P1"/bin/* "$P1/$LIB"/fdi/plugins/*.so; do
  strings "$b" | grep -q -F -e "$BUILD" -e "$SRC" && fail "strings of $b name the build or source tree"
done
mkdir -p "$(dirname "$R2")" && mv "$R1" "$R2"
[ -e "$R1" ] && fail "root still there after mv"
P2="$R2$PREFIX"

# the moved tools: plugins and configs from their own location
"$P2/bin/fdi-montecarlo" validate "$P2/share/fdi/configs/groups/parity_glr.yaml" >"$WORK/validate.out" 2>&1 ||
  fail "installed validate of a shipped group failed: $(cat "$WORK/validate.out")"
"$P2/bin/fdi-montecarlo" validate "$R2/$ETC/service.yaml" >"$WORK/validate_etc.out" 2>&1 ||
  fail "the installed /$ETC/service.yaml does not validate from the moved root: $(cat "$WORK/validate_etc.out")"

# a third-party plugin, against the moved prefix only
EX="$WORK/example-build"
cmake -S "$SRC/examples/strategy_plugin" -B "$EX" -DCMAKE_PREFIX_PATH="$P2" -DCMAKE_BUILD_TYPE=Release \
  >"$WORK/example-configure.out" 2>&1 || fail "the example does not configure: $(tail -5 "$WORK/example-configure.out")"
cmake --build "$EX" >"$WORK/example-build.out" 2>&1 || fail "the example does not build: $(tail -15 "$WORK/example-build.out")"
cmake --install "$EX" --prefix "$P2" >"$WORK/example-install.out" 2>&1 || fail "the example does not install"
[ -f "$P2/$LIB/fdi/plugins/fdi_strategy_parity_vote.so" ] || fail "parity_vote not installed beside the others"
nm -D --defined-only "$P2/$LIB/fdi/plugins/fdi_strategy_parity_vote.so" | awk '$2 ~ /[TDB]/ {print $3}' >"$WORK/exports.txt"
[ "$(cat "$WORK/exports.txt")" = fdi_plugin_entry ] || fail "the example exports more than fdi_plugin_entry: $(tr '\n' ' ' <"$WORK/exports.txt")"
GROUP="$WORK/parity_vote_group.yaml"
cp "$SRC/examples/strategy_plugin/group.yaml" "$GROUP"
"$P2/bin/fdi-montecarlo" validate "$GROUP" >"$WORK/validate_ex.out" 2>&1 || fail "the example's group does not validate: $(cat "$WORK/validate_ex.out")"
# its own setting errors point at the line, through the SDK's key + message
sed 's/margin: 1.2 /margin: 0.5 /' "$GROUP" >"$WORK/bad_group.yaml"
set +e; "$P2/bin/fdi-montecarlo" validate "$WORK/bad_group.yaml" >"$WORK/validate_bad.out" 2>&1; rc=$?; set -e
[ "$rc" = 2 ] || fail "a bad setting of the example gave exit $rc"
grep -q "bad_group.yaml:[0-9]*: key 'group.isolation.margin'" "$WORK/validate_bad.out" || fail "the example's error does not point at margin: $(cat "$WORK/validate_bad.out")"

# end to end over DDS with the installed tools
SERVICE="$P2/bin/fdi-service" SIM="$P2/bin/fdi-sim" MONITOR="$P2/bin/fdi-monitor"
service_config "$WORK/service.yaml" "$GROUP"
step_scenario "$WORK/scenario.yaml" install-e2e 8 9 "$GROUP" 4 4.0 0.01
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
start monitor "$MONITOR" --domain "$DOMAIN" --json
wait_for "$WORK/monitor.out" '"type":"health","group_id":"gyro"' 15
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet
wait_exit sim 30
[ "$STOP_STATUS" = 0 ] || fail "installed fdi-sim exited with $STOP_STATUS"
wait_for "$WORK/monitor.out" '"type":"health","group_id":"gyro","state":"ISOLATED"' 5
stop monitor
stop service
[ "$STOP_STATUS" = 0 ] || fail "installed fdi-service exited with $STOP_STATUS on SIGINT"
iso=$(grep -m1 '"type":"health","group_id":"gyro","state":"ISOLATED"' "$WORK/monitor.out")
[ "$(field "$iso" strategy)" = parity_vote ] || fail "strategy $(field "$iso" strategy) in health, expected parity_vote"
[ "$(field "$iso" isolated_channel)" = 3 ] || fail "isolated channel $(field "$iso" isolated_channel), expected 3 (sensor 4): $iso"
log "PASS: installed, moved to '$P2', example plugin built against it and isolating sensor 4 over DDS"
