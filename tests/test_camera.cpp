// The RGB-D camera (sim/camera.hpp) against analytic boxes and planes, its depth noise against
// its stated model, the person detector model's rates over many frames, and lvdot handing a
// person who walks out of the camera's view to its LiDAR branch without losing the track.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>

#include "detector/detector.hpp"
#include "harness/detector_config.hpp"
#include "harness/source.hpp"
#include "scenarios/builder.hpp"
#include "scenarios/loader.hpp"
#include "sim/camera.hpp"
#include "sim/person_detector.hpp"
#include "sim_helpers.hpp"

using namespace storm;
using sim::Vec3;

namespace {

// The optical frame at `at` looking along world +x (x right = world -y, y down = world -z).
sim::Pose looking_along_x(const Vec3& at) {
  sim::Pose T = sim::Pose::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.translation() = at;
  return T;
}

sim::CameraConfig exact_camera() {
  sim::CameraConfig c;
  c.noise = false;
  return c;
}

}  // namespace

TEST_CASE("camera: pixels and depths of a box and a wall are the pinhole model's", "[camera]") {
  auto scene = test::make_room_scene(Vec3(10, 10, 3), Vec3(0, 0, 0.5));
  const Vec3 size(0.4, 1.0, 0.8), centre(3.0, 0.5, 1.2);
  sim::Body box{"box", "box", {}, 0.3f, {}};
  box.parts.push_back({"box", sim::make_box(size),
                       std::make_shared<sim::ConstantVelocityTrajectory>(sim::make_pose(centre), Vec3::Zero(), 0.0, 2.0)});
  const uint32_t id = scene.world.add_body(box);
  scene.world.set_interval(0.0, 0.1);
  sim::Camera cam(exact_camera(), 1);
  const Vec3 eye(0, 0, 1.5);
  const sim::CameraFrame f = cam.render(scene.world, 0, looking_along_x(eye), 0.5f);
  const sim::CameraIntrinsics& k = f.intrinsics;
  const double face = centre.x() - size.x() / 2;  // the near face, x = 2.8
  int on_box = 0, box_wrong = 0, boundary = 0, wall = 0, depth_wrong = 0;
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      const Vec3 d = k.ray(u + 0.5, v + 0.5);  // optical, z = 1: depth z hits the plane x = eye.x + z
      const double z = face - eye.x();
      const double y = -d.x() * z, h = eye.z() - d.y() * z;  // world y and z on the face's plane
      const double ylo = centre.y() - size.y() / 2, yhi = centre.y() + size.y() / 2;
      const double zlo = centre.z() - size.z() / 2, zhi = centre.z() + size.z() / 2;
      const bool expect = y > ylo && y < yhi && h > zlo && h < zhi;
      const double margin = std::min({std::abs(y - ylo), std::abs(y - yhi), std::abs(h - zlo), std::abs(h - zhi)});
      const bool hit = f.instance[f.at(u, v)] == id;
      if (margin < 1e-4) {
        ++boundary;
        continue;
      }
      on_box += expect;
      box_wrong += expect != hit;
      if (expect && std::abs(f.depth[f.at(u, v)] - z) > 1e-4) ++depth_wrong;
      // The far wall x = 5 where the ray meets it inside the room: depth 5 for every such pixel.
      const double zw = 5.0 - eye.x(), yw = -d.x() * zw, hw = eye.z() - d.y() * zw;
      if (!expect && std::abs(yw) < 4.99 && hw > 0.01 && hw < 2.99 && !(std::abs(yw - 0.5) < 0.8 && hw > 0.5 && hw < 1.9)) {
        ++wall;
        if (std::abs(f.depth[f.at(u, v)] - zw) > 1e-4) ++depth_wrong;
      }
    }
  INFO("box pixels " << on_box << ", wall pixels " << wall << ", on a boundary " << boundary);
  CHECK(on_box > 10000);
  CHECK(wall > 100000);
  CHECK(box_wrong == 0);
  CHECK(depth_wrong == 0);
  // The box of its visible pixels is the face's corners projected (to the pixel).
  const auto seen = sim::actors_in_view(scene.world, f, 0.5f, 0.05);
  REQUIRE(seen.size() == 1);
  const sim::Pose T_cw = looking_along_x(eye).inverse();
  double u0 = 0, v0 = 0, u1 = 0, v1 = 0;
  REQUIRE(k.project(T_cw * Vec3(face, centre.y() + size.y() / 2, centre.z() + size.z() / 2), u0, v0));
  REQUIRE(k.project(T_cw * Vec3(face, centre.y() - size.y() / 2, centre.z() - size.z() / 2), u1, v1));
  CHECK(std::abs(seen[0].u0 - u0) <= 1.0);
  CHECK(std::abs(seen[0].v0 - v0) <= 1.0);
  CHECK(std::abs(seen[0].u1 + 1 - u1) <= 1.0);
  CHECK(std::abs(seen[0].v1 + 1 - v1) <= 1.0);
  CHECK(std::abs(seen[0].pixels - on_box) <= boundary);
  CHECK(seen[0].visible_fraction() == Approx(1.0).margin(0.02));  // nothing in front of it
  // A camera that moves draws everything at once, one that stands still keeps its static world:
  // the same pose gives the same images either way.
  const sim::Pose other = looking_along_x(Vec3(0.5, -0.2, 1.4));
  const sim::CameraFrame moved = cam.render(scene.world, 1, other, 0.5f);   // pose changed: drawn whole
  const sim::CameraFrame kept = cam.render(scene.world, 2, other, 0.5f);    // same pose: static world kept
  const sim::CameraFrame again = cam.render(scene.world, 3, other, 0.5f);   // and reused
  CHECK(moved.instance == kept.instance);
  CHECK(moved.depth == kept.depth);
  CHECK(kept.depth == again.depth);
  CHECK(moved.shade == again.shade);
  sim::Camera fresh(exact_camera(), 1);
  CHECK(fresh.render(scene.world, 1, other, 0.5f).depth == moved.depth);
}

TEST_CASE("camera: a box half behind a pillar is half visible", "[camera]") {
  auto scene = test::make_room_scene(Vec3(10, 10, 3), Vec3(0, 0, 0.5));
  sim::Body box{"box", "box", {}, 0.3f, {}};
  box.parts.push_back({"box", sim::make_box(Vec3(0.2, 1.0, 1.0)),
                       std::make_shared<sim::ConstantVelocityTrajectory>(sim::make_pose(Vec3(4, 0, 1.5)), Vec3::Zero(),
                                                                         0.0, 2.0)});
  scene.world.add_body(box);
  // A static wall piece in front of the box's left half (world y in [0, 0.6]), at x = 2.
  sim::Mesh screen;
  screen.append(sim::make_box(Vec3(0.05, 0.6, 2.9)), sim::make_pose(Vec3(2, 0.3, 1.45)));
  scene.world.add_static("screen", screen);
  scene.world.set_interval(0.0, 0.1);
  sim::Camera cam(exact_camera(), 1);
  const sim::CameraFrame f = cam.render(scene.world, 0, looking_along_x(Vec3(0, 0, 1.5)), 0.5f);
  const auto seen = sim::actors_in_view(scene.world, f, 0.5f, 0.05, 1);
  REQUIRE(seen.size() == 1);
  // The screen at x = 2 hides world y in [0, 0.6 * 4 / 2 = 1.2] at x = 4: the box's half y > 0.
  CHECK(seen[0].visible_fraction() == Approx(0.5).margin(0.02));
}

TEST_CASE("camera: depth noise and holes as stated (sigma = subpixel z^2 / (fx baseline))", "[camera]") {
  auto scene = test::make_room_scene(Vec3(20, 10, 3), Vec3(0, 0, 0.5));
  scene.world.set_interval(0.0, 0.1);
  sim::CameraConfig c;  // noise on, the defaults
  sim::Camera cam(c, 7);
  for (const double dist : {3.0, 8.0}) {
    const Vec3 eye(10.0 - dist, 0, 1.5);  // facing the wall x = 10
    double sum = 0, sum2 = 0;
    int valid = 0, band = 0;
    for (uint64_t j = 0; j < 4; ++j) {
      const sim::CameraFrame f = cam.render(scene.world, j, looking_along_x(eye), 0.5f);
      for (int v = 0; v < f.intrinsics.height; ++v) {
        // Rows whose wall point is well inside [0.3, 2.7] m of height, away from floor and ceiling.
        const double h = eye.z() - (v + 0.5 - f.intrinsics.cy) / f.intrinsics.fy * dist;
        if (h < 0.3 || h > 2.7) continue;
        for (int u = 0; u < f.intrinsics.width; ++u) {
          // Columns whose wall point is inside the side walls at y = +-5 m.
          if (std::abs((u + 0.5 - f.intrinsics.cx) / f.intrinsics.fx * dist) > 4.7) continue;
          ++band;
          const float z = f.depth[f.at(u, v)];
          if (z == 0.f) continue;
          ++valid;
          sum += z - dist;
          sum2 += (z - dist) * (z - dist);
        }
      }
    }
    const double mean = sum / valid, sd = std::sqrt(sum2 / valid - mean * mean);
    const double sigma = c.subpixel * dist * dist / (c.intrinsics.fx * c.baseline);
    const double p_far = dist > c.far_start ? c.far_invalid * (dist - c.far_start) / (c.max_depth - c.far_start) : 0.0;
    const double holes = 1.0 - static_cast<double>(valid) / band;
    INFO("at " << dist << " m: mean " << mean << " sd " << sd << " (model " << sigma << "), holes " << holes
               << " (model " << p_far << ") over " << band << " pixels");
    CHECK(std::abs(mean) < 4 * sigma / std::sqrt(valid) + 1e-4);
    CHECK(sd == Approx(sigma).epsilon(0.03));
    CHECK(holes == Approx(p_far).margin(0.01));
  }
  // Beyond max_depth there is no depth at all.
  const sim::CameraFrame far = cam.render(scene.world, 9, looking_along_x(Vec3(-3, 0, 1.5)), 0.5f);
  size_t beyond = 0, centre = 0;
  for (const float z : far.depth) beyond += z > c.max_depth;
  for (int v = 190; v < 290; ++v)
    for (int u = 270; u < 370; ++u) centre += far.depth[far.at(u, v)] > 0;  // the wall 13 m away
  CHECK(beyond == 0);
  CHECK(centre == 0);
  // Frames and their stamps: the middle of each exposure.
  CHECK(c.frame_stamp(3) == Approx(3.0 / 30 + c.exposure / 2));
  const auto in = c.frames_in(0.05, 0.15);
  REQUIRE(in.size() == 3);
  CHECK(in.front() == 2);  // 2/30 + 4.25 ms = 0.0709 > 0.05; frame 1 (0.0376) is before
}

TEST_CASE("person detector model: detection rates, box noise and false boxes over many frames", "[camera]") {
  sim::World world;
  world.set_room(Vec3(10, 10, 3));
  for (const char* kind : {"human", "human", "quadcopter"}) {
    sim::Body b{kind, kind, {}, 0.3f, {}};
    b.parts.push_back({"p", sim::make_box(Vec3(0.3, 0.3, 0.3)),
                       std::make_shared<sim::ConstantVelocityTrajectory>(sim::make_pose(Vec3(3, 0, 1)), Vec3::Zero(), 0.0, 1.0)});
    world.add_body(b);
  }
  sim::CameraFrame frame;  // a wall at 4 m fills the image
  frame.depth.assign(640 * 480, 4.f);
  frame.instance.assign(640 * 480, 0);
  sim::ActorInView big{1, 3000, 3000, 300, 100, 339, 199};   // 100 px tall, in full view
  sim::ActorInView half{2, 1200, 3000, 100, 100, 139, 159};  // 60 px tall, 40 % visible
  sim::ActorInView drone{3, 3000, 3000, 400, 100, 439, 199};
  sim::PersonDetectorConfig c;
  c.false_rate = 0.5;
  const double p_big = sim::detection_probability(c, big), p_half = sim::detection_probability(c, half);
  CHECK(p_big == Approx(0.95 / (1 + std::exp(-(100 - 30) / 6.0))));
  CHECK(p_half == Approx(0.95 / (1 + std::exp(-(60 - 30) / 6.0)) * 0.5));
  const int n = 5000;
  std::map<uint32_t, int> found;
  int false_boxes = 0;
  double err = 0, err2 = 0;
  for (int j = 0; j < n; ++j) {
    frame.index = static_cast<uint64_t>(j);
    for (const auto& b : sim::detect_people(c, world, frame, {big, half, drone}, 11)) {
      ++found[b.actor];
      if (b.actor == 0) ++false_boxes;
      if (b.actor == 1) {
        err += b.u0 - 300;
        err2 += (b.u0 - 300) * (b.u0 - 300);
      }
    }
  }
  const auto rate_ok = [&](int k, double p) {
    const double r = static_cast<double>(k) / n;
    INFO("rate " << r << ", model " << p);
    return std::abs(r - p) <= 4 * std::sqrt(p * (1 - p) / n) + 1e-9;
  };
  CHECK(rate_ok(found[1], p_big));
  CHECK(rate_ok(found[2], p_half));
  CHECK(found[3] == 0);  // a quadcopter is never a person
  CHECK(static_cast<double>(false_boxes) / n == Approx(c.false_rate).margin(4 * std::sqrt(c.false_rate / n)));
  const double m = err / found[1], sd = std::sqrt(err2 / found[1] - m * m);
  CHECK(std::abs(m) < 0.2);
  CHECK(sd == Approx(c.box_sigma * 40).epsilon(0.08));  // the box is 40 px wide
}

TEST_CASE("lvdot: a person box makes a track dynamic at once, the LiDAR path needs its consistency ticks",
          "[camera][lvdot]") {
  // The camera looks along +x from the LiDAR; its view ends at y = x tan(39.7 deg) = 2.9 m at x = 3.5 (the centre of the person).
  const auto dir = test::temp_dir("lvdot_handover");
  test::write_text(dir / "walk.yaml", R"(name: walk
seed: 5
duration: 6.5
burn_in: 0.5
room: {size: [10.0, 10.0, 3.0]}
sensor: {mount: {at: [0.0, 0.0, 0.5]}}
actors:
  - {kind: human, speed: 1.0, path: {type: waypoints, points: [[3.5, -2.0], [3.5, 4.5]]}}
)");
  harness::SourceInfo info;
  auto src = harness::simulated_source((dir / "walk.yaml").string(), std::nullopt, 0, info, 0, true);
  auto lvdot = detector::make_detector("lvdot"), nc = detector::make_detector("lvdot-nc");
  int in_view = 0, outside = 0, first_lvdot = -1, first_nc = -1;
  for (uint64_t k = 0; k < src->frames(); ++k) {
    const harness::SourceFrame sf = src->get(k);
    REQUIRE(sf.frame.camera);
    REQUIRE(sf.truth.size() == 1);
    const auto& t = sf.truth[0];
    const auto find = [&](const std::vector<detector::Track>& tracks) -> const detector::Track* {
      for (const auto& d : tracks)
        if ((d.position.head<2>() - t.reference.head<2>()).norm() < 0.5) return &d;
      return nullptr;
    };
    const auto a = lvdot->process(sf.frame);
    const auto b = nc->process(sf.frame);
    const detector::Track* da = find(a);
    if (da && first_lvdot < 0) first_lvdot = static_cast<int>(k);
    if (find(b) && first_nc < 0) first_nc = static_cast<int>(k);
    (t.in_camera_view == 1 ? in_view : outside) += 1;
  }
  INFO("frames in view " << in_view << ", outside " << outside << "; first detection lvdot " << first_lvdot
                         << ", lvdot-nc " << first_nc);
  CHECK(in_view > 25);
  CHECK(outside > 15);
  // A person box makes its 3D box human, so dynamic in the tick it is fused (the first scan's
  // second tick has the first LiDAR boxes); without it, the vote needs a cluster five ticks back
  // that moved, then 15 candidate ticks in a row: the fifth scan at the earliest.
  CHECK(first_lvdot == 0);
  CHECK(first_nc >= 4);
  // Outside the view nothing is kept: the original has no coasting, and a track with no box in a
  // tick is gone (measured: the track is lost near the far wall, lvdot and lvdot-nc alike).
}

TEST_CASE("bad sensors.camera values: file:line, the key and what is allowed", "[camera][scenarios]") {
  const std::string head = "name: cam\nsensors:\n  camera:\n";
  const auto error = [&](const std::string& body) {
    try {
      scenarios::parse_scenario(head + body, "cam.yaml");
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(error("    fov: 90\n"), Catch::Contains("cam.yaml:4") && Catch::Contains("unknown key 'fov' in sensors.camera"));
  CHECK_THAT(error("    width: 641\n"), Catch::Contains("sensors.camera.width = 641: allowed multiples of 4 px"));
  CHECK_THAT(error("    person_detector: {min_visible: 0.2, full_visible: 0.1}\n"),
             Catch::Contains("sensors.camera.person_detector.full_visible = 0.1"));
  CHECK_THAT(error("    exposure: 0.05\n"), Catch::Contains("sensors.camera.exposure = 0.05: allowed"));
  CHECK_THAT(error("    mount: {at: [0, 0, 9]}\n"), Catch::Contains("sensors.camera.mount.at"));
  // A good section is read whole, and the builder turns it into the camera.
  const auto spec = scenarios::parse_scenario(
      head + "    mount: {at: [0.1, 0.0, 0.2], rpy: [0, 0, 90]}\n    width: 320\n    height: 240\n    rate: 15\n", "cam.yaml");
  CHECK(spec.camera.given);
  const sim::CameraConfig c = scenarios::camera_config(spec.camera);
  CHECK(c.intrinsics.width == 320);
  CHECK(c.intrinsics.cx == 160.0);  // the centre when the image is not LV-DOT's 640 x 480
  CHECK(c.rate == 15.0);
  // Optical z (forward) is the camera body's x, here turned to the LiDAR's +y.
  CHECK((c.T_sensor_camera.linear() * Vec3::UnitZ() - Vec3::UnitY()).norm() < 1e-12);
  CHECK((c.T_sensor_camera.translation() - Vec3(0.1, 0, 0.2)).norm() < 1e-12);
}

TEST_CASE("lvdot without a camera frame is lvdot-nc, track for track", "[camera][lvdot]") {
  harness::SourceInfo info;
  auto src = harness::simulated_source(std::string(STORM_SOURCE_DIR) + "/scenarios/ci/human_04_short.yaml",
                                       std::nullopt, 8, info, 0, true);
  auto lvdot = detector::make_detector("lvdot"), nc = detector::make_detector("lvdot-nc"),
       with_camera = detector::make_detector("lvdot");
  size_t tracks = 0, differ = 0;
  for (uint64_t k = 0; k < src->frames(); ++k) {
    harness::SourceFrame sf = src->get(k);
    with_camera->process(sf.frame);  // sees the camera: may differ
    sf.frame.camera.reset();
    const auto a = lvdot->process(sf.frame), b = nc->process(sf.frame);
    REQUIRE(a.size() == b.size());
    for (size_t i = 0; i < a.size(); ++i) {
      ++tracks;
      differ += a[i].id != b[i].id || a[i].position != b[i].position || a[i].box_min != b[i].box_min;
    }
  }
  CHECK(tracks > 20);
  CHECK(differ == 0);
  CHECK(lvdot->name() == "lvdot");
  CHECK(nc->name() == "lvdot-nc");
}

TEST_CASE("lvdot's depth keys in a detector configuration, the old keys are refused", "[camera][lvdot][config]") {
  for (const char* name : {"lvdot", "lvdot-nc", "lvdot-lidar"}) {
    const auto c = harness::parse_detector_config(
        std::string(name) + ":\n  lvdot: {depth_skip_pixel: 3, dbscan_min_points_cluster: 12, depth_max_value: 4}\n",
        "d.yaml", name);
    CHECK(c.lvdot.depth_skip_pixel == 3);
    CHECK(c.lvdot.dbscan_min_points_cluster == 12);
    CHECK(c.lvdot.depth_max_value == 4.0);
    CHECK(c.lvdot.depth_min_value == 0.5);  // untouched: LV-DOT's
  }
  // The keys of the re-implementation before the faithful one name what is allowed now.
  CHECK_THROWS_WITH(harness::parse_detector_config("lvdot:\n  lvdot:\n    camera: {skip: 3}\n", "d.yaml", "lvdot"),
                    Catch::Contains("d.yaml:3") && Catch::Contains("unknown key 'camera' in lvdot.lvdot") &&
                        Catch::Contains("depth_skip_pixel"));
  CHECK_THROWS_WITH(harness::parse_detector_config("lvdot:\n  lvdot:\n    depth_skip_pixel: 0\n", "d.yaml", "lvdot"),
                    Catch::Contains("lvdot.lvdot.depth_skip_pixel = 0"));
}
