// foxglove_check.mjs: reads a live Foxglove WebSocket server (fdi-monitor --foxglove,
// monitor/foxglove_server.hpp) with Foxglove's own client, FoxgloveClient of
// @foxglove/ws-protocol over the `ws` WebSocket, as Foxglove Studio does:
//   - the handshake selects the subprotocol foxglove.websocket.v1; serverInfo comes first;
//   - waits for the advertisement of --topic, checks its encoding (cdr), schema encoding
//     (omgidl) and schema name (--schema-name);
//   - subscribes to every advertised cdr/omgidl channel (those advertised later too) and decodes
//     every message with Foxglove's OMG IDL parser and CDR deserializer (parseIDL, MessageReader);
//   - on --topic, waits for a message with state ISOLATED (GroupState's 3rd enumerator: 2; the
//     reader gives enums as their numbers) and isolated_channel == --isolated-channel.
// Prints one JSON object on stdout: {"ok", "seen_ns" (wall clock when that message was decoded,
// null if never), "messages" (decoded on --topic), "per_topic", "channels" (topics advertised),
// "advertise_batches" (the topics of each advertise received, in order), "protocol", "server"
// (its serverInfo), "server_info_ns" (wall clock when it came), "last" (the last message decoded
// on --topic), "last_log_time_ns" (its Message Data timestamp), "failures"}; exit 0 when
// seen and nothing failed, 1 otherwise (--timeout-s without it, a bad advertisement, a message
// that does not decode, the connection closed).
//   node foxglove_check.mjs --url ws://127.0.0.1:PORT [--topic fdi/health/gyro]
//        [--schema-name fdi::msg::Health] [--isolated-channel 1] [--timeout-s 10] [--progress]
// --progress: "message N" on stderr for each message decoded on --topic.
import pkg from "@foxglove/ws-protocol";
import WebSocket from "ws";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";

const { FoxgloveClient } = pkg;
const ISOLATED = 2;  // fdi::msg::GroupState: NOMINAL, FAULT_DETECTED, ISOLATED, DEGRADED, STALE

function parseArgs(argv) {
  const a = { url: null, topic: "fdi/health/gyro", schemaName: "fdi::msg::Health", isolatedChannel: 1, timeoutS: 10,
              progress: false };
  for (let i = 0; i < argv.length; i++) {
    const k = argv[i];
    const v = () => {
      if (i + 1 >= argv.length) usage(`${k} needs a value`);
      return argv[++i];
    };
    if (k === "--url") a.url = v();
    else if (k === "--topic") a.topic = v();
    else if (k === "--schema-name") a.schemaName = v();
    else if (k === "--isolated-channel") a.isolatedChannel = Number(v());
    else if (k === "--timeout-s") a.timeoutS = Number(v());
    else if (k === "--progress") a.progress = true;
    else usage(`unknown option ${k}`);
  }
  if (!a.url) usage("--url is required");
  if (!Number.isInteger(a.isolatedChannel) || !(a.timeoutS > 0)) usage("bad --isolated-channel or --timeout-s");
  return a;
}

function usage(why) {
  process.stderr.write(`foxglove_check: ${why}\nusage: node foxglove_check.mjs --url ws://HOST:PORT [--topic T] ` +
    `[--schema-name N] [--isolated-channel C] [--timeout-s S] [--progress]\n`);
  process.exit(2);
}

/** Decoded values as plain JSON: bigints as numbers when exact, typed arrays as arrays, Maps as objects. */
function toJson(v) {
  if (typeof v === "bigint") {
    return v >= BigInt(Number.MIN_SAFE_INTEGER) && v <= BigInt(Number.MAX_SAFE_INTEGER) ? Number(v) : String(v);
  }
  if (ArrayBuffer.isView(v)) return Array.from(v, toJson);
  if (Array.isArray(v)) return v.map(toJson);
  if (v instanceof Map) return Object.fromEntries([...v].map(([k, x]) => [String(k), toJson(x)]));
  if (v !== null && typeof v === "object") return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, toJson(x)]));
  return v;
}

/** Wall clock in ns (sub-millisecond), comparable to the server's isolated_ns. */
const wallNs = () => Math.round((performance.timeOrigin + performance.now()) * 1e6);

const args = parseArgs(process.argv.slice(2));
const result = { ok: false, seen_ns: null, messages: 0, per_topic: {}, channels: [], advertise_batches: [],
                 protocol: null, server: null, server_info_ns: null, last: null, failures: [] };
let finished = false;
let client = null;
let ws = null;

function finish() {
  if (finished) return;
  finished = true;
  result.ok = result.seen_ns !== null && result.failures.length === 0;
  process.stdout.write(JSON.stringify(result) + "\n");
  try { client?.close(); } catch { /* closing anyway */ }
  // exit once stdout is flushed
  process.stdout.write("", () => process.exit(result.ok ? 0 : 1));
}
const failure = (what) => {
  result.failures.push(what);
  finish();
};

const timer = setTimeout(() => failure(`timeout after ${args.timeoutS} s`), args.timeoutS * 1000);
timer.unref?.();

ws = new WebSocket(args.url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
client = new FoxgloveClient({ ws });
const channels = new Map();       // channel id -> {topic, reader}
const subscriptions = new Map();  // subscription id -> channel id

client.on("open", () => {
  result.protocol = ws.protocol;
  if (ws.protocol !== FoxgloveClient.SUPPORTED_SUBPROTOCOL) failure(`subprotocol selected: '${ws.protocol}'`);
});
client.on("error", (e) => failure(`client error: ${e?.message ?? e}`));
client.on("close", (e) => { if (!finished) failure(`connection closed (code ${e?.code})`); });
client.on("serverInfo", (info) => {
  result.server_info_ns = wallNs();
  result.server = { name: info.name, capabilities: info.capabilities, supportedEncodings: info.supportedEncodings,
                    sessionId: info.sessionId };
  if (!Array.isArray(info.capabilities)) failure("serverInfo without capabilities");
});
client.on("status", (s) => failure(`server status (level ${s.level}): ${s.message}`));
client.on("advertise", (list) => {
  if (result.server === null) failure("advertise before serverInfo");
  result.advertise_batches.push(list.map((ch) => ch.topic));
  for (const ch of list) {
    result.channels.push(ch.topic);
    if (ch.topic === args.topic) {
      if (ch.encoding !== "cdr") failure(`${ch.topic}: encoding '${ch.encoding}', not cdr`);
      if (ch.schemaEncoding !== "omgidl") failure(`${ch.topic}: schemaEncoding '${ch.schemaEncoding}', not omgidl`);
      if (ch.schemaName !== args.schemaName) failure(`${ch.topic}: schemaName '${ch.schemaName}', not ${args.schemaName}`);
    }
    if (ch.encoding !== "cdr" || ch.schemaEncoding !== "omgidl") continue;
    let reader;
    try {
      reader = new MessageReader(ch.schemaName, parseIDL(ch.schema));
    } catch (e) {
      failure(`${ch.topic}: schema ${ch.schemaName} does not parse: ${e.message}`);
      return;
    }
    channels.set(ch.id, { topic: ch.topic, reader });
    subscriptions.set(client.subscribe(ch.id), ch.id);
  }
});
client.on("message", ({ subscriptionId, timestamp, data }) => {
  if (finished) return;
  const channelId = subscriptions.get(subscriptionId);
  const ch = channels.get(channelId);
  if (!ch) return failure(`a message on unknown subscription ${subscriptionId}`);
  let m;
  try {
    m = ch.reader.readMessage(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
  } catch (e) {
    return failure(`${ch.topic}: a message that does not decode: ${e.message}`);
  }
  result.per_topic[ch.topic] = (result.per_topic[ch.topic] ?? 0) + 1;
  if (typeof timestamp !== "bigint" || timestamp <= 0n) return failure(`${ch.topic}: message timestamp ${timestamp}`);
  if (ch.topic !== args.topic) return;
  result.messages++;
  result.last = toJson(m);
  result.last_log_time_ns = toJson(timestamp);
  if (args.progress) process.stderr.write(`message ${result.messages}\n`);
  if (m.state === ISOLATED && m.isolated_channel === args.isolatedChannel) {
    result.seen_ns = wallNs();
    finish();
  }
});
