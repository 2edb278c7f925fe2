// Reads an MCAP file as Foxglove does, with its libraries (@mcap/core's indexed reader, which
// checks the summary, chunk indexes and CRCs; @foxglove/rosmsg2-serialization for CDR), and prints
// per topic the message count and the fields of its first message (arrays: their first 12), so that a test can check that
// storm's MCAP out opens and decodes in a reader no code of ours wrote.
// Usage: node check.mjs FILE.mcap   (prints JSON: {topic: {type, count, first: {...}}})
import fs from "node:fs";

import { McapIndexedReader } from "@mcap/core";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import zstd from "@foxglove/wasm-zstd";

const file = process.argv[2];
const fd = fs.openSync(file, "r");
const readable = {
  size: async () => BigInt(fs.fstatSync(fd).size),
  read: async (offset, size) => {
    const buf = Buffer.alloc(Number(size));
    fs.readSync(fd, buf, 0, Number(size), Number(offset));
    return new Uint8Array(buf.buffer, buf.byteOffset, buf.byteLength);
  },
};
await zstd.isLoaded;
const reader = await McapIndexedReader.Initialize({
  readable,
  decompressHandlers: { zstd: (data, size) => zstd.decompress(data, Number(size)) },
});
const readers = new Map();
const out = {};
let last = -1n;
for await (const m of reader.readMessages()) {
  const channel = reader.channelsById.get(m.channelId);
  const schema = reader.schemasById.get(channel.schemaId);
  if (!readers.has(schema.id))
    readers.set(schema.id, new MessageReader(parse(new TextDecoder().decode(schema.data), { ros2: true })));
  const msg = readers.get(schema.id).readMessage(m.data);
  if (m.logTime < last) throw new Error(`${file}: log times go back on ${channel.topic}`);
  last = m.logTime;
  const t = (out[channel.topic] ??= { type: schema.name, count: 0 });
  if (t.count++ === 0)
    t.first = Object.fromEntries(Object.entries(msg).map(([k, v]) => [k, ArrayBuffer.isView(v) ? Array.from(v.slice(0, 12)) : v]));
}
console.log(JSON.stringify(out, (k, v) => (typeof v === "bigint" ? Number(v) : v)));
