#include <cmath>

#include "engine/triangle_mesh.hpp"

namespace adit {

TriangleMesh boxMesh(const Eigen::Vector3d& size, const Eigen::Vector3d& c) {
  TriangleMesh m;
  const Eigen::Vector3d h = size / 2;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(c.x() + ((i & 1) ? h.x() : -h.x()), c.y() + ((i & 2) ? h.y() : -h.y()),
                            c.z() + ((i & 4) ? h.z() : -h.z()));
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

TriangleMesh cylinderMesh(double r, double height, const Eigen::Vector3d& base, int sides) {
  TriangleMesh m;
  for (int i = 0; i < sides; ++i) {
    const double a = 2 * M_PI * i / sides;
    m.vertices.push_back(base + Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0));
    m.vertices.push_back(base + Eigen::Vector3d(r * std::cos(a), r * std::sin(a), height));
  }
  const int b = static_cast<int>(m.vertices.size());
  m.vertices.push_back(base);
  m.vertices.push_back(base + Eigen::Vector3d(0, 0, height));
  for (int i = 0; i < sides; ++i) {
    const int j = (i + 1) % sides;
    m.triangles.push_back({2 * i, 2 * j, 2 * j + 1});
    m.triangles.push_back({2 * i, 2 * j + 1, 2 * i + 1});
    m.triangles.push_back({b, 2 * j, 2 * i});
    m.triangles.push_back({b + 1, 2 * i + 1, 2 * j + 1});
  }
  return m;
}

TriangleMesh sphereMesh(double radius, const Eigen::Vector3d& centre, int rings, int segments, double bumps) {
  TriangleMesh m;
  m.vertices.push_back(centre + Eigen::Vector3d(0, 0, radius));  // the poles
  m.vertices.push_back(centre - Eigen::Vector3d(0, 0, radius));
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double th = M_PI * i / rings, ph = 2 * M_PI * j / segments;
      const double r = radius * (1 + bumps * std::sin(9 * ph) * std::sin(7 * th));
      m.vertices.push_back(centre + r * Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph),
                                                        std::cos(th)));
    }
  auto at = [&](int i, int j) { return 2 + (i - 1) * segments + (j % segments); };  // ring i in 1..rings-1
  for (int j = 0; j < segments; ++j) {
    m.triangles.push_back({0, at(1, j), at(1, j + 1)});
    m.triangles.push_back({1, at(rings - 1, j + 1), at(rings - 1, j)});
    for (int i = 1; i + 1 < rings; ++i) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  }
  return m;
}

}  // namespace adit
