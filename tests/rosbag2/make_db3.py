#!/usr/bin/env python3
"""A rosbag2 SQLite bag (Humble's layout: tables schema, topics, messages; metadata.yaml) from the
CDR rows generate.mjs wrote with @foxglove/rosmsg2-serialization; with --jazzy, Jazzy's layout
(also message_definitions, each type's ros2msg text). Usage: make_db3.py ROWS OUT_DIR [--jazzy]"""
import json
import os
import sqlite3
import struct
import sys

rows_file, out_dir = sys.argv[1], sys.argv[2]
jazzy = "--jazzy" in sys.argv[3:]
with open(rows_file, "rb") as f:
    topics = json.loads(f.readline())
    data = f.read()
os.makedirs(out_dir, exist_ok=True)
name = os.path.basename(os.path.normpath(out_dir))
db_file = os.path.join(out_dir, name + "_0.db3")
if os.path.exists(db_file):
    os.remove(db_file)
db = sqlite3.connect(db_file)
db.executescript("""
CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);
CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,
                    serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);
CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp INTEGER NOT NULL, data BLOB NOT NULL);
CREATE INDEX timestamp_idx ON messages (timestamp ASC);
INSERT INTO schema VALUES (3, 'humble');
""")
if jazzy:
    db.executescript("""
CREATE TABLE message_definitions(id INTEGER PRIMARY KEY, topic_type TEXT NOT NULL, encoding TEXT NOT NULL,
                                 encoded_message_definition TEXT NOT NULL, type_description_hash TEXT NOT NULL);
UPDATE schema SET ros_distro = 'jazzy', schema_version = 4;
""")
    for t in {t["type"]: t for t in topics}.values():
        db.execute("INSERT INTO message_definitions (topic_type, encoding, encoded_message_definition, type_description_hash) "
                   "VALUES (?, 'ros2msg', ?, '')", (t["type"], t["definition"]))
for i, t in enumerate(topics):
    db.execute("INSERT INTO topics VALUES (?, ?, ?, 'cdr', '')", (i + 1, t["name"], t["type"]))
at, count, first, last = 0, {}, None, None
while at < len(data):
    topic, stamp, n = struct.unpack_from("<HQI", data, at)
    at += 14
    db.execute("INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)", (topic + 1, stamp, data[at:at + n]))
    at += n
    count[topic] = count.get(topic, 0) + 1
    first = stamp if first is None else min(first, stamp)
    last = stamp if last is None else max(last, stamp)
db.commit()
db.close()
lines = ["rosbag2_bagfile_information:", "  version: 5", "  storage_identifier: sqlite3",
         f"  duration: {{nanoseconds: {last - first}}}", f"  starting_time: {{nanoseconds_since_epoch: {first}}}",
         f"  message_count: {sum(count.values())}", "  topics_with_message_count:"]
for i, t in enumerate(topics):
    lines += [f"    - topic_metadata: {{name: {t['name']}, type: {t['type']}, serialization_format: cdr}}",
              f"      message_count: {count.get(i, 0)}"]
lines += ["  compression_format: ''", "  compression_mode: ''", "  relative_file_paths:", f"    - {name}_0.db3"]
with open(os.path.join(out_dir, "metadata.yaml"), "w") as f:
    f.write("\n".join(lines) + "\n")
