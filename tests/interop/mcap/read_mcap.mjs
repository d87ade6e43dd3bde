#!/usr/bin/env node
// Independent MCAP reader for the interop test: reads FILE with the official TypeScript
// implementation (@mcap/core) and prints one JSON object describing everything in it.
//
//   node read_mcap.mjs FILE [--mode indexed|stream|auto]
//
// indexed: McapIndexedReader over a file handle (Footer -> summary -> chunk indexes), CRCs checked.
// stream:  McapStreamReader over the whole file (linear, works without summary), CRCs checked.
// auto:    indexed, falling back to stream when the file has no usable summary (default).
//
// Times are decimal strings (uint64 nanoseconds do not fit a JS number); message data is given
// as its SHA-256 and length, schema data as hex.
import { open, readFile } from "node:fs/promises";
import { createHash } from "node:crypto";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";
import zstd from "@foxglove/wasm-zstd";
import decompressLZ4 from "@foxglove/wasm-lz4";

function usage(msg) {
  process.stderr.write(`read_mcap.mjs: ${msg}\nusage: node read_mcap.mjs FILE [--mode indexed|stream|auto]\n`);
  process.exit(2);
}

const args = process.argv.slice(2);
let file;
let mode = "auto";
for (let i = 0; i < args.length; ++i) {
  if (args[i] === "--mode") {
    mode = args[++i];
    if (!["indexed", "stream", "auto"].includes(mode)) usage(`--mode must be indexed, stream or auto, got '${mode}'`);
  } else if (file === undefined) {
    file = args[i];
  } else {
    usage(`unexpected argument '${args[i]}'`);
  }
}
if (file === undefined) usage("missing FILE");

await zstd.isLoaded;
await decompressLZ4.isLoaded;
const decompressHandlers = {
  zstd: (buffer, size) => zstd.decompress(buffer, Number(size)),
  lz4: (buffer, size) => decompressLZ4(buffer, Number(size)),
};

const hex = (bytes) => Buffer.from(bytes).toString("hex");
const sha256 = (bytes) => createHash("sha256").update(bytes).digest("hex");

function describeSchema(s) {
  return { id: s.id, name: s.name, encoding: s.encoding, data_hex: hex(s.data) };
}
function describeChannel(c) {
  return {
    id: c.id,
    schema_id: c.schemaId,
    topic: c.topic,
    message_encoding: c.messageEncoding,
    metadata: Object.fromEntries(c.metadata),
  };
}
function describeMessage(m) {
  return {
    channel: m.channelId,
    sequence: m.sequence,
    log_time: m.logTime.toString(),
    publish_time: m.publishTime.toString(),
    size: m.data.byteLength,
    sha256: sha256(m.data),
  };
}
function countByChannel(messages) {
  const counts = {};
  for (const m of messages) counts[m.channel] = (counts[m.channel] ?? 0) + 1;
  return counts;
}

async function readIndexed(path) {
  const handle = await open(path, "r");
  try {
    const reader = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(handle), decompressHandlers });
    const messages = [];
    for await (const m of reader.readMessages({ validateCrcs: true })) messages.push(describeMessage(m));
    const st = reader.statistics;
    return {
      reader: "indexed",
      header: { profile: reader.header.profile, library: reader.header.library },
      schemas: [...reader.schemasById.values()].map(describeSchema),
      channels: [...reader.channelsById.values()].map(describeChannel),
      chunk_count: reader.chunkIndexes.length,
      chunk_compressions: [...new Set(reader.chunkIndexes.map((c) => c.compression))],
      statistics: st && {
        message_count: st.messageCount.toString(),
        channel_message_counts: Object.fromEntries([...st.channelMessageCounts].map(([k, v]) => [k, v.toString()])),
        message_start_time: st.messageStartTime.toString(),
        message_end_time: st.messageEndTime.toString(),
      },
      message_counts: countByChannel(messages),
      messages,
    };
  } finally {
    await handle.close();
  }
}

async function readStream(path) {
  const reader = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  reader.append(await readFile(path));
  const out = { reader: "stream", header: undefined, schemas: [], channels: [], chunk_count: 0, messages: [] };
  const compressions = new Set();
  for (let r; (r = reader.nextRecord()); ) {
    if (r.type === "Header") out.header = { profile: r.profile, library: r.library };
    else if (r.type === "Schema" && !out.schemas.some((s) => s.id === r.id)) out.schemas.push(describeSchema(r));
    else if (r.type === "Channel" && !out.channels.some((c) => c.id === r.id)) out.channels.push(describeChannel(r));
    else if (r.type === "Message") out.messages.push(describeMessage(r));
    else if (r.type === "DataEnd") out.data_section_crc = r.dataSectionCrc;
  }
  out.complete = reader.done();
  out.message_counts = countByChannel(out.messages);
  return out;
}

try {
  let result;
  if (mode === "stream") {
    result = await readStream(file);
  } else {
    try {
      result = await readIndexed(file);
    } catch (e) {
      if (mode === "indexed") throw e;
      result = await readStream(file);
      result.indexed_error = String(e?.message ?? e);
    }
  }
  process.stdout.write(JSON.stringify(result) + "\n");
} catch (e) {
  process.stderr.write(`read_mcap.mjs: ${file}: ${e?.stack ?? e}\n`);
  process.exit(1);
}
