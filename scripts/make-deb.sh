#!/usr/bin/env bash
# Builds the .deb (CPack) from this tree: a /usr build without tests, then cpack -G DEB.
# usage: scripts/make-deb.sh [BUILD_DIR]   (default build/deb; the .deb lands there)
# (The test suite does not call this: install.deb_installs_runs_purges runs cpack in the release
# build tree, which scripts/run-tests.sh configures for /usr. A build dir of yours already
# configured for /usr works here too: it is only built further, then packaged.)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build/deb}
"$root/scripts/bootstrap.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX=/usr -DFDI_BUILD_TESTS=OFF \
  -DFDI_WARNINGS_AS_ERRORS=ON >/dev/null
cmake --build "$build" -j"$(nproc)"
(cd "$build" && cpack -G DEB)
ls "$build"/fdi_*.deb
