#!/usr/bin/env bash
# Every file in the bad-config folder must make `fdi-montecarlo validate` exit 2 with one
# error line that contains the text given on the file's '# expect:' line.
set -u
exe=$1
dir=$2
fail=0
count=0
for f in "$dir"/*.yaml; do
  count=$((count + 1))
  expect=$(sed -n 's/^# expect: //p' "$f" | head -1)
  err=$("$exe" validate "$f" 2>&1 >/dev/null)
  rc=$?
  lines=$(printf '%s\n' "$err" | grep -c .)
  if [ "$rc" -ne 2 ]; then
    echo "FAIL $f: exit $rc, expected 2 ($err)"; fail=1
  elif [ "$lines" -ne 1 ]; then
    echo "FAIL $f: $lines error lines, expected 1: $err"; fail=1
  elif [[ "$err" != *"$expect"* ]]; then
    echo "FAIL $f: '$err' lacks '$expect'"; fail=1
  else
    echo "ok   $(basename "$f"): $err"
  fi
done
# a file that does not exist at all
err=$("$exe" validate "$dir/does-not-exist.yaml" 2>&1 >/dev/null); rc=$?
if [ "$rc" -ne 2 ] || [[ "$err" != *"does-not-exist.yaml: cannot open file"* ]]; then
  echo "FAIL missing file: exit $rc: $err"; fail=1
else
  echo "ok   missing file: $err"
fi
[ "$count" -ge 10 ] || { echo "FAIL only $count bad configs"; fail=1; }
exit $fail
