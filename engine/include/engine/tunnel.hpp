#pragma once
// Procedural tunnels: a cross-section profile swept along a centreline of segments.
#include <string>
#include <vector>

#include "engine/mesh.hpp"
#include "engine/triangle_mesh.hpp"

namespace adit {

enum class ProfileKind { Rectangle, Horseshoe, Circle };

struct ProfileDef {
  ProfileKind kind = ProfileKind::Horseshoe;
  double width_m = 4.0;   // rectangle, horseshoe
  double height_m = 4.5;  // rectangle, horseshoe (floor to crown)
  double radius_m = 2.0;  // circle
  double invert_m = 0.5;  // circle: depth of the flat floor above the circle's bottom
  int arc_segments = 16;
};

enum class SegmentKind { Straight, Bend, Slope };

struct SegmentDef {
  SegmentKind kind = SegmentKind::Straight;
  double length_m = 10.0;  // straight, slope (horizontal length)
  double radius_m = 30.0;  // bend, centreline radius
  double angle_deg = 0.0;  // bend: heading change, + = left; slope: gradient angle, + = up
};

// A side gallery: a rectangular tunnel leaving a straight stretch of the main tunnel at a
// right angle, through an opening cut in the main wall.
struct GalleryDef {
  double at_m = 10.0;  // arc length along the main centreline of the gallery's centreline
  int side = 1;        // +1 left, -1 right (seen looking along the main tunnel)
  double length_m = 8.0;
  double width_m = 3.0, height_m = 3.0;
  bool dead_end = true;
  std::string material;  // empty: the main tunnel's wall material
};

struct TunnelDef {
  ProfileDef profile;
  std::vector<SegmentDef> segments;
  bool dead_end = true;
  std::string material = "shotcrete";
  // Per surface (empty: `material`): floor, side walls, crown/ceiling, the dead-end face.
  std::string floor_material, wall_material, ceiling_material, face_material;
  // A surveyed or modelled tunnel instead of the swept profile: the mesh is the tunnel (its
  // faces are walls), placed at entrance_W with yaw_deg and scaled; no centreline.
  std::string mesh_file;
  MeshFrame mesh_frame;  // up axis, scale, roll and pitch of the mesh (yaw is yaw_deg)
  std::vector<GalleryDef> galleries;
  Eigen::Vector3d entrance_W = Eigen::Vector3d::Zero();  // floor centre of the entrance
  double yaw_deg = 0.0;                                  // heading of the first segment
  double station_spacing_m = 0.5;
  double chunk_length_m = 5.0;  // the mesh is split so the broadphase can cull it
};

// The sizes a tunnel may have: every size the build derives (stations, triangles, the face
// coverage grid) is bounded by these, so no finite number in a scenario can exhaust memory.
// Far beyond the study's sites (a 4 m tunnel, a 20 m hall, 100-odd metres of heading).
struct TunnelLimits {
  static constexpr double kMaxExtent_m = 100.0;    // width, height, radius of a cross-section
  static constexpr double kMaxLength_m = 20000.0;  // centreline, all segments together
  static constexpr int kMaxArcSegments = 256;      // of a horseshoe's or circle's arch
  static constexpr int kMaxStations = 200000;      // centreline samples (length / spacing)
  static constexpr std::size_t kMaxSegments = 10000;
  static constexpr std::size_t kMaxGalleries = 100;
  static constexpr double kMaxMeshScale = 1000.0;  // beyond: double precision breaks in contacts
  static constexpr double kMaxMeshReach_m = 20000.0;  // of a placed mesh's vertex from its origin, likewise
};

struct Station {
  Eigen::Vector3d c_W;  // floor centre
  double heading_rad;
};

struct TunnelMesh {
  // Static pieces: each chunk of ~chunk_length_m split by surface and side.
  std::vector<TriangleMesh> pieces;
  std::vector<std::string> piece_material;  // one per piece
  int chunk_count = 0;
  std::vector<Station> centreline;
  double length_m = 0.0;
  // The side galleries' own cross-sections and centrelines (for insideTunnel).
  std::vector<ProfileDef> gallery_profiles;
  std::vector<std::vector<Station>> gallery_centrelines;
};

// The cross-section as a closed polygon of (lateral, up) points, counter-clockwise seen
// along the tunnel's direction.
std::vector<Eigen::Vector2d> profilePolygon(const ProfileDef& p);
// Throws InputError for impossible geometry (negative sizes, bends tighter than the tunnel).
void validateTunnel(const TunnelDef& t);
// A mesh's scale: positive, finite, at most TunnelLimits::kMaxMeshScale (key names it).
void validateMeshScale(const Eigen::Vector3d& scale, const std::string& key);
TunnelMesh buildTunnel(const TunnelDef& t);
// Whether p is in the tunnel's open space (inside the cross-section at the nearest station,
// between the entrance and the end), margin_m clear of the walls.
bool insideTunnel(const TunnelDef& t, const TunnelMesh& m, const Eigen::Vector3d& p_W, double margin_m = 0.0);

}  // namespace adit
