#include "scenarios/human.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace storm::scenarios {

using sim::Pose;
using sim::Vec3;

WalkSample WalkPath::at(double t) const {
  const double u = std::clamp((t - t0) / dt, 0.0, static_cast<double>(samples.size() - 1));
  const size_t i = std::min(static_cast<size_t>(u), samples.size() - 1);
  if (i + 1 >= samples.size()) return samples.back();
  const double w = u - static_cast<double>(i);
  const WalkSample &a = samples[i], &b = samples[i + 1];
  return {a.x + w * (b.x - a.x), a.y + w * (b.y - a.y), a.heading + w * (b.heading - a.heading),
          a.distance + w * (b.distance - a.distance), a.speed + w * (b.speed - a.speed)};
}

namespace {

struct Agent {
  double s = 0;       // progress along the route, m
  double offset = 0;  // m to the right of the route (to pass others)
  Vec2 p = Vec2::Zero();
  double heading = 0;  // unwrapped
  Vec2 v_smooth = Vec2::Zero();
  double distance = 0;
  bool backing = false;     // stepping back along the route to make room: keeps facing forward
  std::vector<double> arc;  // cumulative length at each route point
};

// Point and unit direction of the route at arc length s.
std::pair<Vec2, Vec2> route_at(const Walker& w, const Agent& a, double s) {
  const double total = a.arc.back();
  if (w.loop && total > 0) s = std::fmod(s, total);
  s = std::clamp(s, 0.0, total);
  size_t i = static_cast<size_t>(std::upper_bound(a.arc.begin(), a.arc.end(), s) - a.arc.begin());
  i = std::clamp<size_t>(i, 1, a.arc.size() - 1);
  const Vec2 d = w.route[i] - w.route[i - 1];
  const double seg = a.arc[i] - a.arc[i - 1];
  const double u = seg > 0 ? (s - a.arc[i - 1]) / seg : 0.0;
  return {w.route[i - 1] + u * d, seg > 0 ? Vec2(d / seg) : Vec2(1, 0)};
}

constexpr double kDt = 0.05, kRange = 1.2, kPass = 0.3, kSmooth = 0.5, kApart = 0.45;

// Each walker at the start of its route, facing along it.
std::vector<Agent> start_agents(const std::vector<Walker>& walkers) {
  std::vector<Agent> agents(walkers.size());
  for (size_t i = 0; i < walkers.size(); ++i) {
    const Walker& w = walkers[i];
    Agent& a = agents[i];
    a.arc.push_back(0.0);
    for (size_t k = 1; k < w.route.size(); ++k)
      a.arc.push_back(a.arc.back() + (w.route[k] - w.route[k - 1]).norm());
    if (a.arc.size() < 2) a.arc.push_back(0.0);
    a.p = w.route.front();
    const Vec2 d = route_at(w, a, 0.0).second;
    a.heading = std::atan2(d.y(), d.x());
  }
  return agents;
}

// Walker i among the others within kRange (those before it at their decided next positions):
// whether it meets somebody, how much it slows for one with right of way ahead, whether it must
// back off from one too close.
struct Encounter {
  double slow = 1.0;
  bool meet = false, back_off = false;
};
Encounter encounter(size_t i, const Agent& a, const Vec2& dir, const std::vector<Agent>& agents,
                    const std::vector<char>& present, const std::vector<Vec2>& next) {
  Encounter e;
  for (size_t j = 0; j < agents.size(); ++j) {
    if (j == i || !present[j]) continue;
    const Vec2 other = j < i ? next[j] : agents[j].p;
    const Vec2 d = other - a.p;
    const double dist = d.norm();
    if (dist >= kRange) continue;
    e.meet = true;
    if (j > i || dist < 1e-6) continue;
    if (dist < 0.7) e.back_off = true;  // too close to one with right of way: make room
    if ((d / dist).dot(dir) < 0.3) continue;
    e.slow = std::min(e.slow, std::clamp((dist - 0.7) / 0.5, 0.0, 1.0));
  }
  return e;
}

// Everybody steps to its decided position, its smoothed velocity and heading following.
void advance(std::vector<Agent>& agents, const std::vector<Vec2>& next) {
  for (size_t i = 0; i < agents.size(); ++i) {
    Agent& a = agents[i];
    const Vec2 step = next[i] - a.p;
    a.distance += step.norm();
    a.v_smooth = (1 - kSmooth) * a.v_smooth + kSmooth * step / kDt;
    if (a.v_smooth.norm() > 0.1 &&
        !a.backing) {  // face the smoothed direction of travel, turning continuously
      const double target = std::atan2(a.v_smooth.y(), a.v_smooth.x());
      a.heading += std::remainder(target - a.heading, 2 * M_PI) * 0.5;
    }
    a.p = next[i];
  }
}

// Whether walker i may step from `p` to `q`: not within kApart of one with right of way (at its
// decided step) unless the step moves away from it.
bool clear_of_others(size_t i, const Vec2& p, const Vec2& q, const std::vector<char>& present,
                     const std::vector<Vec2>& next) {
  for (size_t j = 0; j < i; ++j)
    if (present[j] && (q - next[j]).norm() < kApart && (q - next[j]).norm() < (p - next[j]).norm()) return false;
  return true;
}

}  // namespace

std::vector<WalkPath> simulate_walkers(const std::vector<Walker>& walkers, const FreeSpace& space,
                                       double t_end) {
  std::vector<Agent> agents = start_agents(walkers);
  std::vector<WalkPath> paths(walkers.size());
  for (auto& path : paths) path.dt = kDt;
  std::vector<char> present(walkers.size(), 0);
  const auto steps = static_cast<size_t>(std::ceil(t_end / kDt)) + 1;
  for (size_t k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * kDt;
    for (size_t i = 0; i < walkers.size(); ++i)
      paths[i].samples.push_back({agents[i].p.x(), agents[i].p.y(), agents[i].heading, agents[i].distance,
                                  agents[i].v_smooth.norm()});
    std::vector<Vec2> next(walkers.size());
    for (size_t i = 0; i < walkers.size(); ++i) {
      const Walker& w = walkers[i];
      Agent& a = agents[i];
      next[i] = a.p;
      if (!present[i]) {  // appears at its start time, or once its starting point is clear
        bool clear = t >= w.start;
        for (size_t j = 0; clear && j < walkers.size(); ++j)
          clear = j == i || !present[j] || (a.p - (j < i ? next[j] : agents[j].p)).norm() >= kApart;
        if (!clear) continue;
        present[i] = true;
        paths[i].appear = t;
      }
      if (a.arc.back() <= 0 || (!w.loop && a.s >= a.arc.back())) continue;
      const Vec2 dir = route_at(w, a, a.s).second;
      // The social rule, decided in order of right of way (lower numbers first, against their
      // already decided next positions): everybody steps up to 0.3 m to the right of the route
      // when meeting somebody, so that two pass on the right; a walker slows and stops for a
      // lower-numbered one ahead, backs off along its route when that one keeps coming, and
      // never steps within kApart of it.
      const auto [slow, meet, back_off] = encounter(i, a, dir, agents, present, next);
      auto place = [&](double s_at, double off) {
        const auto [on_route, tangent] = route_at(w, a, s_at);
        const Vec2 right(tangent.y(), -tangent.x());
        while (off > 0 && !space.free(on_route + off * right)) off = std::max(0.0, off - 0.05);
        return std::pair<Vec2, double>{on_route + off * right, off};
      };
      const double want = meet ? kPass : 0.0;
      const double offset = a.offset + std::clamp(want - a.offset, -0.02, 0.02);  // ease sideways
      // Making room: of a step forward and a step back along the route, the one that leaves the
      // most room to those with right of way.
      auto room = [&](const Vec2& q) {
        double r = std::numeric_limits<double>::infinity();
        for (size_t j = 0; j < i; ++j)
          if (present[j]) r = std::min(r, (q - next[j]).norm());
        return r;
      };
      double share = 1.0;  // of the walking speed, by how narrow the way is here
      if (w.squeeze_within > 0) {
        const double gap = std::max(0.0, space.clearance_at(a.p) - w.half_width);
        share = std::min(1.0, w.squeeze_speed + (1 - w.squeeze_speed) * gap / w.squeeze_within);
      }
      const double step = w.speed * share * kDt;
      double s_next = a.s + step * slow;
      a.backing = false;
      auto [q, off] = place(s_next, offset);
      if (back_off) {
        const double s_back = std::max(0.0, a.s - step), s_fwd = a.s + step;
        const auto back = place(s_back, offset), fwd = place(s_fwd, offset);
        const bool go_back = room(back.first) > room(fwd.first);
        a.backing = go_back;
        s_next = go_back ? s_back : s_fwd;
        std::tie(q, off) = go_back ? back : fwd;
      }
      if (clear_of_others(i, a.p, q, present, next)) {
        a.s = s_next;
      } else {  // would bump into somebody: stay
        q = a.p;
        off = a.offset;
      }
      a.offset = off;
      next[i] = q;
    }
    advance(agents, next);
  }
  return paths;
}

double human_half_width(const HumanShape& shape) { return (0.13 + 0.03) * shape.height * shape.build; }

namespace {

// Body dimensions as shares of the height (anthropometric tables, rounded).
struct Dims {
  double hip_z, hip_y, thigh, shank, leg_r_thigh, leg_r_shank;
  double torso_w, torso_d, torso_h, shoulder_z, shoulder_y, upper_arm, forearm, arm_r;
  double head_r, head_z;
  explicit Dims(const HumanShape& s) {
    const double H = s.height, b = s.build;
    hip_z = 0.53 * H;
    hip_y = 0.055 * H * b;
    thigh = 0.245 * H;
    shank = hip_z - thigh - 0.04 * H * b;  // leaves the foot's radius to reach the floor
    leg_r_thigh = 0.04 * H * b;
    leg_r_shank = 0.03 * H * b;
    torso_w = 0.2 * H * b;
    torso_d = 0.11 * H * b;
    torso_h = 0.29 * H;
    shoulder_z = 0.81 * H;
    shoulder_y = 0.13 * H * b;
    upper_arm = 0.17 * H;
    forearm = 0.2 * H;
    arm_r = 0.025 * H * b;
    head_r = 0.065 * H;
    head_z = 0.925 * H;
  }
};

struct Gait {
  double hip_amp, knee_amp, arm_amp, stride;  // rad, rad, rad, m per full cycle (two steps)
  Gait(const Dims& d, double speed) {
    const double cadence = 1.8 * std::sqrt(std::max(speed, 0.3) / 1.3);  // steps per second
    const double step = std::max(speed, 0.3) / cadence;
    const double leg = d.thigh + d.shank;
    hip_amp = std::asin(std::min(0.9, step / (2 * leg)));
    knee_amp = 1.1 * hip_amp + 0.2;
    arm_amp = 0.7 * hip_amp;
    stride = 2 * step;
  }
};

Pose rot_y(double a) { return sim::make_pose(Vec3::Zero(), 0, a, 0); }
Pose shift(double x, double y, double z) { return sim::make_pose(Vec3(x, y, z)); }

}  // namespace

sim::Body make_human(const std::string& name, const HumanShape& shape, std::shared_ptr<const WalkPath> path,
                     double t_end) {
  const Dims d(shape);
  const double speed_hint = [&] {
    double v = 0;
    for (const auto& s : path->samples) v = std::max(v, s.speed);
    return std::clamp(v, 0.5, 2.0);
  }();
  const Gait g(d, speed_hint);
  // The pelvis frame: on the walk path, facing the heading, bobbing 1.5 cm twice per stride.
  auto pelvis = [path, d, g](double t, double& phase, double& amp) {
    const WalkSample s = path->at(t);
    phase = 2 * M_PI * s.distance / g.stride;
    amp = std::clamp(s.speed / 0.6, 0.0, 1.0);  // standing still: limbs at rest
    const double bob = -0.015 * amp * 0.5 * (1 - std::cos(2 * phase));
    return sim::make_pose(Vec3(s.x, s.y, d.hip_z + bob), 0, 0, s.heading);
  };
  sim::Body body;
  body.name = name;
  body.kind = "human";
  body.reflectivity = 0.35f;
  auto add = [&](const std::string& part, sim::Mesh mesh, std::function<Pose(double)> f) {
    body.parts.push_back(
        {part, std::move(mesh),
         std::make_shared<sim::FunctionTrajectory>(std::move(f), path->t0, t_end, name + "/" + part)});
  };
  add(
      "torso",
      [&] {
        sim::Mesh m;
        m.append(sim::make_box(Vec3(d.torso_d, d.torso_w, d.torso_h)),
                 shift(0, 0, d.torso_h / 2 - 0.02 * shape.height));
        return m;
      }(),
      [pelvis](double t) {
        double ph, amp;
        return pelvis(t, ph, amp);
      });
  add("head", sim::make_sphere(d.head_r), [pelvis, d](double t) {
    double ph, amp;
    return pelvis(t, ph, amp) * shift(0, 0, d.head_z - d.hip_z);
  });
  // The lab's ground truth: a hardhat with six motion-capture spheres (paper, Sec. IV-C), whose
  // marker centroid sits about at the crown of the head.
  body.marker = sim::Body::Marker{body.parts.size() - 1, Vec3(0, 0, d.head_r)};
  for (int side : {1, -1}) {                      // +1: left (body +y), -1: right
    const double offset = side > 0 ? 0.0 : M_PI;  // legs in antiphase
    const std::string s = side > 0 ? "left" : "right";
    // Hip flexion (forward positive) and knee flexion in the swing phase.
    auto hip = [pelvis, d, g, side, offset](double t, double& knee) {
      double ph, amp;
      const Pose P = pelvis(t, ph, amp);
      const double a = amp * g.hip_amp * std::sin(ph + offset);
      knee = amp * g.knee_amp * std::max(0.0, std::cos(ph + offset));
      return P * shift(0, side * d.hip_y, 0) * rot_y(-a);
    };
    add("thigh-" + s, sim::make_capsule(d.leg_r_thigh, d.thigh), [hip](double t) {
      double k;
      return hip(t, k);
    });
    add("shank-" + s, sim::make_capsule(d.leg_r_shank, d.shank), [hip, d](double t) {
      double k;
      const Pose H = hip(t, k);
      return H * shift(0, 0, -d.thigh) * rot_y(k);
    });
    // Arms swing opposite to the leg on the same side, elbows slightly bent.
    auto shoulder = [pelvis, d, g, side, offset](double t) {
      double ph, amp;
      const Pose P = pelvis(t, ph, amp);
      const double a = -amp * g.arm_amp * std::sin(ph + offset);
      return P * shift(0, side * d.shoulder_y, d.shoulder_z - d.hip_z) * rot_y(-a);
    };
    add("upper-arm-" + s, sim::make_capsule(d.arm_r, d.upper_arm), shoulder);
    add("forearm-" + s, sim::make_capsule(0.85 * d.arm_r, d.forearm),
        [shoulder, d](double t) { return shoulder(t) * shift(0, 0, -d.upper_arm) * rot_y(-0.2); });
  }
  return body;
}

}  // namespace storm::scenarios
