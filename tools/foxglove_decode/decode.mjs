// Decode transmission_sim data with Foxglove's own decoders (issue 12), the way Foxglove opens it.
//
//   node decode.mjs bag FILE.mcap      every message of every channel of an MCAP file
//   node decode.mjs frames FILE.json   CDR frames given with the schemas a live bridge advertised:
//                                      {"channels": {topic: {schemaName, schema}},
//                                       "frames": [{topic, cdr_base64}]}
//
// Writes one JSON line per message, {"topic", "log_time_ns", "value"}, in file order. Values are
// plain JSON: typed arrays become arrays, bigint becomes {"int": "<decimal>"}, a non-finite
// number or -0 becomes {"float": "NaN" | "Infinity" | "-Infinity" | "-0"}; every other double is printed by
// JSON.stringify in its shortest round-trip form, so a reader comparing with Python sees the same
// bits. The first schema Foxglove cannot parse or message it cannot decode ends the run with exit
// code 1 and one line naming the channel, as Foxglove stops there.

import { readFileSync, openSync, readSync, fstatSync } from "node:fs";
import { McapIndexedReader } from "@mcap/core";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import { decompress } from "fzstd";

function plain(value) {
  if (typeof value === "bigint") return { int: value.toString() };
  if (typeof value === "number") {
    if (Object.is(value, -0)) return { float: "-0" }; // JSON.stringify(-0) would print 0
    return Number.isFinite(value) ? value : { float: String(value) };
  }
  if (ArrayBuffer.isView(value)) return Array.from(value, plain);
  if (Array.isArray(value)) return value.map(plain);
  if (value !== null && typeof value === "object") {
    const out = {};
    for (const [k, v] of Object.entries(value)) out[k] = plain(v);
    return out;
  }
  return value;
}

function readerFor(topic, schemaName, schemaText) {
  try {
    return new MessageReader(parse(schemaText, { ros2: true }));
  } catch (err) {
    throw new Error(`${topic}: Foxglove cannot parse the schema of ${schemaName}: ${err.message}`);
  }
}

function emit(topic, logTime, reader, data) {
  let value;
  try {
    value = reader.readMessage(data);
  } catch (err) {
    throw new Error(`${topic}: Foxglove cannot decode a message at ${logTime} ns: ${err.message}`);
  }
  process.stdout.write(JSON.stringify({ topic, log_time_ns: String(logTime), value: plain(value) }) + "\n");
}

async function decodeBag(path) {
  const fd = openSync(path, "r");
  const readable = {
    size: async () => BigInt(fstatSync(fd).size),
    read: async (offset, length) => {
      const buf = Buffer.alloc(Number(length));
      readSync(fd, buf, 0, Number(length), Number(offset));
      return new Uint8Array(buf.buffer, buf.byteOffset, buf.byteLength);
    },
  };
  const reader = await McapIndexedReader.Initialize({
    readable,
    decompressHandlers: { zstd: (data, size) => decompress(data, new Uint8Array(Number(size))) },
  });
  const readers = new Map();
  for (const [id, channel] of reader.channelsById) {
    const schema = reader.schemasById.get(channel.schemaId);
    if (schema.encoding !== "ros2msg" || channel.messageEncoding !== "cdr") {
      throw new Error(`${channel.topic}: schema encoding ${schema.encoding}, message encoding ${channel.messageEncoding}`);
    }
    readers.set(id, readerFor(channel.topic, schema.name, new TextDecoder().decode(schema.data)));
  }
  for await (const message of reader.readMessages({ validateCrcs: true })) {
    const channel = reader.channelsById.get(message.channelId);
    emit(channel.topic, message.logTime, readers.get(message.channelId), message.data);
  }
}

function decodeFrames(path) {
  const input = JSON.parse(readFileSync(path, "utf8"));
  const readers = new Map();
  for (const [topic, c] of Object.entries(input.channels)) {
    readers.set(topic, readerFor(topic, c.schemaName, c.schema));
  }
  for (const f of input.frames) {
    emit(f.topic, f.log_time_ns ?? 0, readers.get(f.topic), new Uint8Array(Buffer.from(f.cdr_base64, "base64")));
  }
}

const [mode, path] = process.argv.slice(2);
try {
  if (mode === "bag") await decodeBag(path);
  else if (mode === "frames") decodeFrames(path);
  else throw new Error(`usage: node decode.mjs bag FILE.mcap | frames FILE.json (got ${mode})`);
} catch (err) {
  process.stderr.write(`foxglove decode: ${err.message}\n`);
  process.exit(1);
}
