#!/usr/bin/env bash
# Command-line behaviour: --help documents the commands; usage errors exit 2.
set -u
exe=$1
fail=0
check() {  # check <expected exit> <text expected in output> <args...>
  local want=$1 text=$2; shift 2
  out=$("$exe" "$@" 2>&1); rc=$?
  if [ "$rc" -ne "$want" ] || [[ "$out" != *"$text"* ]]; then
    echo "FAIL '$*': exit $rc (want $want), output: $out"; fail=1
  else
    echo "ok   '$*' -> $rc"
  fi
}
check 0 "reproduce <table-id>" --help
check 0 "Clopper-Pearson" help
check 0 "A.43" list
check 2 "no command given"
check 0 "--trajectory" help reproduce
check 2 "not expected: frobnicate" frobnicate
check 2 "unknown table '9.9'" reproduce 9.9
check 2 "--runs: expects a whole number" reproduce 4.1 --runs many
check 2 "--runs: expects a whole number" reproduce 4.1 --runs 0
check 2 "not expected: --colour" reproduce 4.1 --colour
check 2 "--config is required" run
check 2 "--threads: 1 required N missing" reproduce 4.1 --threads
check 0 "6 of 7 = 85.71 % [42.13, 99.64]" interval 6 7
check 0 "0 of 20 = 0.00 % [0.00, 16.84]" interval 0 20
check 2 "K expects a whole number between 0 and 3" interval 4 3
check 2 "N is required" interval 4
exit $fail
