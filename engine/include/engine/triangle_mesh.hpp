#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

namespace adit {

enum class Surface : std::uint8_t { Floor, Wall, Ceiling };

// An indexed triangle mesh in world or model coordinates, one surface class per triangle.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
  std::vector<Surface> surface;  // empty, or one per triangle
};

}  // namespace adit

namespace adit {
// Simple solids, for props and for fallbacks when a mesh asset is not given.
TriangleMesh boxMesh(const Eigen::Vector3d& size, const Eigen::Vector3d& centre);
TriangleMesh cylinderMesh(double radius, double height, const Eigen::Vector3d& base_centre, int sides = 24);
// A UV sphere: `rings` bands from pole to pole, `segments` around, 2 * segments * (rings - 1)
// triangles, outward facing; `bumps` > 0 ripples the radius by that fraction (a fine,
// irregular surface for benchmarks and tests of large meshes).
TriangleMesh sphereMesh(double radius, const Eigen::Vector3d& centre, int rings, int segments, double bumps = 0.0);
}  // namespace adit
