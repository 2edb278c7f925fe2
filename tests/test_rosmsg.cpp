// ROS 1 messages without ROS (ros/wire, msg_def, clouds, storm_msgs, scan_frames): MD5 sums as ROS
// computes them, each per-point time convention, Livox CustomMsg through its definition, poses
// over time, and damaged messages as clear errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "ros/clouds.hpp"
#include "ros/msg_def.hpp"
#include "ros/scan_frames.hpp"
#include "ros/storm_msgs.hpp"
#include "ros/wire.hpp"

using namespace storm;
using namespace storm::rosio;

namespace {

struct Field {
  std::string name;
  uint8_t type;  // sensor_msgs/PointField datatype
  uint32_t offset;
};

// A PointCloud2's bytes: one row of `points`, each `step` bytes written by `fill`.
template <typename Fill>
std::vector<uint8_t> cloud_bytes(double stamp, const std::vector<Field>& fields, uint32_t step, uint32_t points,
                                 Fill fill, uint8_t big_endian = 0) {
  WireWriter w;
  w.put<uint32_t>(7);
  w.time(stamp);
  w.string("lidar");
  w.put<uint32_t>(1);
  w.put(points);
  w.put(static_cast<uint32_t>(fields.size()));
  for (const auto& f : fields) {
    w.string(f.name);
    w.put(f.offset);
    w.put(f.type);
    w.put<uint32_t>(1);
  }
  w.put(big_endian);
  w.put(step);
  w.put(step * points);
  w.put(step * points);
  std::vector<uint8_t> data(static_cast<size_t>(step) * points);
  for (uint32_t i = 0; i < points; ++i) fill(data.data() + static_cast<size_t>(i) * step, i);
  w.bytes(data.data(), data.size());
  w.put<uint8_t>(1);
  return w.take();
}

template <typename T>
void store(uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof(T));
}

const std::vector<Field> kXyz = {{"x", 7, 0}, {"y", 7, 4}, {"z", 7, 8}};

std::vector<Field> with(std::vector<Field> f, Field extra) {
  f.push_back(std::move(extra));
  return f;
}

}  // namespace

TEST_CASE("rosmsg: MD5 sums as ROS computes them (genmsg's rule)", "[ros][msg]") {
  // The sums ROS's own generated headers carry for these standard types.
  CHECK(MsgDefinitions::shipped("std_msgs/Header").md5() == "2176decaecbce78abc3b96ef049fabed");
  CHECK(MsgDefinitions::shipped("geometry_msgs/Point").md5() == "4a842b65f413084dc2b10fb484ea7f17");
  CHECK(MsgDefinitions::shipped("geometry_msgs/Pose").md5() == "e45d45a5a1ce597b249e23fb30fc871f");
  CHECK(MsgDefinitions::shipped("geometry_msgs/Vector3").md5() == "4a842b65f413084dc2b10fb484ea7f17");
  // livox_ros_driver2's (and livox_ros_driver's) CustomMsg, as rosbag info shows it in real bags.
  CHECK(MsgDefinitions::shipped(kLivoxCustomType).md5() == "e4d6829bdfe657cb6c21a746c86b21a6");
  CHECK(MsgDefinitions::shipped("livox_ros_driver2/CustomPoint").md5() == "109a3cc548bb1f96626be89a5008bd6d");
  // Comments, blank lines and spacing do not change a sum; a field's type or name does.
  const auto a = MsgDefinitions::parse("p/A", "# c\nuint32 x   # the x\n\nfloat64[] ys\nstring S=a # b\n");
  const auto b = MsgDefinitions::parse("p/A", "string S=a # b\nuint32 x\nfloat64[] ys\n");
  CHECK(a.md5() == b.md5());
  CHECK(a.md5() != MsgDefinitions::parse("p/A", "uint32 x\nfloat32[] ys\n").md5());
  // A parsed full definition gives back the same sum as the shipped one.
  const auto& truth = MsgDefinitions::shipped(kTruthType);
  CHECK(MsgDefinitions::parse(kTruthType, truth.full_text()).md5() == truth.md5());
  CHECK_THROWS_AS(MsgDefinitions::parse("p/A", "Missing thing\n"), WireError);
  CHECK_THROWS_AS(MsgDefinitions::parse("p/A", "uint32\n"), WireError);
  // A type that contains itself (found by fuzz_ros_messages: the walks recursed without end).
  const std::string sep = "\n" + std::string(80, '=') + "\nMSG: ";
  CHECK_THROWS_WITH(MsgDefinitions::parse("p/A", "A child\n"), Catch::Contains("contains itself"));
  CHECK_THROWS_WITH(MsgDefinitions::parse("p/A", "B b\n" + sep + "p/B\nA[] a\n"), Catch::Contains("contains itself"));
}

TEST_CASE("rosmsg: each per-point time convention gives the same absolute times", "[ros][clouds]") {
  const double start = 1700000000.25;  // a robot's clock
  const uint32_t n = 100;
  const auto offset = [](uint32_t i) { return i * 1e-3; };  // s since the scan's start
  SECTION("livox_ros_driver2: timestamp float64, absolute ns") {
    const auto bytes = cloud_bytes(start, with(kXyz, {"timestamp", 8, 12}), 20, n, [&](uint8_t* p, uint32_t i) {
      store(p, 1.f), store(p + 4, 2.f), store(p + 8, 0.5f), store(p + 12, (start + offset(i)) * 1e9);
    });
    const Cloud c = decode_pointcloud2(bytes.data(), bytes.size());
    CHECK(c.time_kind == TimeKind::absolute_ns);
    for (uint32_t i = 0; i < n; ++i) CHECK(c.points[i].time == Approx(start + offset(i)).margin(1e-6));
    double t0 = 0, stamp = 0;
    frame_times(c, t0, stamp);
    CHECK(t0 == Approx(start).margin(1e-6));
    CHECK(stamp == Approx(start + offset(n - 1)).margin(1e-6));
  }
  SECTION("offset_time uint32 ns and Ouster's t uint32 ns, since the header stamp") {
    for (const char* name : {"offset_time", "t"}) {
      const auto bytes = cloud_bytes(start, with(kXyz, {name, 6, 12}), 16, n, [&](uint8_t* p, uint32_t i) {
        store(p, 1.f), store(p + 4, 2.f), store(p + 8, 0.5f), store(p + 12, static_cast<uint32_t>(i * 1000000));
      });
      const Cloud c = decode_pointcloud2(bytes.data(), bytes.size());
      CHECK(c.time_kind == TimeKind::relative_ns);
      CHECK(c.time_field == name);
      CHECK(c.points[n - 1].time == Approx(start + offset(n - 1)).margin(1e-6));
    }
  }
  SECTION("Velodyne: time float32 s, relative to a header stamped at the scan's end") {
    const double end = start + offset(n - 1);
    const auto bytes = cloud_bytes(end, with(kXyz, {"time", 7, 12}), 16, n, [&](uint8_t* p, uint32_t i) {
      store(p, 1.f), store(p + 4, 2.f), store(p + 8, 0.5f), store(p + 12, static_cast<float>(offset(i) - offset(n - 1)));
    });
    const Cloud c = decode_pointcloud2(bytes.data(), bytes.size());
    CHECK(c.time_kind == TimeKind::relative_s);
    double t0 = 0, stamp = 0;
    frame_times(c, t0, stamp);
    CHECK(t0 == Approx(start).margin(1e-6));  // older than the header: the first point starts the scan
    CHECK(stamp == Approx(end).margin(1e-6));
    const auto f = make_frame(c, nullptr);
    CHECK(f.points.back().t == Approx(offset(n - 1)).margin(1e-6));
  }
  SECTION("no time field: one instant at the header stamp") {
    const auto bytes = cloud_bytes(start, kXyz, 12, n, [&](uint8_t* p, uint32_t) {
      store(p, 1.f), store(p + 4, 2.f), store(p + 8, 0.5f);
    });
    const Cloud c = decode_pointcloud2(bytes.data(), bytes.size());
    CHECK(c.time_kind == TimeKind::none);
    CHECK(describe_time(c).find("one instant") != std::string::npos);
    const auto f = make_frame(c, nullptr);
    CHECK(f.stamp == f.t_start);
  }
}

TEST_CASE("rosmsg: the livox layouts written decode to the same points", "[ros][clouds]") {
  std::vector<LivoxPoint> pts;
  for (uint32_t i = 0; i < 50; ++i) {
    const float f = static_cast<float>(i);
    pts.push_back({0.1f * f, -0.2f * f, 1.5f, 10.f + f, 0, static_cast<uint8_t>(i % 4), i * 5000});
  }
  const auto pc2 = encode_livox_pointcloud2(12.5, 3, "livox_frame", pts);
  const auto custom = encode_livox_custom(12.5, 3, "livox_frame", pts);
  const Cloud a = decode_pointcloud2(pc2.data(), pc2.size());
  const Cloud b = decode_livox_custom(MsgDefinitions::shipped(kLivoxCustomType), custom.data(), custom.size());
  for (const Cloud* c : {&a, &b}) {
    REQUIRE(c->points.size() == pts.size());
    CHECK(c->header_stamp == Approx(12.5));
    CHECK(c->frame_id == "livox_frame");
    for (size_t i = 0; i < pts.size(); ++i) {
      CHECK(c->points[i].x == pts[i].x);
      CHECK(c->points[i].line == pts[i].line);
      CHECK(c->points[i].time == Approx(12.5 + pts[i].offset_ns * 1e-9).margin(1e-9));
      CHECK(c->points[i].intensity == Approx(pts[i].reflectivity).margin(0.5));
    }
  }
  // A CustomMsg of another field order and an extra field decodes through its own definition.
  const auto defs = MsgDefinitions::parse(
      kLivoxCustomType,
      "Header header\nuint64 timebase\nuint32 point_num\nuint8 lidar_id\nuint8[3] rsvd\nCustomPoint[] points\n" +
          std::string(80, '=') + "\nMSG: livox_ros_driver2/CustomPoint\nfloat32 x\nfloat32 y\nfloat32 z\nuint8 line\n"
          "float32 noise\nuint32 offset_time\n" + std::string(80, '=') + "\nMSG: std_msgs/Header\nuint32 seq\ntime stamp\n"
          "string frame_id\n");
  WireWriter w;
  w.put<uint32_t>(0), w.time(1.0), w.string("l");
  w.put<uint64_t>(2000000000ULL), w.put<uint32_t>(1), w.put<uint8_t>(0);
  for (int i = 0; i < 3; ++i) w.put<uint8_t>(0);
  w.put<uint32_t>(1), w.put(1.f), w.put(2.f), w.put(3.f), w.put<uint8_t>(2), w.put(9.f), w.put<uint32_t>(500);
  const auto bytes = w.take();
  const Cloud c = decode_livox_custom(defs, bytes.data(), bytes.size());
  REQUIRE(c.points.size() == 1);
  CHECK(c.points[0].z == 3.f);
  CHECK(c.points[0].line == 2);
  CHECK(c.points[0].time == Approx(2.0 + 500e-9).margin(1e-12));  // timebase, not the header stamp
}

TEST_CASE("rosmsg: damaged clouds are errors that say what is wrong", "[ros][clouds][errors]") {
  const auto good = cloud_bytes(1.0, with(kXyz, {"t", 6, 12}), 16, 10, [](uint8_t* p, uint32_t i) {
    store(p, 1.f), store(p + 4, 2.f), store(p + 8, 0.5f), store(p + 12, i);
  });
  const auto message = [](const std::vector<uint8_t>& b) {
    try {
      decode_pointcloud2(b.data(), b.size());
    } catch (const WireError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(message(std::vector<uint8_t>(good.begin(), good.begin() + 3)), Catch::Contains("cut short"));
  for (size_t cut : {size_t(40), good.size() - 20})  // inside the fields, inside the data
    CHECK_THAT(message(std::vector<uint8_t>(good.begin(), good.begin() + cut)), Catch::Contains(" are left"));
  const auto no_z = cloud_bytes(1.0, {{"x", 7, 0}, {"y", 7, 4}}, 12, 1, [](uint8_t*, uint32_t) {});
  CHECK_THAT(message(no_z), Catch::Contains("no field 'z'"));
  const auto past = cloud_bytes(1.0, with(kXyz, {"t", 6, 14}), 16, 1, [](uint8_t*, uint32_t) {});
  CHECK_THAT(message(past), Catch::Contains("does not fit a point of 16 bytes"));
  const auto big = cloud_bytes(1.0, kXyz, 12, 1, [](uint8_t*, uint32_t) {}, 1);
  CHECK_THAT(message(big), Catch::Contains("big-endian"));
  const auto nan_time = cloud_bytes(1.0, with(kXyz, {"time", 7, 12}), 16, 2, [](uint8_t* p, uint32_t) {
    store(p, 1.f), store(p + 4, 2.f), store(p + 8, 0.5f), store(p + 12, std::numeric_limits<float>::quiet_NaN());
  });
  CHECK_THAT(message(nan_time), Catch::Contains("time field 'time' is nan"));
  // A huge array length is an error, not an allocation.
  auto huge = good;
  std::memcpy(huge.data() + 4 + 8 + 4 + 5 + 8, "\xff\xff\xff\x7f", 4);  // the fields' count
  CHECK_THAT(message(huge), Catch::Contains("needs at least"));
  // NaN coordinates and (0, 0, 0), a driver's empty slot (no return), are left out and counted.
  const auto holes = cloud_bytes(1.0, kXyz, 12, 6, [](uint8_t* p, uint32_t i) {
    const float zero = i >= 4 ? 0.f : 1.f;
    store(p, i % 2 && i < 4 ? std::numeric_limits<float>::quiet_NaN() : zero), store(p + 4, 2.f * zero),
        store(p + 8, 0.5f * zero);
  });
  const Cloud c = decode_pointcloud2(holes.data(), holes.size());
  CHECK(c.points.size() == 2);
  CHECK(c.nan_points == 4);
}

TEST_CASE("rosmsg: truth and detections round-trip", "[ros][msg]") {
  TruthMessage t;
  t.stamp = 3.25;
  t.sensor.translation() = Eigen::Vector3d(1, 2, 3);
  harness::TruthObject o;
  o.id = 7;
  o.kind = "human";
  o.center = {1, 1, 1}, o.reference = {1, 1, 1.8}, o.box_min = {0.8, 0.8, 0}, o.box_max = {1.2, 1.2, 1.8};
  o.velocity = {1.5, 0, 0}, o.returns = 120, o.proximity = std::numeric_limits<double>::infinity();
  t.objects = {o};
  t.names = {"walker"};
  const auto tb = encode_truth(t, 1);
  const auto t2 = decode_truth(tb.data(), tb.size());
  CHECK(t2.stamp == Approx(3.25));
  CHECK(t2.names == t.names);
  CHECK(t2.objects.at(0).reference == o.reference);
  CHECK(std::isinf(t2.objects.at(0).proximity));
  CHECK(t2.sensor.translation() == t.sensor.translation());
  auto cut = tb;
  cut.pop_back();
  CHECK_THROWS_AS(decode_truth(cut.data(), cut.size()), WireError);
  DetectionsMessage d;
  d.stamp = 3.25, d.detector = "storm-ng";
  detector::Track tr;
  tr.id = 4, tr.position = {1, 2, 3}, tr.velocity = {0.5, 0, 0};
  d.tracks = {tr};
  const auto db = encode_detections(d, 0);
  const auto d2 = decode_detections(db.data(), db.size());
  CHECK(d2.detector == "storm-ng");
  CHECK(d2.tracks.at(0).position == tr.position);
}

TEST_CASE("rosmsg: poses over time, from odometry or a /tf chain", "[ros][poses]") {
  PoseSeries s;
  detector::Pose a = detector::Pose::Identity(), b = detector::Pose::Identity();
  b.translation() = Eigen::Vector3d(1, 0, 0);
  b.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  REQUIRE(s.add(10.0, a));
  REQUIRE(s.add(11.0, b));
  CHECK_FALSE(s.add(10.5, a));  // stamps going back
  const auto mid = s.at(10.5);
  CHECK(mid.translation().x() == Approx(0.5));
  CHECK(Eigen::AngleAxisd(mid.linear()).angle() == Approx(M_PI / 4));
  CHECK(s.covers(10.0, 11.0));
  CHECK_FALSE(s.covers(9.9, 10.5));
  // world -> base_link (static, 1 m up) -> sensor (moving along x at 2 m/s): composed, velocity derived.
  TfTree tree;
  detector::Pose up = detector::Pose::Identity();
  up.translation() = Eigen::Vector3d(0, 0, 1);
  tree.add("world", "base_link", 0, up, true);
  for (int i = 0; i <= 10; ++i) {
    detector::Pose m = detector::Pose::Identity();
    m.translation() = Eigen::Vector3d(0.2 * i, 0, 0);
    REQUIRE(tree.add("base_link", "sensor", 0.1 * i, m, false));
  }
  const PoseSeries chain = tree.chain("world", "sensor");
  CHECK(chain.at(0.55).translation().isApprox(Eigen::Vector3d(1.1, 0, 1)));
  CHECK(chain.v_body_at(0.5).isApprox(Eigen::Vector3d(2, 0, 0)));
  CHECK_THROWS_WITH(tree.chain("map", "sensor"), Catch::Contains("base_link -> sensor"));
}
