#include "engine/tunnel.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/errors.hpp"

using namespace adit;

namespace {
TunnelDef straightTunnel(ProfileKind kind, double length) {
  TunnelDef t;
  t.profile.kind = kind;
  t.segments = {SegmentDef{SegmentKind::Straight, length, 0, 0}};
  return t;
}
Eigen::Vector3d normal(const TriangleMesh& m, const std::array<int, 3>& t) {
  return (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).normalized();
}
}  // namespace

TEST(Tunnel, HorseshoeProfileHasTheGivenWidthAndHeight) {
  ProfileDef p;
  p.width_m = 4.0;
  p.height_m = 4.5;
  double ymin = 1e9, ymax = -1e9, zmax = -1e9;
  for (const auto& q : profilePolygon(p)) {
    ymin = std::min(ymin, q.x());
    ymax = std::max(ymax, q.x());
    zmax = std::max(zmax, q.y());
  }
  EXPECT_NEAR(ymax - ymin, 4.0, 1e-9);
  EXPECT_NEAR(zmax, 4.5, 1e-9);
}

TEST(Tunnel, NormalsFaceInwardsAndSurfacesAreClassified) {
  for (ProfileKind k : {ProfileKind::Rectangle, ProfileKind::Horseshoe, ProfileKind::Circle}) {
    const TunnelMesh tm = buildTunnel(straightTunnel(k, 10));
    int floors = 0, walls = 0, ceilings = 0;
    for (const auto& m : tm.pieces)
      for (std::size_t i = 0; i < m.triangles.size(); ++i) {
        const Eigen::Vector3d n = normal(m, m.triangles[i]);
        const Eigen::Vector3d c =
            (m.vertices[m.triangles[i][0]] + m.vertices[m.triangles[i][1]] + m.vertices[m.triangles[i][2]]) / 3.0;
        // Inward: from the surface towards the tunnel's axis (or back from the dead end).
        const Eigen::Vector3d axis_point(std::clamp(c.x(), 0.0, 9.99), 0.0, 1.0);
        EXPECT_GT(n.dot(axis_point - c), -1e-9);
        floors += m.surface[i] == Surface::Floor;
        walls += m.surface[i] == Surface::Wall;
        ceilings += m.surface[i] == Surface::Ceiling;
        if (m.surface[i] == Surface::Floor) {
          EXPECT_GT(n.z(), 0.99);
        }
      }
    EXPECT_GT(floors, 0);
    EXPECT_GT(walls, 0);
    EXPECT_GT(ceilings, 0);
  }
}

TEST(Tunnel, IsSplitIntoChunksOfTheGivenLength) {
  TunnelDef t = straightTunnel(ProfileKind::Horseshoe, 40);
  t.chunk_length_m = 5.0;
  const TunnelMesh tm = buildTunnel(t);
  EXPECT_EQ(tm.chunk_count, 8);
  EXPECT_NEAR(tm.length_m, 40.0, 1e-9);
  // Each piece is one surface on one side, so its bounding box stays thin.
  EXPECT_EQ(tm.pieces.size(), 8u * 4u + 1u);  // floor, two walls, ceiling per chunk; the end face
  for (const auto& piece : tm.pieces) {
    Eigen::Vector3d lo = piece.vertices[0], hi = lo;
    for (const auto& v : piece.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    EXPECT_LE(hi.x() - lo.x(), 5.0 + 1e-9);
    const Surface s = piece.surface[0];
    for (Surface x : piece.surface) EXPECT_EQ(x, s);
  }
}

TEST(Tunnel, BendTurnsTheHeadingAndSlopeClimbs) {
  TunnelDef t = straightTunnel(ProfileKind::Rectangle, 10);
  t.segments.push_back(SegmentDef{SegmentKind::Bend, 0, 30, 90});
  t.segments.push_back(SegmentDef{SegmentKind::Slope, 10, 0, 5.71059});
  const TunnelMesh tm = buildTunnel(t);
  const Station& bend_end = tm.centreline[tm.centreline.size() - 1 - 20];
  EXPECT_NEAR(bend_end.heading_rad, M_PI / 2, 1e-9);
  EXPECT_NEAR(bend_end.c_W.x(), 40.0, 1e-6);  // quarter circle of radius 30 to the left
  EXPECT_NEAR(bend_end.c_W.y(), 30.0, 1e-6);
  EXPECT_NEAR(tm.centreline.back().c_W.z(), 1.0, 1e-3);  // 10 % over 10 m
}

TEST(Tunnel, DeadEndIsClosedAndAnOpenTunnelIsNot) {
  TunnelDef t = straightTunnel(ProfileKind::Rectangle, 5);
  t.chunk_length_m = 100;
  auto triangles = [](const TunnelMesh& m) {
    std::size_t n = 0;
    for (const auto& p : m.pieces) n += p.triangles.size();
    return n;
  };
  const std::size_t closed = triangles(buildTunnel(t));
  t.dead_end = false;
  const std::size_t open = triangles(buildTunnel(t));
  EXPECT_EQ(closed - open, 4u);  // fan over the 4-point rectangle
}

TEST(Tunnel, ImpossibleGeometryIsRefused) {
  TunnelDef t = straightTunnel(ProfileKind::Horseshoe, 10);
  t.profile.width_m = -4;
  EXPECT_THROW(buildTunnel(t), InputError);
  t = straightTunnel(ProfileKind::Horseshoe, 10);
  t.segments.push_back(SegmentDef{SegmentKind::Bend, 0, 1.0, 45});  // tighter than the half width
  EXPECT_THROW(buildTunnel(t), InputError);
  t = straightTunnel(ProfileKind::Horseshoe, 10);
  t.profile.height_m = 1.0;  // no room for the arch
  EXPECT_THROW(buildTunnel(t), InputError);
  t.segments.clear();
  EXPECT_THROW(buildTunnel(t), InputError);
}
