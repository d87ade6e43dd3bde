#!/usr/bin/env node
// Independent Foxglove WebSocket client for the viewer test: connects to URL with the official
// @foxglove/ws-protocol client (over the `ws` package: Node 20 has no global WebSocket),
// subscribes to every channel the server advertises, decodes each message by its channel's
// encoding and schema, and prints one JSON summary on stdout.
//
//   node client.mjs URL [--seconds S] [--expect TOPIC,TOPIC,...] [--min N]
//
// Stops when every --expect topic has at least N (default 1) decoded messages, or after S
// seconds (default 10). Exit 0 when every expected topic was received, 1 otherwise, 2 for bad
// arguments or a connection that failed.
//
// Per channel the summary has count, bytes, decode errors and the last message decoded:
// images: format, width and height read from the JPEG SOF / PNG IHDR header; poses: position
// and orientation; paths: pose count and the first and last position; point clouds: point
// count and the first point; scene updates: entities and line/point counts; other JSON: the
// message itself.
import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;

function usage(msg) {
  process.stderr.write(`client.mjs: ${msg}\nusage: node client.mjs URL [--seconds S] [--expect T1,T2] [--min N]\n`);
  process.exit(2);
}

const args = process.argv.slice(2);
let url;
let seconds = 10;
let expect = [];
let min = 1;
for (let i = 0; i < args.length; ++i) {
  const a = args[i];
  if (a === "--seconds") seconds = Number(args[++i]);
  else if (a === "--expect") expect = (args[++i] ?? "").split(",").filter((t) => t.length > 0);
  else if (a === "--min") min = Number(args[++i]);
  else if (url === undefined) url = a;
  else usage(`unexpected argument '${a}'`);
}
if (url === undefined) usage("missing URL");
if (!(seconds > 0)) usage("--seconds must be a positive number");
if (!(Number.isInteger(min) && min >= 1)) usage("--min must be an integer >= 1");

const decoder = new TextDecoder();

/// Width and height of a JPEG (first SOFn marker) or PNG (IHDR) image, or null.
function imageSize(bytes) {
  if (bytes.length > 24 && bytes[0] === 0x89 && bytes[1] === 0x50 && bytes[2] === 0x4e && bytes[3] === 0x47) {
    const v = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    return { width: v.getUint32(16), height: v.getUint32(20) };
  }
  if (bytes.length > 4 && bytes[0] === 0xff && bytes[1] === 0xd8) {
    let i = 2;
    while (i + 9 < bytes.length) {
      if (bytes[i] !== 0xff) return null;
      const marker = bytes[i + 1];
      const length = (bytes[i + 2] << 8) | bytes[i + 3];
      const sof = marker >= 0xc0 && marker <= 0xcf && marker !== 0xc4 && marker !== 0xc8 && marker !== 0xcc;
      if (sof) return { height: (bytes[i + 5] << 8) | bytes[i + 6], width: (bytes[i + 7] << 8) | bytes[i + 8] };
      i += 2 + length;
    }
  }
  return null;
}

function describe(schemaName, msg) {
  switch (schemaName) {
    case "foxglove.CompressedImage": {
      const data = Buffer.from(msg.data, "base64");
      return { format: msg.format, frame_id: msg.frame_id, bytes: data.length, ...(imageSize(data) ?? {}) };
    }
    case "foxglove.PoseInFrame":
      return { frame_id: msg.frame_id, timestamp: msg.timestamp, position: msg.pose.position, orientation: msg.pose.orientation };
    case "foxglove.PosesInFrame":
      return {
        frame_id: msg.frame_id,
        poses: msg.poses.length,
        first: msg.poses[0]?.position ?? null,
        last: msg.poses[msg.poses.length - 1]?.position ?? null,
      };
    case "foxglove.PointCloud": {
      const data = Buffer.from(msg.data, "base64");
      const points = msg.point_stride > 0 ? Math.floor(data.length / msg.point_stride) : 0;
      const first = points > 0 ? [0, 4, 8].map((o) => data.readFloatLE(o)) : null;
      return { frame_id: msg.frame_id, points, fields: msg.fields.map((f) => f.name), first };
    }
    case "foxglove.SceneUpdate":
      return {
        entities: msg.entities.length,
        ids: msg.entities.map((e) => e.id),
        lines: msg.entities.reduce((n, e) => n + e.lines.length, 0),
        line_points: msg.entities.map((e) => e.lines.map((l) => l.points.length)),
      };
    default:
      return msg;
  }
}

const channels = new Map(); // id -> summary
const bySubscription = new Map(); // subscription id -> channel id
const statuses = [];
let serverInfo = null;

function done() {
  return expect.every((t) => [...channels.values()].some((c) => c.topic === t && c.count >= min));
}

function finish(code) {
  const summary = {
    url,
    server: serverInfo,
    statuses,
    channels: [...channels.values()],
    expected: expect,
    missing: expect.filter((t) => ![...channels.values()].some((c) => c.topic === t && c.count >= min)),
  };
  process.stdout.write(JSON.stringify(summary, null, 1) + "\n");
  process.exit(code);
}

const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
const client = new FoxgloveClient({ ws });
const timer = setTimeout(() => finish(done() ? 0 : 1), seconds * 1000);

client.on("error", (e) => {
  process.stderr.write(`client.mjs: ${e?.message ?? e}\n`);
  clearTimeout(timer);
  finish(2);
});
client.on("serverInfo", (info) => {
  serverInfo = { name: info.name, capabilities: info.capabilities, subprotocol: ws.protocol };
});
client.on("status", (s) => statuses.push({ level: s.level, message: s.message }));
client.on("advertise", (list) => {
  for (const c of list) {
    if (channels.has(c.id)) continue;
    let schemaOk = true;
    if (c.encoding === "json") {
      try {
        JSON.parse(c.schema);
      } catch {
        schemaOk = false;
      }
    }
    channels.set(c.id, {
      id: c.id, topic: c.topic, encoding: c.encoding, schemaName: c.schemaName, schema_is_json: schemaOk,
      count: 0, bytes: 0, decode_errors: 0, last: null, last_timestamp_ns: null,
    });
    bySubscription.set(client.subscribe(c.id), c.id);
  }
});
client.on("message", ({ subscriptionId, timestamp, data }) => {
  const ch = channels.get(bySubscription.get(subscriptionId));
  if (!ch) return;
  ch.bytes += data.byteLength;
  try {
    if (ch.encoding !== "json") throw new Error(`encoding ${ch.encoding} not decoded by this client`);
    const msg = JSON.parse(decoder.decode(data));
    ch.last = describe(ch.schemaName, msg);
    ch.count += 1;
    ch.last_timestamp_ns = timestamp.toString();
  } catch (e) {
    ch.decode_errors += 1;
    ch.last_error = String(e?.message ?? e);
  }
  if (expect.length > 0 && done()) {
    clearTimeout(timer);
    finish(0);
  }
});
