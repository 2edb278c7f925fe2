// STORM NG on frames from the simulator, through the installed libraries only: the demo room's
// box moves back and forth at 1.5 m/s; after the occupancy grid has learnt the room (3 s), a track
// must be within 0.3 m of the box's centre on at least 90 % of the frames. Exit 0 when it is.
#include <cstdio>

#include "detector/detector.hpp"
#include "sim/builtin_scenes.hpp"
#include "sim/simulator.hpp"

namespace {

// What a LiDAR driver and odometry would give: the points and the sensor's poses, no truth.
storm::detector::Frame frame_of(const storm::sim::Scan& s) {
  storm::detector::Frame f;
  f.t_start = s.t_start;
  f.stamp = s.stamp;
  for (const auto& p : s.points) f.points.push_back({p.x, p.y, p.z, p.intensity, p.t});
  f.T_world_sensor = s.T_world_sensor;
  f.sensor_poses = s.sensor_poses;
  f.v_body = s.odometry.v_body;
  return f;
}

}  // namespace

int main() {
  auto scene = storm::sim::make_demo_scene(8.0);
  storm::sim::Simulator simulator(scene.world, scene.rig, storm::sim::SimulatorConfig{});
  auto det = storm::detector::make_detector("storm-ng", storm::detector::default_config("storm-ng"));
  int scored = 0, tracked = 0;
  for (uint64_t k = 0; k < 80; ++k) {
    const storm::sim::Scan scan = simulator.scan(k);
    const auto tracks = det->process(frame_of(scan));
    if (scan.stamp < 3.0) continue;
    for (const auto& truth : scan.truth) {
      if (truth.kind != "box" || truth.velocity.norm() < 0.5) continue;
      ++scored;
      for (const auto& t : tracks)
        if ((t.position - truth.center).head<2>().norm() < 0.3) {
          ++tracked;
          break;
        }
    }
  }
  std::printf("track_box: the moving box tracked on %d of %d frames\n", tracked, scored);
  return scored >= 40 && tracked >= 0.9 * scored ? 0 : 1;
}
