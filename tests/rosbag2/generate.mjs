// Writes the ROS 2 recordings storm's rosbag2 tests read, with libraries no code of STORM-SIL wrote:
// @mcap/core (the MCAP container), @foxglove/rosmsg (parsing .msg definitions) and
// @foxglove/rosmsg2-serialization (CDR), @foxglove/wasm-zstd and lz4js (chunk compression).
//
// The scene, exact: a sensor at rest 1 m above the floor of a 10 x 8 x 3 m box room, and a
// 0.6 x 0.6 x 1.6 m box walking at 1 m/s along y = 2 m from x = -2 m, for 4 s at 10 Hz. Rays in a
// grid (1 deg in azimuth, 2 deg in elevation from -7 to 51 deg), fired over each 0.1 s scan by
// azimuth. Ground truth as storm_sil/msg/Truth (its definition from ros/msg/), so storm scores it.
//
// Usage: node generate.mjs OUT_DIR [SOURCE_DIR]   (writes *.mcap and sqlite_rows.bin, see writeRows;
// SOURCE_DIR: the STORM-SIL tree, for ros/msg/, default this file's ../..)
import fs from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";

import { McapWriter } from "@mcap/core";
import { parse } from "@foxglove/rosmsg";
import { MessageWriter } from "@foxglove/rosmsg2-serialization";
import zstd from "@foxglove/wasm-zstd";
import lz4 from "lz4js";

const out = process.argv[2];
const source = process.argv[3] ?? path.join(path.dirname(fileURLToPath(import.meta.url)), "../..");
if (!out) throw new Error("usage: node generate.mjs OUT_DIR");
fs.mkdirSync(out, { recursive: true });

// --- message definitions, as ROS 2 (Humble) ships them ---------------------------------------------
const SEP = "\n================================================================================\n";
const defs = {
  "builtin_interfaces/Time": "int32 sec\nuint32 nanosec\n",
  "std_msgs/Header": "builtin_interfaces/Time stamp\nstring frame_id\n",
  "sensor_msgs/PointField":
    "uint8 INT8=1\nuint8 UINT8=2\nuint8 INT16=3\nuint8 UINT16=4\nuint8 INT32=5\nuint8 UINT32=6\nuint8 FLOAT32=7\nuint8 FLOAT64=8\n" +
    "string name\nuint32 offset\nuint8 datatype\nuint32 count\n",
  "sensor_msgs/PointCloud2":
    "std_msgs/Header header\nuint32 height\nuint32 width\nPointField[] fields\nbool is_bigendian\nuint32 point_step\n" +
    "uint32 row_step\nuint8[] data\nbool is_dense\n",
  "livox_ros_driver2/CustomPoint":
    "uint32 offset_time\nfloat32 x\nfloat32 y\nfloat32 z\nuint8 reflectivity\nuint8 tag\nuint8 line\n",
  "livox_ros_driver2/CustomMsg":
    "std_msgs/Header header\nuint64 timebase\nuint32 point_num\nuint8 lidar_id\nuint8[3] rsvd\nCustomPoint[] points\n",
  "geometry_msgs/Point": "float64 x\nfloat64 y\nfloat64 z\n",
  "geometry_msgs/Vector3": "float64 x\nfloat64 y\nfloat64 z\n",
  "geometry_msgs/Quaternion": "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n",
  "geometry_msgs/Pose": "Point position\nQuaternion orientation\n",
  "geometry_msgs/PoseWithCovariance": "Pose pose\nfloat64[36] covariance\n",
  "geometry_msgs/Twist": "Vector3 linear\nVector3 angular\n",
  "geometry_msgs/TwistWithCovariance": "Twist twist\nfloat64[36] covariance\n",
  "geometry_msgs/Transform": "Vector3 translation\nQuaternion rotation\n",
  "geometry_msgs/TransformStamped": "std_msgs/Header header\nstring child_frame_id\nTransform transform\n",
  "nav_msgs/Odometry":
    "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n" +
    "geometry_msgs/TwistWithCovariance twist\n",
  "tf2_msgs/TFMessage": "geometry_msgs/TransformStamped[] transforms\n",
  "foo_msgs/Bar": "int32 x\nstring<=8 label\n",
};
for (const name of ["TrueObject", "Truth"])
  defs[`storm_sil/${name}`] = fs.readFileSync(path.join(source, `ros/msg/storm_sil/${name}.msg`), "utf8");

// The type's full text: its own, then each type it uses (depth first, once each), as rosbag2 writes it.
function fullText(type) {
  const seen = new Set([type]);
  let text = defs[type];
  const walk = (t) => {
    const pkg = t.split("/")[0];
    for (const line of defs[t].split("\n")) {
      const ftype = line.split("#")[0].trim().split(/\s+/)[0];
      if (!ftype || line.includes("=")) continue;
      const base = ftype.replace(/\[.*\]$/, "");
      const full = base.includes("/") ? base : `${pkg}/${base}`;
      if (!(full in defs) || seen.has(full)) continue;
      seen.add(full);
      text += `${SEP}MSG: ${full}\n${defs[full]}`;
      walk(full);
    }
  };
  walk(type);
  return text;
}
const writers = {};
function cdr(type, message) {
  writers[type] ??= new MessageWriter(parse(fullText(type), { ros2: true }));
  return writers[type].writeMessage(message);
}
const ros2Name = (t) => t.replace("/", "/msg/");

// --- the scene ----------------------------------------------------------------------------------------
const T0 = 1700000000; // s
const SENSOR = [0, 0, 1];
const ROOM = { min: [-5, -4, 0], max: [5, 4, 3] };
const BOX = { half: [0.3, 0.3, 0.8], y: 2, x0: -2, speed: 1 };
const SCANS = 40;
const boxAt = (t) => {
  const c = [BOX.x0 + BOX.speed * (t - T0), BOX.y, BOX.half[2]];
  return { c, min: c.map((v, i) => v - BOX.half[i]), max: c.map((v, i) => v + BOX.half[i]) };
};
// The slab test: the ray's entry distance into the box, or Infinity.
function hitBox(o, d, min, max) {
  let t0 = -Infinity, t1 = Infinity;
  for (let i = 0; i < 3; ++i) {
    if (Math.abs(d[i]) < 1e-12) {
      if (o[i] < min[i] || o[i] > max[i]) return Infinity;
      continue;
    }
    let a = (min[i] - o[i]) / d[i], b = (max[i] - o[i]) / d[i];
    if (a > b) [a, b] = [b, a];
    t0 = Math.max(t0, a), t1 = Math.min(t1, b);
  }
  return t0 <= t1 && t0 > 0 ? t0 : Infinity;
}
// The ray's exit from inside the room.
function hitRoom(o, d) {
  let t = Infinity;
  for (let i = 0; i < 3; ++i)
    if (d[i] > 1e-12) t = Math.min(t, (ROOM.max[i] - o[i]) / d[i]);
    else if (d[i] < -1e-12) t = Math.min(t, (ROOM.min[i] - o[i]) / d[i]);
  return t;
}
// One scan k: its points (sensor frame; time in s), and how many fell on the box.
function scan(k) {
  const start = T0 + 0.1 * k;
  const points = [];
  let onBox = 0;
  for (let az = 0; az < 360; ++az) {
    const t = start + (az / 360) * 0.1;
    const box = boxAt(t);
    for (let el = -7; el <= 51; el += 2) {
      const a = (az * Math.PI) / 180, e = (el * Math.PI) / 180;
      const d = [Math.cos(e) * Math.cos(a), Math.cos(e) * Math.sin(a), Math.sin(e)];
      const tb = hitBox(SENSOR, d, box.min, box.max);
      const r = Math.min(tb, hitRoom(SENSOR, d));
      if (tb <= r) ++onBox;
      points.push({ x: r * d[0], y: r * d[1], z: r * d[2], t, line: (el + 7) / 2, intensity: tb <= r ? 120 : 40 });
    }
  }
  return { start, end: points[points.length - 1].t, points, onBox };
}

// --- messages -----------------------------------------------------------------------------------------
const stamp = (s) => {
  const ns = BigInt(Math.round(s * 1e9));
  return { sec: Number(ns / 1000000000n), nanosec: Number(ns % 1000000000n) };
};
const field = (name, offset, datatype) => ({ name, offset, datatype, count: 1 });
function cloud2(s, layout) {
  const step = { livox: 26, ouster: 20, none: 16 }[layout];
  const buf = Buffer.alloc(step * s.points.length);
  s.points.forEach((p, i) => {
    const o = i * step;
    buf.writeFloatLE(p.x, o), buf.writeFloatLE(p.y, o + 4), buf.writeFloatLE(p.z, o + 8), buf.writeFloatLE(p.intensity, o + 12);
    if (layout === "livox") buf.writeUInt8(0, o + 16), buf.writeUInt8(p.line, o + 17), buf.writeDoubleLE(p.t * 1e9, o + 18);
    if (layout === "ouster") buf.writeUInt32LE(Math.round((p.t - s.start) * 1e9), o + 16);
  });
  const fields = [field("x", 0, 7), field("y", 4, 7), field("z", 8, 7), field("intensity", 12, 7)];
  if (layout === "livox") fields.push(field("tag", 16, 2), field("line", 17, 2), field("timestamp", 18, 8));
  if (layout === "ouster") fields.push(field("t", 16, 6));
  const frame = layout === "ouster" ? "os_lidar" : "livox_frame";
  return {
    header: { stamp: stamp(layout === "none" ? s.end : s.start), frame_id: frame },
    height: 1, width: s.points.length, fields, is_bigendian: false, point_step: step,
    row_step: step * s.points.length, data: new Uint8Array(buf), is_dense: true,
  };
}
function custom(s) {
  const base = BigInt(Math.round(s.start * 1e9));
  return {
    header: { stamp: stamp(s.start), frame_id: "livox_frame" }, timebase: base, point_num: s.points.length,
    lidar_id: 0, rsvd: [0, 0, 0],
    points: s.points.map((p) => ({
      offset_time: Math.round((p.t - s.start) * 1e9), x: p.x, y: p.y, z: p.z, reflectivity: p.intensity, tag: 0, line: p.line,
    })),
  };
}
const xyz = (v) => ({ x: v[0], y: v[1], z: v[2] });
const odometry = (t) => ({
  header: { stamp: stamp(t), frame_id: "odom" }, child_frame_id: "livox_frame",
  pose: { pose: { position: xyz(SENSOR), orientation: { x: 0, y: 0, z: 0, w: 1 } }, covariance: new Float64Array(36) },
  twist: { twist: { linear: xyz([0, 0, 0]), angular: xyz([0, 0, 0]) }, covariance: new Float64Array(36) },
});
const transform = (t, parent, child, p) => ({
  header: { stamp: stamp(t), frame_id: parent }, child_frame_id: child,
  transform: { translation: xyz(p), rotation: { x: 0, y: 0, z: 0, w: 1 } },
});
function truth(s) {
  const b = boxAt(s.end);
  return {
    header: { stamp: stamp(s.end), frame_id: "odom" }, scan_start: s.start, scan_end: s.end,
    sensor: { position: xyz(SENSOR), orientation: { x: 0, y: 0, z: 0, w: 1 } },
    objects: [{
      id: 1, name: "box", kind: "box", center: xyz(b.c), reference: xyz(b.c), box_min: xyz(b.min), box_max: xyz(b.max),
      velocity: xyz([BOX.speed, 0, 0]), returns: s.onBox, proximity: -1,
    }],
  };
}

// Every message of a recording, in log-time order: [topic, type, log time (s), message].
function recording(cloudKind, poses) {
  const msgs = [];
  for (let k = 0; k < SCANS; ++k) {
    const s = scan(k);
    const cloud = cloudKind === "custom" ? ["livox_ros_driver2/CustomMsg", custom(s)] : ["sensor_msgs/PointCloud2", cloud2(s, cloudKind)];
    msgs.push(["/storm/truth", "storm_sil/Truth", s.end + 0.001, truth(s)]);
    msgs.push([cloudKind === "ouster" ? "/os_cloud_node/points" : "/livox/lidar", cloud[0], s.end + 0.002, cloud[1]]);
  }
  for (let t = T0 - 0.1; t <= T0 + 0.1 * SCANS + 0.1; t += 0.02) {
    if (poses === "odom") msgs.push(["/odom", "nav_msgs/Odometry", t, odometry(t)]);
    else msgs.push(["/tf", "tf2_msgs/TFMessage", t, { transforms: [transform(t, "odom", "base_link", [0, 0, 0.8])] }]);
  }
  if (poses === "tf")
    msgs.push(["/tf_static", "tf2_msgs/TFMessage", T0 - 0.1, { transforms: [transform(T0 - 0.1, "base_link", "os_lidar", [0, 0, 0.2])] }]);
  return msgs.sort((a, b) => a[2] - b[2]);
}

class FileWritable {
  constructor(file) { this.fd = fs.openSync(file, "w"); this.pos = 0n; }
  async write(buffer) { fs.writeSync(this.fd, buffer); this.pos += BigInt(buffer.byteLength); }
  position() { return this.pos; }
  close() { fs.closeSync(this.fd); }
}
const compressors = {
  zstd: (data) => ({ compression: "zstd", compressedData: zstd.compress(data, 3) }),
  lz4: (data) => ({ compression: "lz4", compressedData: new Uint8Array(lz4.compress(data)) }),
  none: undefined,
};

async function writeMcap(file, msgs, { compression = "zstd", indexed = true, chunked = true, extra = false } = {}) {
  const writable = new FileWritable(path.join(out, file));
  const w = new McapWriter({
    writable, chunkSize: 1 << 20, compressChunk: compressors[compression], useChunks: chunked,
    useMessageIndex: indexed, useChunkIndex: indexed, useStatistics: indexed, useSummaryOffsets: indexed,
    repeatSchemas: indexed, repeatChannels: indexed, useAttachmentIndex: indexed, useMetadataIndex: indexed,
  });
  await w.start({ profile: "ros2", library: "storm-sil tests/rosbag2/generate.mjs" });
  const channels = {};
  const channel = async (topic, type, encoding = "cdr") => {
    if (channels[topic] === undefined) {
      const schemaId = await w.registerSchema({ name: ros2Name(type), encoding: "ros2msg", data: new TextEncoder().encode(fullText(type)) });
      channels[topic] = await w.registerChannel({ topic, schemaId, messageEncoding: encoding, metadata: new Map() });
    }
    return channels[topic];
  };
  let seq = 0;
  for (const [topic, type, t, m] of msgs) {
    const ns = BigInt(Math.round(t * 1e9));
    await w.addMessage({ channelId: await channel(topic, type), sequence: seq++, logTime: ns, publishTime: ns, data: cdr(type, m) });
  }
  if (extra) {
    // A topic of a type storm does not know, one in JSON and one without a schema: listed, and
    // refused only when chosen.
    const ns = BigInt(T0 * 1e9);
    await w.addMessage({ channelId: await channel("/mystery", "foo_msgs/Bar"), sequence: seq++, logTime: ns, publishTime: ns,
                         data: cdr("foo_msgs/Bar", { x: 7, label: "what" }) });
    await w.addMessage({ channelId: await channel("/notes", "nav_msgs/Odometry", "json"), sequence: seq++, logTime: ns,
                         publishTime: ns, data: new TextEncoder().encode("{}") });
    // A channel with no schema at all (schema id 0): no type to decode it by.
    const raw = await w.registerChannel({ topic: "/raw", schemaId: 0, messageEncoding: "cdr", metadata: new Map() });
    await w.addMessage({ channelId: raw, sequence: seq++, logTime: ns, publishTime: ns, data: new Uint8Array([0, 1, 0, 0]) });
  }
  await w.end();
  writable.close();
}

// The rows of a rosbag2 SQLite bag, for make_db3.py (Python's sqlite3 writes the file): a JSON
// line of the topics, then per message u16 topic index, u64 timestamp ns, u32 length, CDR bytes.
function writeRows(file, msgs) {
  const topics = [];
  const parts = [];
  for (const [topic, type, t, m] of msgs) {
    let i = topics.findIndex((x) => x.name === topic);
    if (i < 0) i = topics.push({ name: topic, type: ros2Name(type), definition: fullText(type) }) - 1;
    const data = cdr(type, m);
    const head = Buffer.alloc(14);
    head.writeUInt16LE(i, 0), head.writeBigUInt64LE(BigInt(Math.round(t * 1e9)), 2), head.writeUInt32LE(data.byteLength, 10);
    parts.push(head, Buffer.from(data));
  }
  fs.writeFileSync(path.join(out, file), Buffer.concat([Buffer.from(JSON.stringify(topics) + "\n"), ...parts]));
}

await zstd.isLoaded;
await writeMcap("livox_zstd.mcap", recording("livox", "odom"), { compression: "zstd" });
await writeMcap("ouster_tf_lz4.mcap", recording("ouster", "tf"), { compression: "lz4" });
await writeMcap("notime_plain_unindexed.mcap", recording("none", "odom"), { compression: "none", indexed: false });
await writeMcap("custom_zstd.mcap", recording("custom", "odom"), { compression: "zstd", extra: true });
await writeMcap("livox_unchunked.mcap", recording("livox", "odom"), { chunked: false });
writeRows("sqlite_rows.bin", recording("livox", "odom"));
// A rosbag2 folder split in two files at 2 s, as `ros2 bag record --max-bag-duration` leaves it.
const all = recording("livox", "odom"), split = T0 + 2;
fs.mkdirSync(path.join(out, "split_bag"), { recursive: true });
await writeMcap("split_bag/split_bag_0.mcap", all.filter((m) => m[2] < split));
await writeMcap("split_bag/split_bag_1.mcap", all.filter((m) => m[2] >= split));
fs.writeFileSync(path.join(out, "split_bag/metadata.yaml"), [
  "rosbag2_bagfile_information:", "  version: 5", "  storage_identifier: mcap",
  "  relative_file_paths:", "    - split_bag_0.mcap", "    - split_bag_1.mcap", ""].join("\n"));
console.log(`wrote ${fs.readdirSync(out).length} files to ${out}`);
