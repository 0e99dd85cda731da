#include "engine/mesh_simplify.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace adit;

namespace {
double farthestFromSphere(const TriangleMesh& m, double radius, const Eigen::Vector3d& centre) {
  double worst = 0;
  for (const auto& v : m.vertices) worst = std::max(worst, std::abs((v - centre).norm() - radius));
  return worst;
}
}  // namespace

TEST(MeshSimplify, ClustersStayWithinTheCubeDiagonalOfTheSurface) {
  const Eigen::Vector3d c(1, 2, 3);
  const TriangleMesh m = sphereMesh(1.0, c, 100, 150);  // 29,700 triangles, edges ~3 cm
  ASSERT_EQ(m.triangles.size(), 2u * 150 * 99);
  for (double cell : {0.05, 0.1, 0.2}) {
    const TriangleMesh s = clusterVertices(m, cell);
    EXPECT_LT(s.triangles.size(), m.triangles.size() / 2) << cell;
    EXPECT_GT(s.triangles.size(), 100u) << cell;
    // Means of vertices in a cube lie within its diagonal of each of them, so of the sphere.
    EXPECT_LE(farthestFromSphere(s, 1.0, c), cell * std::sqrt(3.0)) << cell;
    for (const auto& t : s.triangles) {
      EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
      for (int k : t) ASSERT_LT(static_cast<std::size_t>(k), s.vertices.size());
    }
  }
}

TEST(MeshSimplify, KeepsSurfaceClassesAndLeavesFineMeshesAlone) {
  TriangleMesh m = sphereMesh(1.0, Eigen::Vector3d::Zero(), 40, 60);
  m.surface.assign(m.triangles.size(), Surface::Wall);
  for (std::size_t t = 0; t < m.triangles.size(); t += 2) m.surface[t] = Surface::Ceiling;
  const TriangleMesh s = clusterVertices(m, 0.2);
  ASSERT_EQ(s.surface.size(), s.triangles.size());
  // Cubes far smaller than the edges merge nothing: the same triangles in the same order.
  const TriangleMesh same = clusterVertices(m, 1e-4);
  ASSERT_EQ(same.triangles.size(), m.triangles.size());
  EXPECT_EQ(same.surface, m.surface);
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(same.vertices[same.triangles[t][k]], m.vertices[m.triangles[t][k]]);
  EXPECT_EQ(clusterVertices(m, 0.0).triangles.size(), m.triangles.size());
}

TEST(MeshSimplify, LevelsOnlyForLargeMeshesEachCoarserAndSmaller) {
  EXPECT_TRUE(detailLevels(sphereMesh(1.0, Eigen::Vector3d::Zero(), 40, 60)).empty());  // 4,680 triangles
  const TriangleMesh m = sphereMesh(0.8, Eigen::Vector3d::Zero(), 201, 300, 0.06);  // 120,000
  ASSERT_EQ(m.triangles.size(), 120000u);
  const std::vector<MeshLevel> levels = detailLevels(m);
  ASSERT_GE(levels.size(), 3u);
  std::size_t last = m.triangles.size();
  double cell = 0;
  for (const MeshLevel& l : levels) {
    EXPECT_GT(l.cell_m, cell);
    EXPECT_LE(l.mesh.triangles.size(), last * 6 / 10);
    EXPECT_GE(l.mesh.triangles.size(), 200u);
    EXPECT_LE(l.cell_m, 1.6 * 1.06 / 4);
    cell = l.cell_m;
    last = l.mesh.triangles.size();
  }
}

namespace {
TriangleMesh reversed(TriangleMesh m) {
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}
TriangleMesh joined(const TriangleMesh& a, const TriangleMesh& b) {
  TriangleMesh m = a;
  const int n = static_cast<int>(a.vertices.size());
  m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto t : b.triangles) m.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});
  return m;
}
}  // namespace

TEST(MeshClosure, SolidsAreClosedAndFaceTheWayTheyAreWound) {
  const TriangleMesh ball = sphereMesh(0.5, Eigen::Vector3d(3, -2, 1), 12, 16, 0.05);
  const TriangleMesh box = boxMesh(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(-5, 0, 0));
  EXPECT_EQ(closure(ball), Closure::Outward);
  EXPECT_EQ(closure(box), Closure::Outward);
  EXPECT_EQ(closure(cylinderMesh(0.3, 1.0, Eigen::Vector3d(0, 0, 2))), Closure::Outward);
  EXPECT_EQ(closure(reversed(ball)), Closure::Inward);
  EXPECT_EQ(closure(joined(ball, box)), Closure::Outward);  // two solids
  EXPECT_EQ(closure(joined(reversed(ball), reversed(box))), Closure::Inward);
}

TEST(MeshClosure, HolesSheetsNonManifoldEdgesAndMixedPiecesAreOpen) {
  const TriangleMesh ball = sphereMesh(0.5, Eigen::Vector3d::Zero(), 12, 16);
  TriangleMesh holed = ball;
  holed.triangles.pop_back();
  EXPECT_EQ(closure(holed), Closure::Open);
  TriangleMesh doubled = ball;  // one triangle twice: three runs of its edges
  doubled.triangles.push_back(ball.triangles[5]);
  EXPECT_EQ(closure(doubled), Closure::Open);
  TriangleMesh flipped = ball;  // one triangle wound against its neighbours
  std::swap(flipped.triangles[7][1], flipped.triangles[7][2]);
  EXPECT_EQ(closure(flipped), Closure::Open);
  TriangleMesh sheet;  // a triangle drawn from both sides: closed, but encloses nothing
  sheet.vertices = {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}};
  sheet.triangles = {{0, 1, 2}, {0, 2, 1}};
  EXPECT_EQ(closure(sheet), Closure::Open);
  // A hollow ball (the cavity wound inward) and an inside-out piece beside a solid.
  EXPECT_EQ(closure(joined(ball, reversed(sphereMesh(0.3, Eigen::Vector3d::Zero(), 12, 16)))), Closure::Open);
  EXPECT_EQ(closure(joined(ball, reversed(boxMesh(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(4, 0, 0))))),
            Closure::Open);
  EXPECT_EQ(closure(TriangleMesh{}), Closure::Open);
}
