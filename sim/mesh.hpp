#pragma once
// Triangle meshes and the primitive shapes the simulated rooms are built from.
#include <string>
#include <vector>

#include "sim/types.hpp"

namespace storm::sim {

struct Mesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;  // indices into vertices, any winding

  /// Appends `other` transformed by T (other's frame -> this mesh's frame).
  void append(const Mesh& other, const Pose& T = Pose::Identity());
  [[nodiscard]] Aabb bounds(const Pose& T = Pose::Identity()) const;
  /// Throws std::invalid_argument naming `what` when the mesh is empty, has a non-finite vertex,
  /// an index out of range, or a triangle of (near) zero area.
  void validate(const std::string& what) const;
};

/// Axis-aligned box of the given full size, centred on the origin.
Mesh make_box(const Vec3& size);
/// Closed cylinder along z, centred on the origin.
Mesh make_cylinder(double radius, double height, int segments = 12);
/// Capsule of the given radius whose axis runs from the origin down to (0, 0, -length): a limb
/// hanging from its joint. `segments` around, `rings` per hemispherical cap.
Mesh make_capsule(double radius, double length, int segments = 8, int rings = 3);
/// Sphere centred on the origin (a UV sphere, `segments` around, `rings` from pole to pole).
Mesh make_sphere(double radius, int segments = 10, int rings = 6);
/// Collapsible table: a top of `top_size` (x length, y width, z thickness) whose upper surface is at
/// `height`, on four thin legs of `leg_radius`, inset `leg_inset` from the corners. The origin is
/// the centre of the footprint on the floor.
Mesh make_table(const Vec3& top_size, double height, double leg_radius = 0.015, double leg_inset = 0.08);
/// The inside of a closed room: floor at z = 0, ceiling at z = size.z, walls at x = +-size.x/2 and
/// y = +-size.y/2 (a box seen from within).
Mesh make_room(const Vec3& size);

}  // namespace storm::sim
