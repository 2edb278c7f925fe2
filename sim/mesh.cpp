#include "sim/mesh.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace storm::sim {

void Mesh::append(const Mesh& other, const Pose& T) {
  const int base = static_cast<int>(vertices.size());
  vertices.reserve(vertices.size() + other.vertices.size());
  for (const auto& v : other.vertices) vertices.push_back((T * v.cast<double>()).cast<float>());
  for (const auto& t : other.triangles) triangles.push_back(t + Eigen::Vector3i::Constant(base));
}

Aabb Mesh::bounds(const Pose& T) const {
  Aabb b;
  for (const auto& v : vertices) b.extend(T * v.cast<double>());
  return b;
}

void Mesh::validate(const std::string& what) const {
  if (vertices.empty() || triangles.empty())
    throw std::invalid_argument(fmt::format("{}: mesh has no triangles", what));
  for (size_t i = 0; i < vertices.size(); ++i)
    if (!vertices[i].allFinite())
      throw std::invalid_argument(fmt::format("{}: vertex {} is not finite", what, i));
  const int n = static_cast<int>(vertices.size());
  for (size_t i = 0; i < triangles.size(); ++i) {
    const auto& t = triangles[i];
    if ((t.array() < 0).any() || (t.array() >= n).any())
      throw std::invalid_argument(fmt::format("{}: triangle {} indexes vertex ({}, {}, {}), allowed 0..{}",
                                              what, i, t[0], t[1], t[2], n - 1));
    const Eigen::Vector3f e1 = vertices[t[1]] - vertices[t[0]];
    const Eigen::Vector3f e2 = vertices[t[2]] - vertices[t[0]];
    if (e1.cross(e2).norm() < 1e-10f)
      throw std::invalid_argument(fmt::format("{}: triangle {} is degenerate (zero area)", what, i));
  }
}

Mesh make_box(const Vec3& size) {
  if (!(size.array() > 0).all() || !size.allFinite())
    throw std::invalid_argument(fmt::format("box size [{}, {}, {}] m: every side must be finite and > 0",
                                            size.x(), size.y(), size.z()));
  Mesh m;
  const Eigen::Vector3f h = (0.5 * size).cast<float>();
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  // Two triangles per face; vertex index bits are (x, y, z).
  const int faces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1},
                           {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return m;
}

Mesh make_cylinder(double radius, double height, int segments) {
  if (!(radius > 0) || !(height > 0) || segments < 3)
    throw std::invalid_argument(fmt::format(
        "cylinder radius {} m, height {} m, {} segments: radius and height must be > 0, segments >= 3",
        radius, height, segments));
  Mesh m;
  const float hz = static_cast<float>(0.5 * height);
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * M_PI * i / segments;
    const float x = static_cast<float>(radius * std::cos(a)), y = static_cast<float>(radius * std::sin(a));
    m.vertices.emplace_back(x, y, -hz);
    m.vertices.emplace_back(x, y, hz);
  }
  const int bottom = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0.f, 0.f, -hz);
  m.vertices.emplace_back(0.f, 0.f, hz);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    m.triangles.emplace_back(2 * i, 2 * j, 2 * j + 1);
    m.triangles.emplace_back(2 * i, 2 * j + 1, 2 * i + 1);
    m.triangles.emplace_back(bottom, 2 * j, 2 * i);
    m.triangles.emplace_back(bottom + 1, 2 * i + 1, 2 * j + 1);
  }
  return m;
}

namespace {
// A surface of revolution about z through the profile points (r_i, z_i), from the bottom pole to
// the top pole (r = 0 at both ends).
Mesh revolve(const std::vector<std::pair<double, double>>& profile, int segments) {
  Mesh m;
  const int rings = static_cast<int>(profile.size());
  m.vertices.emplace_back(0.f, 0.f, static_cast<float>(profile.front().second));
  for (int k = 1; k + 1 < rings; ++k)
    for (int i = 0; i < segments; ++i) {
      const double a = 2.0 * M_PI * i / segments;
      m.vertices.emplace_back(static_cast<float>(profile[k].first * std::cos(a)),
                              static_cast<float>(profile[k].first * std::sin(a)),
                              static_cast<float>(profile[k].second));
    }
  m.vertices.emplace_back(0.f, 0.f, static_cast<float>(profile.back().second));
  const int top = static_cast<int>(m.vertices.size()) - 1;
  auto ring = [&](int k, int i) { return 1 + (k - 1) * segments + (i % segments); };
  for (int i = 0; i < segments; ++i) {
    m.triangles.emplace_back(0, ring(1, i + 1), ring(1, i));
    m.triangles.emplace_back(top, ring(rings - 2, i), ring(rings - 2, i + 1));
  }
  for (int k = 1; k + 2 < rings; ++k)
    for (int i = 0; i < segments; ++i) {
      m.triangles.emplace_back(ring(k, i), ring(k, i + 1), ring(k + 1, i + 1));
      m.triangles.emplace_back(ring(k, i), ring(k + 1, i + 1), ring(k + 1, i));
    }
  return m;
}
}  // namespace

Mesh make_capsule(double radius, double length, int segments, int rings) {
  if (!(radius > 0) || !(length >= 0) || segments < 3 || rings < 1)
    throw std::invalid_argument(
        fmt::format("capsule radius {} m, length {} m: radius must be > 0, length >= 0", radius, length));
  std::vector<std::pair<double, double>> profile;
  for (int k = 0; k <= rings; ++k) {  // bottom cap, centred at z = -length
    const double a = -M_PI / 2 + (M_PI / 2) * k / rings;
    profile.emplace_back(radius * std::cos(a), -length + radius * std::sin(a));
  }
  for (int k = 0; k <= rings; ++k) {  // top cap, centred at z = 0
    const double a = (M_PI / 2) * k / rings;
    profile.emplace_back(radius * std::cos(a), radius * std::sin(a));
  }
  return revolve(profile, segments);
}

Mesh make_sphere(double radius, int segments, int rings) {
  if (!(radius > 0) || segments < 3 || rings < 2)
    throw std::invalid_argument(fmt::format("sphere radius {} m: must be > 0", radius));
  std::vector<std::pair<double, double>> profile;
  for (int k = 0; k <= rings; ++k) {
    const double a = -M_PI / 2 + M_PI * k / rings;
    profile.emplace_back(radius * std::cos(a), radius * std::sin(a));
  }
  return revolve(profile, segments);
}

Mesh make_table(const Vec3& top_size, double height, double leg_radius, double leg_inset) {
  if (!(height > top_size.z()) || !(leg_inset > leg_radius) ||
      !(2 * leg_inset < std::min(top_size.x(), top_size.y())))
    throw std::invalid_argument(
        fmt::format("table {}x{}x{} m at height {} m with legs inset {} m: height must exceed the top's "
                    "thickness and the legs must fit under the top",
                    top_size.x(), top_size.y(), top_size.z(), height, leg_inset));
  Mesh m;
  m.append(make_box(top_size), make_pose(Vec3(0, 0, height - 0.5 * top_size.z())));
  const double leg_h = height - top_size.z();
  const Mesh leg = make_cylinder(leg_radius, leg_h, 6);
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      m.append(leg, make_pose(Vec3(sx * (0.5 * top_size.x() - leg_inset),
                                   sy * (0.5 * top_size.y() - leg_inset), 0.5 * leg_h)));
  return m;
}

Mesh make_room(const Vec3& size) {
  if (!(size.array() > 0).all() || !size.allFinite())
    throw std::invalid_argument(fmt::format("room size [{}, {}, {}] m: every side must be finite and > 0",
                                            size.x(), size.y(), size.z()));
  // Each face tiled in squares of about 1 m: big triangles spanning the whole room overlap every
  // node of the BVH, and tiles keep its leaves tight (measured: faster casts, see sim/README.md).
  Mesh m;
  const Vec3 lo(-size.x() / 2, -size.y() / 2, 0), hi(size.x() / 2, size.y() / 2, size.z());
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const int nu = std::max(1, static_cast<int>(std::ceil(size[u]))),
              nv = std::max(1, static_cast<int>(std::ceil(size[v])));
    for (double plane : {lo[axis], hi[axis]}) {
      const int base = static_cast<int>(m.vertices.size());
      for (int i = 0; i <= nu; ++i)
        for (int j = 0; j <= nv; ++j) {
          Vec3 p;
          p[axis] = plane;
          p[u] = lo[u] + size[u] * i / nu;
          p[v] = lo[v] + size[v] * j / nv;
          m.vertices.push_back(p.cast<float>());
        }
      for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
          const int a = base + i * (nv + 1) + j, b = a + nv + 1;
          m.triangles.emplace_back(a, b, b + 1);
          m.triangles.emplace_back(a, b + 1, a + 1);
        }
    }
  }
  return m;
}

}  // namespace storm::sim
