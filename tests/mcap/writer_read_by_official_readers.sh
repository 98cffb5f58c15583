#!/usr/bin/env bash
# writer_read_by_official_readers.sh BUILD_DIR SOURCE_DIR [MCAP_SAMPLE]
#
# Our MCAP writer (monitor/mcap_writer.hpp), through tests/tools/mcap_sample, read by the
# official readers (@mcap/core's stream and indexed readers) with every message decoded by
# Foxglove's OMG IDL deserializer (tests/js/mcap_check.mjs):
#  1. a whole file (500 Health messages, zstd, 4 KiB chunks): complete, 250 per topic, the last
#     gyro message decodes to what mcap_sample wrote;
#  2. the same file cut in the middle of its last chunk (a killed recorder): the stream reader
#     reads every whole chunk before the cut, no parse error; as a whole file it is refused;
#  3. one byte flipped in a chunk's compressed data: refused (exit 1);
#  4. a file with uncompressed chunks: complete.
# SKIP (exit 0) only when node or tests/js/node_modules is missing.
set -euo pipefail

build=${1:?usage: writer_read_by_official_readers.sh BUILD_DIR SOURCE_DIR [MCAP_SAMPLE]}
src=${2:?usage: writer_read_by_official_readers.sh BUILD_DIR SOURCE_DIR [MCAP_SAMPLE]}
sample=${3:-$build/bin/mcap_sample}
js=$src/tests/js
checker=$js/mcap_check.mjs
n=500

if ! command -v node >/dev/null; then
  echo "SKIP: node is not installed (the official MCAP readers are JavaScript)"
  exit 0
fi
if [[ ! -d $js/node_modules/@mcap/core ]]; then
  echo "SKIP: $js/node_modules is missing (scripts/bootstrap.sh runs npm ci there)"
  exit 0
fi
[[ -x $sample ]] || { echo "FAIL: $sample is not built"; exit 1; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
now_ms() { echo $(($(date +%s%N) / 1000000)); }
# js CODE ARGS...: an ES module snippet run beside the checker (so that it finds node_modules)
js() { local code=$1; shift; (cd "$js" && node --input-type=module -e "$code" -- snippet "$@"); }  # argv as a script's

# ---- 1. a whole file ----
t0=$(now_ms)
"$sample" "$tmp/health.mcap" $n >"$tmp/expected.json" || fail "mcap_sample exited $?"
t1=$(now_ms)
node "$checker" "$tmp/health.mcap" >"$tmp/whole.json" 2>"$tmp/whole.err" || { cat "$tmp/whole.err"; fail "checker refused the whole file"; }
t2=$(now_ms)
echo "whole file: $(stat -c %s "$tmp/health.mcap") bytes, written in $((t1 - t0)) ms, checked in $((t2 - t1)) ms"
js '
import { readFileSync } from "node:fs";
const [got, expected] = process.argv.slice(2).map((f) => JSON.parse(readFileSync(f, "utf8")));
const problems = [];
const same = (a, b) => JSON.stringify(a) === JSON.stringify(b);
// every field mcap_sample printed must decode to the same value (the checker prints more fields)
const subset = (want, have, where) => {
  if (want !== null && typeof want === "object" && !Array.isArray(want)) {
    for (const k of Object.keys(want)) subset(want[k], have?.[k], `${where}.${k}`);
  } else if (Array.isArray(want)) {
    if (!Array.isArray(have) || have.length !== want.length) problems.push(`${where}: ${JSON.stringify(have)} != ${JSON.stringify(want)}`);
    else want.forEach((w, i) => subset(w, have[i], `${where}[${i}]`));
  } else if (!same(want, have)) problems.push(`${where}: ${JSON.stringify(have)} != ${JSON.stringify(want)}`);
};
if (got.complete !== true) problems.push("not complete");
if (got.messages !== 500) problems.push(`${got.messages} messages, not 500`);
if (!same(Object.keys(got.topics).sort(), ["fdi/health/accel", "fdi/health/gyro"])) problems.push(`topics ${Object.keys(got.topics)}`);
for (const g of ["gyro", "accel"]) {
  const t = got.topics[`fdi/health/${g}`] ?? {};
  if (t.count !== 250) problems.push(`${g}: ${t.count} messages, not 250`);
  if (t.schema !== "fdi::msg::Health") problems.push(`${g}: schema ${t.schema}`);
  if (!same(t.metadata, { dds_topic: "fdi/health", group_id: g })) problems.push(`${g}: metadata ${JSON.stringify(t.metadata)}`);
}
if (!(got.chunks > 1)) problems.push(`${got.chunks} chunks: expected several`);
subset(expected, got.topics["fdi/health/gyro"]?.last, "last gyro");
if (problems.length) { console.log(problems.join("\n")); process.exit(1); }
console.log(`  ${got.messages} messages in ${got.chunks} chunks, 250 per topic, last gyro message as written`);
' "$tmp/whole.json" "$tmp/expected.json" || fail "the whole file read back wrong"

# The file's layout, from its summary: the last chunk (where to cut), the messages before it,
# and the middle of the first chunk's compressed records (where to flip a byte).
read -r cut before chunks_before flip < <(js '
import { open } from "node:fs/promises";
import { McapIndexedReader } from "@mcap/core";
import { decompress } from "fzstd";
const handle = await open(process.argv[2], "r");
const readable = { size: async () => BigInt((await handle.stat()).size),
  read: async (offset, length) => { const b = new Uint8Array(Number(length)); await handle.read(b, 0, b.length, Number(offset)); return b; } };
const r = await McapIndexedReader.Initialize({ readable, decompressHandlers: { zstd: (b) => decompress(b) } });
const chunks = [...r.chunkIndexes].sort((a, b) => Number(a.chunkStartOffset - b.chunkStartOffset));
const last = chunks.at(-1), first = chunks[0];
let before = 0;
for await (const m of r.readMessages()) if (m.logTime < last.messageStartTime) ++before;
// a Chunk record: opcode 1 + length 8 + start 8 + end 8 + uncompressed size 8 + crc 4, compression string, records length 8
const records = first.chunkStartOffset + 45n + BigInt(first.compression.length) + 8n;
console.log(`${last.chunkStartOffset + last.chunkLength / 2n} ${before} ${chunks.length - 1} ${records + first.compressedSize / 2n}`);
await handle.close();
' "$tmp/health.mcap") || fail "cannot read the layout of the file"

# ---- 2. cut in the middle of its last chunk ----
head -c "$cut" "$tmp/health.mcap" >"$tmp/cut.mcap"
node "$checker" "$tmp/cut.mcap" --truncated >"$tmp/cut.json" 2>"$tmp/cut.err" || { cat "$tmp/cut.err"; fail "checker failed on the truncated file"; }
js '
import { readFileSync } from "node:fs";
const got = JSON.parse(readFileSync(process.argv[2], "utf8"));
const [before, chunks] = process.argv.slice(3).map(Number);
const counts = Object.values(got.topics).map((t) => t.count);
if (got.complete !== false || got.messages !== before || got.chunks !== chunks || !(before > 0 && before < 500) ||
    counts.reduce((a, b) => a + b, 0) !== before) {
  console.log(`read ${JSON.stringify({ ...got, topics: counts })}, expected ${before} messages in ${chunks} chunks, incomplete`);
  process.exit(1);
}
console.log(`truncated at byte ${process.argv[5]}: ${got.messages} messages of ${chunks} whole chunks read, every one decoded`);
' "$tmp/cut.json" "$before" "$chunks_before" "$cut" || fail "the truncated file read back wrong"
if node "$checker" "$tmp/cut.mcap" >/dev/null 2>"$tmp/cut_whole.err"; then
  fail "the truncated file passed as a whole file"
fi
echo "  as a whole file refused: $(cat "$tmp/cut_whole.err")"

# ---- 3. one byte flipped in the first chunk's compressed records ----
cp "$tmp/health.mcap" "$tmp/flipped.mcap"
byte=$(od -An -tu1 -j "$flip" -N1 "$tmp/flipped.mcap" | tr -d ' ')
printf "\\$(printf %03o $((byte ^ 0xff)))" | dd of="$tmp/flipped.mcap" bs=1 seek="$flip" conv=notrunc status=none
cmp -s "$tmp/health.mcap" "$tmp/flipped.mcap" && fail "the byte at $flip was not flipped"
for mode in "" --truncated; do
  set +e
  node "$checker" "$tmp/flipped.mcap" $mode >/dev/null 2>"$tmp/flipped.err"
  rc=$?
  set -e
  [[ $rc == 1 ]] || fail "a flipped byte at $flip: checker ${mode:-(whole)} exited $rc, not 1"
  [[ -s $tmp/flipped.err ]] || fail "a flipped byte: no reason on stderr"
done
echo "byte $flip flipped: refused ($(head -c 200 "$tmp/flipped.err"))"

# ---- 4. uncompressed chunks ----
"$sample" "$tmp/plain.mcap" 50 none >/dev/null || fail "mcap_sample (none) exited $?"
node "$checker" "$tmp/plain.mcap" >"$tmp/plain.json" 2>"$tmp/plain.err" || { cat "$tmp/plain.err"; fail "checker refused the uncompressed file"; }
js '
import { readFileSync } from "node:fs";
const got = JSON.parse(readFileSync(process.argv[2], "utf8"));
if (!got.complete || got.messages !== 50) { console.log(JSON.stringify(got).slice(0, 300)); process.exit(1); }
console.log(`uncompressed: ${got.messages} messages in ${got.chunks} chunks, complete`);
' "$tmp/plain.json" || fail "the uncompressed file read back wrong"

echo "PASS"
