#!/usr/bin/env bash
# Every config the project ships must validate (exit 0).
set -u
exe=$1
dir=$2
fail=0
while IFS= read -r f; do
  if out=$("$exe" validate "$f" 2>&1); then echo "ok   $out"; else echo "FAIL $f: $out"; fail=1; fi
done < <(find "$dir" -name '*.yaml' | sort)
exit $fail
