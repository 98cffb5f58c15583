#!/usr/bin/env bash
# Installs the Debian (bookworm) packages this project builds with, only those missing, and the
# test-only JavaScript tools pinned in tests/js/package-lock.json (npm ci, once per lockfile).
# Run as root (or with sudo available). Safe to run again: it does nothing when all are there.
set -euo pipefail
packages=(
  cmake g++ make pkg-config
  libeigen3-dev libyaml-cpp-dev libspdlog-dev catch2
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libboost-math-dev   # Beta quantile for Clopper-Pearson intervals (boost::math::quantile)
  gnuplot-nox         # --plot: PNG figures of the reproduced tables
  libcli11-dev        # command lines of every executable (subcommands, typed options)
  nlohmann-json3-dev  # JSON output (fdi-monitor --json, reports)
  libsystemd-dev      # sd_notify: Type=notify readiness and the watchdog of fdi-service
  dpkg-dev file       # CPack .deb packaging (dpkg-shlibdeps) and its test
  zlib1g-dev          # gzip-compressed recordings (*.csv.gz) read by fdi_recording
  libssl-dev openssl  # DDS Security: the start-up check of its files, scripts/make-pki.sh
  cyclonedds-dev cyclonedds-tools  # a forger of another DDS implementation (idlc + libddsc), built by a test
  prometheus-cpp-dev  # the service's /metrics endpoint (prometheus-cpp pull exposer)
  prometheus          # a test scrapes /metrics with the real server and evaluates an alert rule
  clang libclang-rt-14-dev iproute2  # libFuzzer and ThreadSanitizer builds; network namespaces (multi-host tests)
  ccache              # the test command's four builds compile from the cache when it is warm
  rosidl-tools python3-rosidl python3-catkin-pkg python3-empy  # ROS 2's .msg -> IDL converter: a test checks ros2/idl against it
  libzstd-dev         # zstd-compressed chunks of fdi-monitor's MCAP recordings
  nodejs              # the test-only JavaScript tools (tests/js): MCAP's and Foxglove's readers, puppeteer-core
  chromium            # the dashboard's browser test (headless, driven by puppeteer-core)
)
# Debian's nodejs comes without npm (its own package); a nodejs that brings npm (NodeSource's)
# conflicts with that package: ask for it only where the command is missing
command -v npm >/dev/null || packages+=(npm)
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# tests/js: npm ci from the lockfile (exact versions and hashes), again only when the lockfile
# changed; puppeteer-core drives Debian's chromium, it downloads no browser
npm_tools() {
  local dir="$root/tests/js" stamp
  stamp=$(sha256sum "$dir/package-lock.json" | cut -d' ' -f1)
  [ "$(cat "$dir/node_modules/.fdi-lock-sha256" 2>/dev/null)" = "$stamp" ] && return 0
  echo "bootstrap: npm ci in tests/js (test-only tools)" >&2
  (cd "$dir" && PUPPETEER_SKIP_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error >&2)
  echo "$stamp" >"$dir/node_modules/.fdi-lock-sha256"
}
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  npm_tools
  exit 0
fi
echo "bootstrap: installing ${missing[*]}" >&2
sudo=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "bootstrap: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  sudo=(sudo)
fi
"${sudo[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
npm_tools
