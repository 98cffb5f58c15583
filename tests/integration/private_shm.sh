#!/usr/bin/env bash
# usage: private_shm.sh SCRIPT ARGS...
# Runs `bash SCRIPT ARGS...` with a /dev/shm of its own: a mount namespace with an empty tmpfs
# on /dev/shm (root only; `unshare` and `mount` from util-linux). Fast DDS's shared-memory
# transport keeps its ports and segments there, so every process of one test shares them as
# usual, no other test sees them, and lib.sh's leftover check (new_shm_files) sees this test's
# files only; the tmpfs goes away with the test's last process, whatever it leaves. Processes
# and network are the machine's (PIDs, loopback, the test's own network namespaces).
# Without root, or with FDI_SHARED_SHM=1, SCRIPT runs in the machine's /dev/shm and lib.sh
# accounts only for the files of its own domain and its own processes (FDI_PRIVATE_SHM unset).
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: private_shm.sh SCRIPT ARGS..." >&2; exit 2; }
if [ "${FDI_SHARED_SHM:-0}" != 1 ] && [ -z "${FDI_PRIVATE_SHM:-}" ] && [ "$(id -u)" = 0 ] &&
   unshare --mount --propagation private true 2>/dev/null; then
  exec unshare --mount --propagation private -- bash -c \
    'mount -t tmpfs -o mode=1777 fdi-test-shm /dev/shm || { echo "private_shm.sh: cannot mount a tmpfs on /dev/shm" >&2; exit 1; }
     export FDI_PRIVATE_SHM=1
     exec bash "$@"' private_shm "$@"
fi
exec bash "$@"
