// ROS 2 without ROS 2: definitions, CDR <-> ROS 1 bytes, MCAP framing. The recordings written by
// other people's code are tests/rosbag2/ (CTest rosbag2.replay).
#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <map>

#include "harness/errors.hpp"
#include "ros/cdr.hpp"
#include "ros/clouds.hpp"
#include "harness/source.hpp"
#include "ros/message_store.hpp"
#include "ros/pose_msgs.hpp"
#include "ros/recording_source.hpp"
#include "ros/rosbag2_files.hpp"
#include "ros/wire.hpp"
#include "replay_helpers.hpp"
#include "sim_helpers.hpp"

using namespace storm;
using namespace storm::rosio;

namespace {

// Big- or little-endian CDR written by hand, as the spec says: each scalar aligned to its size
// counted from the end of the 4-byte encapsulation header, strings with their NUL counted.
struct Cdr {
  std::vector<uint8_t> b;
  bool big;
  explicit Cdr(bool big_endian) : big(big_endian) { b = {0, static_cast<uint8_t>(big_endian ? 0 : 1), 0, 0}; }
  template <typename T>
  void put(T v) {
    while ((b.size() - 4) % sizeof(T)) b.push_back(0);
    uint8_t raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));
    if (big) std::reverse(raw, raw + sizeof(T));
    b.insert(b.end(), raw, raw + sizeof(T));
  }
  void str(const std::string& s) {
    put<uint32_t>(static_cast<uint32_t>(s.size() + 1));
    b.insert(b.end(), s.begin(), s.end());
    b.push_back(0);
  }
};

Cdr tf_message(bool big) {
  Cdr c(big);
  c.put<uint32_t>(1);  // one transform
  c.put<int32_t>(1700000000);
  c.put<uint32_t>(250000000);
  c.str("odom");
  c.str("base_link");
  for (double v : {1.5, -2.0, 0.25}) c.put(v);  // translation: aligned to 8 after "base_link\0"
  for (double v : {0.0, 0.0, 0.6, 0.8}) c.put(v);
  return c;
}

}  // namespace

TEST_CASE("rosbag2: ROS 2 definitions have the ROS 1 equivalents genmsg sums", "[rosbag2]") {
  // The MD5 sums ROS 1 publishes for these types: the ROS 1 equivalent is field for field exact.
  CHECK(ros1_equivalent(ros2_builtin("sensor_msgs/msg/PointCloud2")).md5() == "1158d486dd51d683ce2f1be655c3c181");
  CHECK(ros1_equivalent(ros2_builtin("nav_msgs/msg/Odometry")).md5() == "cd5e73d190d741a2f92e81eda573aca7");
  CHECK(ros1_equivalent(ros2_builtin("tf2_msgs/msg/TFMessage")).md5() == "94810edda583a504dfda3829e70d7eec");
  CHECK(ros1_equivalent(ros2_builtin("storm_sil/msg/Truth")).md5() == MsgDefinitions::shipped("storm_sil/Truth").md5());
  CHECK_THROWS_WITH(ros2_builtin("foo_msgs/msg/Bar"), Catch::Contains("foo_msgs/msg/Bar: no definition of ours"));
}

TEST_CASE("rosbag2: ROS 2 forms in a definition's text", "[rosbag2]") {
  const std::string text =
      "int32 A=3  # a constant\nstring<=8 name \"x\"\nint32[<=4] values [1, 2]\nfloat64 w 1.0\n"
      "foo_msgs/msg/Inner inner\n"
      "================================================================================\n"
      "MSG: foo_msgs/msg/Inner\nuint8[3] rgb\n";
  const auto d = parse_ros2_definition("foo_msgs/msg/Outer", text);
  const auto& f = d.root().fields;
  REQUIRE(f.size() == 4);
  CHECK(d.root().type == "foo_msgs/Outer");
  CHECK(d.root().constants == std::vector<std::string>{"int32 A=3"});
  CHECK((f[0].type == "string" && f[0].name == "name" && f[0].array == MsgField::kNotArray));
  CHECK((f[1].type == "int32" && f[1].array == MsgField::kVariable));
  CHECK((f[2].type == "float64" && f[2].name == "w"));
  CHECK(f[3].type == "foo_msgs/Inner");
  CHECK(d.spec("foo_msgs/Inner").fields[0].array == 3);
  CHECK_THROWS_WITH(parse_ros2_definition("a/B", "wstring s\n"), Catch::Contains("wstring"));
}

TEST_CASE("rosbag2: CDR of either byte order reads as ROS 1, aligned as the spec says", "[rosbag2]") {
  const CdrTranscoder tf(ros2_builtin("tf2_msgs/msg/TFMessage"));
  for (const bool big : {false, true}) {
    const Cdr c = tf_message(big);
    const auto ros1 = tf.to_ros1(c.b.data(), c.b.size());
    const auto x = decode_tf(ros1.data(), ros1.size());
    REQUIRE(x.size() == 1);
    CHECK(x[0].stamp == Approx(1700000000.25).epsilon(1e-15));
    CHECK(x[0].parent == "odom");
    CHECK(x[0].child == "base_link");
    CHECK(x[0].translation == detector::Vec3(1.5, -2.0, 0.25));
    CHECK(x[0].rotation.z() == 0.6);
    CHECK(x[0].rotation.w() == 0.8);
    if (!big) CHECK(tf.from_ros1(ros1.data(), ros1.size()) == c.b);  // and back, byte for byte
  }
  Cdr cut = tf_message(false);
  cut.b.resize(cut.b.size() - 4);
  CHECK_THROWS_WITH(tf.to_ros1(cut.b.data(), cut.b.size()), Catch::Contains("cut short"));
  Cdr xcdr2 = tf_message(false);
  xcdr2.b[1] = 0x07;
  CHECK_THROWS_WITH(tf.to_ros1(xcdr2.b.data(), xcdr2.b.size()), Catch::Contains("not plain CDR"));
  Cdr huge(false);
  huge.put<uint32_t>(0x40000000);  // a billion transforms in 8 bytes
  CHECK_THROWS_WITH(tf.to_ros1(huge.b.data(), huge.b.size()), Catch::Contains("runs past the message's end"));
}

TEST_CASE("rosbag2: clouds and odometry through CDR and back are the same ROS 1 bytes", "[rosbag2]") {
  std::vector<LivoxPoint> pts;
  for (uint32_t k = 0; k < 50; ++k) pts.push_back({1.0f + 0.01f * static_cast<float>(k), -2.0f, 0.5f, 100.0f, 0, 3, 1000u * k});
  const auto pc2 = encode_livox_pointcloud2(1700000000.5, 7, "livox_frame", pts);
  const CdrTranscoder cloud(ros2_builtin("sensor_msgs/msg/PointCloud2"));
  const auto cdr = cloud.from_ros1(pc2.data(), pc2.size());
  // ROS 2 has no seq: the ROS 1 bytes come back with seq 0, otherwise the same.
  auto expect = pc2;
  std::memset(expect.data(), 0, 4);
  CHECK(cloud.to_ros1(cdr.data(), cdr.size()) == expect);
  const Cloud c = decode_pointcloud2(expect.data(), expect.size());
  CHECK(c.points.size() == 50);
  CHECK(c.time_field == "timestamp");

  const CdrTranscoder custom(ros2_builtin("livox_ros_driver2/msg/CustomMsg"));
  auto cm = encode_livox_custom(1700000000.5, 0, "livox_frame", pts);
  const auto cm_cdr = custom.from_ros1(cm.data(), cm.size());
  // A CustomPoint is 19 bytes in ROS 1 and 20 in CDR (its next uint32 aligned to 4).
  CHECK(cm_cdr.size() > cm.size() + 50 - 1);
  CHECK(custom.to_ros1(cm_cdr.data(), cm_cdr.size()) == cm);

  OdometryMessage o;
  o.stamp = 1700000001.125, o.frame_id = "odom", o.child_frame_id = "livox_frame";
  o.position = {1, 2, 3}, o.v_body = {0.5, 0, 0};
  const auto ob = encode_odometry(o, 0);
  const CdrTranscoder odom(ros2_builtin("nav_msgs/msg/Odometry"));
  const auto ocdr = odom.from_ros1(ob.data(), ob.size());
  const auto back = odom.to_ros1(ocdr.data(), ocdr.size());
  const auto d = decode_odometry(back.data(), back.size());
  CHECK(d.stamp == o.stamp);
  CHECK(d.position == o.position);
  CHECK(d.v_body == o.v_body);
  CHECK(d.child_frame_id == "livox_frame");
}

TEST_CASE("rosbag2: MCAP framing errors name the file", "[rosbag2]") {
  using harness::InputError;
  CHECK_THROWS_WITH(open_mcap_bytes("x.mcap", {}), Catch::Contains("x.mcap: not an MCAP file"));
  const std::vector<uint8_t> magic = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
  // The magic alone: an empty recording, cut short before its header.
  const auto empty = open_mcap_bytes("y.mcap", magic);
  CHECK(empty->channels().empty());
  CHECK_THAT(empty->warning(), Catch::Contains("y.mcap: cut short at byte 8 of 8"));
  // A chunk that claims more bytes than it holds.
  auto bad = magic;
  bad.push_back(0x06);
  const uint64_t len = 8 * 3 + 4 + 4 + 8 + 10;  // times, size, CRC, "", the records' length, 10 bytes
  for (int k = 0; k < 8; ++k) bad.push_back(static_cast<uint8_t>(len >> (8 * k)));
  for (int k = 0; k < 32; ++k) bad.push_back(0);
  for (int k = 0; k < 8; ++k) bad.push_back(static_cast<uint8_t>(uint64_t{1000} >> (8 * k)));  // 1000 bytes of records
  for (int k = 0; k < 10; ++k) bad.push_back(0);
  CHECK_THROWS_WITH(open_mcap_bytes("z.mcap", bad), Catch::Contains("z.mcap: the Chunk record at byte 8"));
}

namespace {

const std::string kSrc = STORM_SOURCE_DIR;

std::filesystem::path simulated_mcap(const std::string& scenario, double seconds, const std::string& name,
                                    const std::string& extra = "") {
  return test::simulated_recording(scenario, seconds, name, "mcap", ".mcap", extra);
}

std::map<std::string, uint64_t> topic_counts(const std::filesystem::path& file) {
  std::map<std::string, uint64_t> out;
  const auto f = open_mcap(file);
  for (const auto& c : f->channels()) out[c.topic + " " + c.type] = c.count;
  return out;
}

}  // namespace

TEST_CASE("rosbag2: a simulated MCAP replays into the frames the live run fed the detectors", "[rosbag2][replay]") {
  for (const char* scenario : {"ci/human_04_short", "platform/slow_est"}) {
    for (const char* extra : {"", "--livox-custom"}) {
      INFO(scenario << " " << extra);
      const auto file = simulated_mcap(scenario, 3, std::string("mcap-frames-") + (*extra ? "custom" : "pc2"), extra);
      harness::SourceInfo live_info, info;
      auto live = harness::simulated_source(kSrc + "/scenarios/" + scenario + ".yaml", std::nullopt, 3, live_info);
      std::string summary;
      auto replay = recording_source(open_rosbag2({file}), "x", {}, info, summary);
      test::check_replayed_frames(*live, *replay, *extra != 0);
    }
  }
}

TEST_CASE("rosbag2: storm replay of a simulated MCAP prints the table storm run prints", "[rosbag2][replay]") {
  const auto file = simulated_mcap("ci/human_04_short", 6, "mcap-table");
  const std::string scenario = kSrc + "/scenarios/ci/human_04_short.yaml --seconds 6";
  // lvdot-nc is left out: one of its detections moves with the poses' ns rounding (a ROS 1 bag too).
  const std::string detectors = " --detector storm,storm-ng,dynablox --quiet";
  const auto [rc1, run] = test::shell("run " + scenario + detectors);
  const auto [rc2, replay] = test::shell("replay " + file.string() + detectors + " --frames world,livox_frame");
  REQUIRE(rc1 == 0);
  REQUIRE(rc2 == 0);
  const auto table = [](const std::string& s) { return s.substr(s.find('\n')); };  // after the timing line
  CHECK(table(replay) == table(run));
  CHECK_THAT(table(run), Catch::Contains("storm-ng   |"));
}

TEST_CASE("rosbag2: MCAP out holds what a ROS 2 rig records, and a run's detections", "[rosbag2][writer]") {
  const auto file = simulated_mcap("ci/human_04_short", 1, "mcap-topics", "--camera");
  const auto c = topic_counts(file);
  CHECK(c.at("/livox/lidar sensor_msgs/msg/PointCloud2") == 10);
  CHECK(c.at("/storm/truth storm_sil/msg/Truth") == 10);
  CHECK(c.at("/storm/truth_markers visualization_msgs/msg/MarkerArray") == 10);
  CHECK(c.at("/tf_static tf2_msgs/msg/TFMessage") == 1);
  CHECK(c.at("/odom nav_msgs/msg/Odometry") >= 20);
  CHECK(c.at("/camera/depth/image_rect_raw sensor_msgs/msg/Image") == 30);
  CHECK(c.at("/camera/depth/camera_info sensor_msgs/msg/CameraInfo") == 30);
  CHECK(c.at("/camera/color/image_raw sensor_msgs/msg/Image") == 30);
  const auto dir = test::temp_dir("mcap-run-out");
  const auto [rc, out] = test::shell("run " + kSrc + "/scenarios/ci/human_04_short.yaml --seconds 2 --burn-in 1 --detector storm-ng,lvdot-nc --quiet --out " + dir.string());
  INFO(out);
  REQUIRE(rc == 0);
  const auto d = topic_counts(dir / "detections.mcap");
  CHECK(d.at("/storm/storm_ng/detections storm_sil/msg/Detections") == 20);
  CHECK(d.at("/storm/lvdot_nc/markers visualization_msgs/msg/MarkerArray") == 20);
  // Our reader checks every chunk's CRC32 and the index it wrote.
  auto f = open_mcap(dir / "detections.mcap");
  CHECK(f->warning().empty());
  std::vector<int> all(f->channels().size());
  for (size_t k = 0; k < all.size(); ++k) all[k] = static_cast<int>(k);
  auto cur = f->read(all);
  RawMessage m;
  uint64_t n = 0, last = 0;
  while (cur->next(m)) {
    CHECK(m.log_time >= last);
    last = m.log_time;
    ++n;
  }
  CHECK(n == 80);
}

TEST_CASE("rosbag2: a float tag out of a byte's range is clamped, a coordinate past float's range is no return",
          "[rosbag2]") {
  // fuzz_rosbag2 found it (tests/fuzz/regressions/rosbag2/pointcloud2_float_tag_overflow): a
  // float32 `tag` of 3.9e9 was cast to uint8, undefined behaviour; so was a float64 coordinate
  // of 1e300 cast to float.
  WireWriter w;
  write_header(w, 0, 100.0, "lidar");
  w.put(uint32_t{1}), w.put(uint32_t{3});
  w.put(uint32_t{4});
  const std::pair<const char*, uint8_t> fields[] = {{"x", 8}, {"y", 8}, {"z", 8}, {"tag", 7}};
  for (uint32_t k = 0; k < 4; ++k) {
    w.string(fields[k].first);
    w.put(uint32_t{8 * k}), w.put(fields[k].second), w.put(uint32_t{1});
  }
  w.put(uint8_t{0}), w.put(uint32_t{32}), w.put(uint32_t{96});
  w.put(uint32_t{96});
  for (const auto& [x, tag] : {std::pair{1.0, 3.9e9f}, std::pair{1e300, 1.0f}, std::pair{2.0, -5.0f}}) {
    w.put(x), w.put(0.5), w.put(1.0);
    w.put(tag), w.put(0.0f);
  }
  w.put(uint8_t{1});
  const auto b = w.take();
  const Cloud c = decode_pointcloud2(b.data(), b.size());
  REQUIRE(c.points.size() == 2);
  CHECK(c.nan_points == 1);
  CHECK(c.points[0].tag == 255);
  CHECK(c.points[1].tag == 0);
}
