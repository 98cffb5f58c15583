// node tests/js/mcap_check.mjs FILE [--truncated]
//
// Reads an MCAP file with the official readers (@mcap/core) and decodes every message with
// Foxglove's OMG IDL deserializer (@foxglove/omgidl-serialization), as Foxglove Studio does:
//  - McapStreamReader (CRCs validated) from the first byte: every Schema, Channel and Message;
//    a message must come after its channel and schema (a stream reader knows nothing else);
//  - without --truncated the file must be complete (the reader done() at its end), its DataEnd
//    CRC must match the data section, and McapIndexedReader must open it (summary CRC checked)
//    and yield as many messages, with statistics matching the stream's counts;
//  - with --truncated the file may end anywhere (a killed recorder): what was read is reported,
//    a parse error is still a failure.
// Every channel's schema must be "omgidl" (the root type is the schema's name); every message
// must decode. Output: one JSON object on stdout,
//   {"complete": bool, "messages": N, "chunks": K,
//    "topics": {"<topic>": {"count": n, "schema": "<name>", "metadata": {...}, "last": {...}}}}
// ("last": the last message decoded; bigints as numbers when exact, else strings).
// Exit 0 on success, 1 on any failure (the reason on stderr), 2 on a usage error.
import { open, readFile } from "node:fs/promises";
import { crc32 } from "node:zlib";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { decompress } from "fzstd";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";

const decompressHandlers = { zstd: (buffer) => decompress(buffer) };  // no lz4: we never write it

class Failure extends Error {}
const fail = (reason) => { throw new Failure(reason); };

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

/** An IReadable over a file, for McapIndexedReader. */
async function fileReadable(path) {
  const handle = await open(path, "r");
  const { size } = await handle.stat();
  return {
    handle,
    size: async () => BigInt(size),
    read: async (offset, length) => {
      const buffer = new Uint8Array(Number(length));
      const { bytesRead } = await handle.read(buffer, 0, buffer.length, Number(offset));
      if (bytesRead !== buffer.length) fail(`short read at ${offset}: ${bytesRead} of ${length} bytes`);
      return buffer;
    },
  };
}

async function check(path, truncated) {
  const bytes = new Uint8Array(await readFile(path));
  const stream = new McapStreamReader({ validateCrcs: true, includeChunks: true, decompressHandlers });
  stream.append(bytes);
  const schemas = new Map();   // id -> Schema record
  const channels = new Map();  // id -> {channel, reader, count, last}
  const readers = new Map();   // schema id -> MessageReader
  let messages = 0, chunks = 0;
  for (let record; (record = stream.nextRecord()); ) {
    switch (record.type) {
      case "Schema": if (!schemas.has(record.id)) schemas.set(record.id, record); break;  // again in the summary
      case "Chunk": ++chunks; break;
      case "Channel": {
        if (channels.has(record.id)) break;  // again in the summary
        const schema = schemas.get(record.schemaId) ?? fail(`channel ${record.topic}: schema ${record.schemaId} not read before it`);
        if (schema.encoding !== "omgidl") fail(`channel ${record.topic}: schema encoding "${schema.encoding}", not "omgidl"`);
        if (!readers.has(schema.id)) {
          try {
            readers.set(schema.id, new MessageReader(schema.name, parseIDL(new TextDecoder().decode(schema.data))));
          } catch (e) {
            fail(`schema ${schema.name} (channel ${record.topic}) does not parse: ${e.message}`);
          }
        }
        channels.set(record.id, { channel: record, schema, reader: readers.get(schema.id), count: 0, last: null });
        break;
      }
      case "Message": {
        const c = channels.get(record.channelId) ?? fail(`message ${messages}: channel ${record.channelId} not read before it`);
        try {
          c.last = c.reader.readMessage(record.data);
        } catch (e) {
          fail(`topic ${c.channel.topic}: message #${c.count} (of the file: #${messages}) does not decode: ${e.message}`);
        }
        ++c.count;
        ++messages;
        break;
      }
      default: break;  // MessageIndex, summary records: the indexed reader checks them
    }
  }
  const complete = stream.done();
  if (!truncated) {
    if (!complete) fail(`incomplete file: ${stream.bytesRemaining()} bytes left unparsed, no footer reached`);
    const readable = await fileReadable(path);
    try {
      const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
      const dataCrc = crc32(bytes.subarray(0, Number(indexed.dataEndOffset)));
      if (indexed.dataSectionCrc !== undefined && indexed.dataSectionCrc !== dataCrc)
        fail(`data section CRC ${dataCrc}, DataEnd says ${indexed.dataSectionCrc}`);
      let indexedMessages = 0;
      for await (const m of indexed.readMessages()) {
        if (!channels.has(m.channelId)) fail(`indexed reader: message on unknown channel ${m.channelId}`);
        ++indexedMessages;
      }
      if (indexedMessages !== messages) fail(`indexed reader: ${indexedMessages} messages, stream reader ${messages}`);
      const stats = indexed.statistics ?? fail("no Statistics record in the summary");
      if (stats.messageCount !== BigInt(messages)) fail(`statistics: message_count ${stats.messageCount}, read ${messages}`);
      if (stats.chunkCount !== chunks || indexed.chunkIndexes.length !== chunks)
        fail(`statistics: ${stats.chunkCount} chunks, ${indexed.chunkIndexes.length} chunk indexes, read ${chunks}`);
      for (const [id, c] of channels) {
        const counted = stats.channelMessageCounts.get(id) ?? 0n;
        if (counted !== BigInt(c.count)) fail(`statistics: channel ${c.channel.topic} has ${counted} messages, read ${c.count}`);
      }
      for (const id of stats.channelMessageCounts.keys())
        if (!channels.has(id)) fail(`statistics: counts for channel ${id}, never read`);
    } finally {
      await readable.handle.close();
    }
  }
  const topics = {};
  for (const c of channels.values()) {
    topics[c.channel.topic] = {
      count: c.count, schema: c.schema.name, metadata: toJson(c.channel.metadata), last: toJson(c.last),
    };
  }
  return { complete, messages, topics, chunks };
}

const args = process.argv.slice(2);
const truncated = args.includes("--truncated");
const files = args.filter((a) => a !== "--truncated");
if (files.length !== 1 || files[0].startsWith("--")) {
  process.stderr.write("usage: node mcap_check.mjs FILE [--truncated]\n");
  process.exit(2);
}
try {
  process.stdout.write(JSON.stringify(await check(files[0], truncated)) + "\n");
} catch (e) {
  process.stderr.write(`mcap_check: ${files[0]}: ${e instanceof Failure ? e.message : e.message ?? e}\n`);
  process.exit(1);
}
