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
