#include "engine/tunnel.hpp"
#include "autonomy/geometry.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <cmath>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/mesh.hpp"

namespace adit {
namespace {

Surface classify(const Eigen::Vector3d& inward_normal) {
  if (inward_normal.z() > 0.7) return Surface::Floor;
  if (inward_normal.z() < -0.3) return Surface::Ceiling;
  return Surface::Wall;
}

void addTriangle(TriangleMesh& m, int a, int b, int c) {
  const Eigen::Vector3d n = (m.vertices[b] - m.vertices[a]).cross(m.vertices[c] - m.vertices[a]);
  m.triangles.push_back({a, b, c});
  m.surface.push_back(classify(n.normalized()));
}

}  // namespace

std::vector<Eigen::Vector2d> profilePolygon(const ProfileDef& p) {
  std::vector<Eigen::Vector2d> pts;
  const int n = std::max(p.arc_segments, 4);
  switch (p.kind) {
    case ProfileKind::Rectangle: {
      const double w = p.width_m / 2;
      pts = {{-w, 0}, {w, 0}, {w, p.height_m}, {-w, p.height_m}};
      break;
    }
    case ProfileKind::Horseshoe: {
      const double r = p.width_m / 2, spring = p.height_m - r;
      pts = {{-r, 0}, {r, 0}};
      for (int i = 0; i <= n; ++i) {
        const double th = kPi * i / n;
        pts.emplace_back(r * std::cos(th), spring + r * std::sin(th));
      }
      break;
    }
    case ProfileKind::Circle: {
      const double r = p.radius_m, zc = p.radius_m - p.invert_m;
      const double hw = std::sqrt(std::max(0.0, r * r - zc * zc));
      const double th0 = std::atan2(-zc, hw), th1 = kPi - th0;
      pts = {{-hw, 0}, {hw, 0}};
      for (int i = 1; i < n; ++i) {
        const double th = th0 + (th1 - th0) * i / n;
        pts.emplace_back(r * std::cos(th), zc + r * std::sin(th));
      }
      break;
    }
  }
  return pts;
}

// "tunnel.segments[3].length: 1e+09 m is beyond the limit of 20000 m (of tunnel)".
[[noreturn]] void beyond(const std::string& key, double v, double limit, const char* unit_and_what) {
  std::ostringstream s;
  s << key << ": " << v << " is beyond the limit of " << limit << " " << unit_and_what;
  throw InputError(s.str());
}

void validateMeshScale(const Eigen::Vector3d& scale, const std::string& key) {
  if (!scale.allFinite()) throw InputError(key + ": expected finite numbers (inf or NaN given)");
  if (!(scale.minCoeff() > 0.0)) throw InputError(key + ": must be positive");
  if (scale.maxCoeff() > TunnelLimits::kMaxMeshScale)
    beyond(key, scale.maxCoeff(), TunnelLimits::kMaxMeshScale, "(larger scales break double precision in contacts)");
}

void validateTunnel(const TunnelDef& t) {
  if (!t.mesh_file.empty()) {
    validateMeshFrame(t.mesh_frame, "tunnel");
    return;
  }
  auto positive = [](double x, const std::string& key) {
    if (!(x > 0.0) || !std::isfinite(x)) {
      std::ostringstream s;
      s << key << " must be a positive number, got " << x;
      throw InputError(s.str());
    }
    if (key.rfind("profile.", 0) == 0 && x > TunnelLimits::kMaxExtent_m)
      beyond(key, x, TunnelLimits::kMaxExtent_m, "m (of a cross-section)");
  };
  const ProfileDef& pr = t.profile;
  if (pr.arc_segments > TunnelLimits::kMaxArcSegments)
    beyond("profile.arc_segments", pr.arc_segments, TunnelLimits::kMaxArcSegments, "segments");
  if (t.segments.size() > TunnelLimits::kMaxSegments)
    beyond("tunnel.segments", static_cast<double>(t.segments.size()), TunnelLimits::kMaxSegments, "segments");
  if (t.galleries.size() > TunnelLimits::kMaxGalleries)
    beyond("tunnel.galleries", static_cast<double>(t.galleries.size()), TunnelLimits::kMaxGalleries, "galleries");
  const ProfileDef& p = t.profile;
  double half_width = 0.0;
  if (p.kind == ProfileKind::Circle) {
    positive(p.radius_m, "profile.radius");
    if (!(p.invert_m >= 0.0) || p.invert_m >= p.radius_m) throw InputError("profile.invert must be in [0, radius)");
    half_width = p.radius_m;
  } else {
    positive(p.width_m, "profile.width");
    positive(p.height_m, "profile.height");
    half_width = p.width_m / 2;
    if (p.kind == ProfileKind::Horseshoe && p.height_m < p.width_m / 2) {
      std::ostringstream s;
      s << "profile: a horseshoe needs height >= width / 2 (the arch), got height " << p.height_m << " and width "
        << p.width_m;
      throw InputError(s.str());
    }
  }
  if (t.segments.empty()) throw InputError("tunnel.segments: at least one segment is needed");
  for (std::size_t i = 0; i < t.segments.size(); ++i) {
    const SegmentDef& s = t.segments[i];
    const std::string key = "tunnel.segments[" + std::to_string(i + 1) + "]";
    if (s.kind == SegmentKind::Bend) {
      positive(s.radius_m, key + ".radius");
      if (!std::isfinite(s.angle_deg) || s.angle_deg == 0.0) throw InputError(key + ".angle must be a non-zero number");
      if (s.radius_m <= half_width) {
        std::ostringstream m;
        m << key << ".radius " << s.radius_m << " m is tighter than the tunnel's half width " << half_width << " m";
        throw InputError(m.str());
      }
    } else {
      positive(s.length_m, key + ".length");
      if (s.kind == SegmentKind::Slope && !(std::abs(s.angle_deg) < 45.0))
        throw InputError(key + ".angle must be within +-45 deg");
    }
  }
  positive(t.station_spacing_m, "tunnel.station_spacing");
  positive(t.chunk_length_m, "tunnel.chunk_length");
  double length = 0.0;
  for (std::size_t i = 0; i < t.segments.size(); ++i) {
    const SegmentDef& g = t.segments[i];
    const double len = g.kind == SegmentKind::Bend ? radians(g.radius_m * std::abs(g.angle_deg)) : g.length_m;
    length += len;
    const std::string key = "tunnel.segments[" + std::to_string(i + 1) + "]";
    if (length > TunnelLimits::kMaxLength_m)
      beyond(key + (g.kind == SegmentKind::Bend ? ".radius" : ".length"), length, TunnelLimits::kMaxLength_m,
             "m (of tunnel, all segments together)");
  }
  if (length / t.station_spacing_m > TunnelLimits::kMaxStations) {
    std::ostringstream m;
    m << "tunnel.station_spacing: " << t.station_spacing_m << " m gives " << length / t.station_spacing_m
      << " stations along " << length << " m, beyond the limit of " << TunnelLimits::kMaxStations << "; use at least "
      << length / TunnelLimits::kMaxStations << " m";
    throw InputError(m.str());
  }
}

namespace {

// Height of the main profile's vertical side walls (galleries open below it).
double verticalWallHeight(const ProfileDef& p) {
  if (p.kind == ProfileKind::Rectangle) return p.height_m;
  if (p.kind == ProfileKind::Horseshoe) return p.height_m - p.width_m / 2;
  return 0.0;
}

void validateGalleries(const TunnelDef& t) {
  std::vector<double> seg_start;
  double a = 0.0;
  for (const SegmentDef& s : t.segments) {
    seg_start.push_back(a);
    a += s.kind == SegmentKind::Bend ? radians(s.radius_m * std::abs(s.angle_deg)) : s.length_m;
  }
  for (std::size_t i = 0; i < t.galleries.size(); ++i) {
    const GalleryDef& g = t.galleries[i];
    std::ostringstream key;
    key << "tunnel.galleries[" << i + 1 << "]";
    auto fail = [&](const std::string& what) { throw InputError(key.str() + ": " + what); };
    if (!(g.width_m > 0) || !(g.height_m > 0) || !(g.length_m > 0)) fail("width, height and length must be positive");
    if (g.width_m > TunnelLimits::kMaxExtent_m || g.height_m > TunnelLimits::kMaxExtent_m)
      fail("width and height must be at most " + std::to_string(static_cast<int>(TunnelLimits::kMaxExtent_m)) + " m");
    if (g.length_m > TunnelLimits::kMaxLength_m)
      fail("length must be at most " + std::to_string(static_cast<int>(TunnelLimits::kMaxLength_m)) + " m");
    if (g.side != 1 && g.side != -1) fail("side must be \"left\" or \"right\"");
    if (t.profile.kind == ProfileKind::Circle) fail("galleries leave rectangle or horseshoe tunnels (vertical walls)");
    const double wall = verticalWallHeight(t.profile);
    if (g.height_m > wall + 1e-9) {
      std::ostringstream m;
      m << "height " << g.height_m << " m is above the main tunnel's vertical wall (" << wall << " m)";
      fail(m.str());
    }
    const double lo = g.at_m - g.width_m / 2, hi = g.at_m + g.width_m / 2;
    bool inside = false;
    for (std::size_t k = 0; k < t.segments.size(); ++k) {
      const double s0 = seg_start[k], s1 = k + 1 < seg_start.size() ? seg_start[k + 1] : a;
      if (t.segments[k].kind == SegmentKind::Straight && lo >= s0 - 1e-9 && hi <= s1 + 1e-9) inside = true;
    }
    if (!inside) {
      std::ostringstream m;
      m << "its opening (" << lo << " m to " << hi << " m along the tunnel) must lie within one straight segment";
      fail(m.str());
    }
    for (std::size_t j = 0; j < i; ++j) {
      const GalleryDef& o = t.galleries[j];
      if (o.side == g.side && std::abs(o.at_m - g.at_m) < (o.width_m + g.width_m) / 2)
        fail("its opening overlaps gallery " + std::to_string(j + 1) + " on the same side");
    }
  }
}

}  // namespace

namespace {

// A tunnel given as a mesh file: placed at the entrance, turned by yaw, every triangle a wall.
TunnelMesh meshTunnel(const TunnelDef& t) {
  TunnelMesh out;
  TriangleMesh m = loadMeshFile(t.mesh_file, t.mesh_frame);
  const double c = std::cos(radians(t.yaw_deg)), s = std::sin(radians(t.yaw_deg));
  for (Eigen::Vector3d& v : m.vertices)
    v = t.entrance_W + Eigen::Vector3d(c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z());
  m.surface.assign(m.triangles.size(), Surface::Wall);
  out.pieces.push_back(std::move(m));
  out.piece_material.push_back(t.wall_material.empty() ? t.material : t.wall_material);
  out.chunk_count = 1;
  return out;
}

// The centreline stations with their arc length, the segment each interval belongs to, and
// which stations the wall quads must break at (the edges of gallery openings).
struct Stations {
  std::vector<Station> at;
  std::vector<double> arc;
  std::vector<int> seg_of;  // segment index of each interval between stations
  std::vector<char> is_break;
};

Stations centrelineStations(const TunnelDef& t) {
  Stations out;
  Station st{t.entrance_W, radians(t.yaw_deg)};
  out.at.push_back(st);
  out.arc.push_back(0.0);
  for (const SegmentDef& s : t.segments) {
    const double len = s.kind == SegmentKind::Bend ? radians(s.radius_m * std::abs(s.angle_deg)) : s.length_m;
    const int n = std::max(1, static_cast<int>(std::ceil(len / t.station_spacing_m)));
    const double ds = len / n;
    for (int i = 0; i < n; ++i) {
      if (s.kind == SegmentKind::Bend) {
        const double dth = radians(s.angle_deg) / n;
        const double chord = 2.0 * s.radius_m * std::sin(std::abs(dth) / 2.0);
        st.c_W += chord * Eigen::Vector3d(std::cos(st.heading_rad + dth / 2), std::sin(st.heading_rad + dth / 2), 0);
        st.heading_rad += dth;
      } else {
        st.c_W += ds * Eigen::Vector3d(std::cos(st.heading_rad), std::sin(st.heading_rad), 0);
        if (s.kind == SegmentKind::Slope) st.c_W.z() += ds * std::tan(radians(s.angle_deg));
      }
      out.at.push_back(st);
      out.arc.push_back(out.arc.back() + ds);
      out.seg_of.push_back(static_cast<int>(&s - t.segments.data()));
    }
  }
  out.is_break.assign(out.at.size(), 0);
  return out;
}

// Stations exactly at the edges and centre of each gallery opening (the wall quads break there).
void breakAtGalleries(const TunnelDef& t, Stations& st) {
  for (const GalleryDef& g : t.galleries)
    for (const double b : {g.at_m - g.width_m / 2, g.at_m, g.at_m + g.width_m / 2}) {
      std::size_t k = 0;
      while (k + 1 < st.arc.size() && st.arc[k + 1] < b - 1e-6) ++k;
      if (std::abs(st.arc[k] - b) < 1e-6 || k + 1 >= st.arc.size()) {
        st.is_break[k] = 1;
        continue;
      }
      if (std::abs(st.arc[k + 1] - b) < 1e-6) {
        st.is_break[k + 1] = 1;
        continue;
      }
      const double u = (b - st.arc[k]) / (st.arc[k + 1] - st.arc[k]);
      Station mid = st.at[k];
      mid.c_W += u * (st.at[k + 1].c_W - st.at[k].c_W);
      st.at.insert(st.at.begin() + static_cast<long>(k) + 1, mid);
      st.arc.insert(st.arc.begin() + static_cast<long>(k) + 1, b);
      st.seg_of.insert(st.seg_of.begin() + static_cast<long>(k), st.seg_of[k]);
      st.is_break.insert(st.is_break.begin() + static_cast<long>(k) + 1, 1);
    }
}

// The profile with a vertex at each gallery's height on the vertical wall it opens from.
std::vector<Eigen::Vector2d> profileWithGalleries(const TunnelDef& t) {
  std::vector<Eigen::Vector2d> prof = profilePolygon(t.profile);
  const double half_w = t.profile.width_m / 2;
  for (const GalleryDef& g : t.galleries) {
    for (std::size_t j = 0; j < prof.size(); ++j) {
      const Eigen::Vector2d a = prof[j], b = prof[(j + 1) % prof.size()];
      const bool vertical_side = std::abs(a.x() - g.side * half_w) < 1e-9 && std::abs(b.x() - g.side * half_w) < 1e-9;
      if (vertical_side && (a.y() - g.height_m) * (b.y() - g.height_m) < -1e-12) {
        prof.insert(prof.begin() + static_cast<long>(j) + 1, Eigen::Vector2d(a.x(), g.height_m));
        break;
      }
    }
  }
  return prof;
}

Eigen::Vector3d ringPoint(const Station& s, const Eigen::Vector2d& q) {
  const Eigen::Vector3d lat(-std::sin(s.heading_rad), std::cos(s.heading_rad), 0);
  return Eigen::Vector3d(s.c_W + lat * q.x() + Eigen::Vector3d::UnitZ() * q.y());
}

// One chunk's pieces by surface and side (floor, left wall, right wall, ceiling, end face).
// Each piece has a thin AABB, so the broadphase culls all but the surfaces the drone is near.
enum Group { kFloor, kLeft, kRight, kCeiling, kEnd, kGroups };
using ChunkGroups = std::array<TriangleMesh, kGroups>;

void addFace(TriangleMesh& m, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const int i = static_cast<int>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), {a, b, c});
  addTriangle(m, i, i + 1, i + 2);
}

// The lining between stations k0 and k1, without the quads cut away by gallery openings.
void chunkLining(const TunnelDef& t, const Stations& st, const std::vector<Eigen::Vector2d>& prof, int k0, int k1,
                 ChunkGroups& groups) {
  const double half_w = t.profile.width_m / 2;
  // Whether the wall quad between stations k and k2, profile edge a -> b, is cut away by a gallery.
  auto opening = [&](int k, int k2, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const double mid = 0.5 * (st.arc[static_cast<std::size_t>(k)] + st.arc[static_cast<std::size_t>(k2)]);
    for (const GalleryDef& g : t.galleries)
      if (std::abs(mid - g.at_m) < g.width_m / 2 && std::abs(a.x() - g.side * half_w) < 1e-9 &&
          std::abs(b.x() - g.side * half_w) < 1e-9 && std::max(a.y(), b.y()) <= g.height_m + 1e-9)
        return true;
    return false;
  };
  const int np = static_cast<int>(prof.size());
  for (int k = k0; k < k1;) {
    // Intervals of one straight or slope segment are coplanar: one quad spans them all
    // (a tenth of the triangles to render and collide with); bends keep every station.
    int k2 = k + 1;
    if (t.segments[static_cast<std::size_t>(st.seg_of[k])].kind != SegmentKind::Bend)
      while (k2 < k1 && st.seg_of[k2] == st.seg_of[k] && !st.is_break[static_cast<std::size_t>(k2)]) ++k2;
    const Station& s0 = st.at[k];
    const Station& s1 = st.at[k2];
    const int k_from = k;
    k = k2;
    for (int j = 0; j < np; ++j) {
      const int jn = (j + 1) % np;
      if (!t.galleries.empty() && opening(k_from, k2, prof[j], prof[jn])) continue;
      const Eigen::Vector3d a = ringPoint(s0, prof[j]), b = ringPoint(s0, prof[jn]);
      const Eigen::Vector3d c = ringPoint(s1, prof[jn]), d = ringPoint(s1, prof[j]);
      // Winding chosen so normals face into the tunnel.
      const Surface surf = classify((d - a).cross(c - a).normalized());
      const int g = surf == Surface::Floor           ? kFloor
                    : surf == Surface::Ceiling       ? kCeiling
                    : prof[j].x() + prof[jn].x() > 0 ? kLeft
                                                     : kRight;
      addFace(groups[g], a, d, c);
      addFace(groups[g], a, c, b);
    }
  }
}

// The dead end: a fan of triangles from the last ring's centroid, facing back into the tunnel.
void endFace(const Station& s, const std::vector<Eigen::Vector2d>& prof, TriangleMesh& m) {
  const int np = static_cast<int>(prof.size());
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int j = 0; j < np; ++j) centroid += ringPoint(s, prof[j]);
  centroid /= np;
  const Eigen::Vector3d fwd(std::cos(s.heading_rad), std::sin(s.heading_rad), 0);
  for (int j = 0; j < np; ++j) {
    Eigen::Vector3d a = ringPoint(s, prof[j]), b = ringPoint(s, prof[(j + 1) % np]);
    if ((a - centroid).cross(b - centroid).dot(fwd) > 0) std::swap(a, b);
    addFace(m, centroid, a, b);
    m.surface.back() = Surface::Wall;
  }
}

// Split into chunks of about chunk_length_m of arc, each into pieces by group.
void addChunks(const TunnelDef& t, const Stations& st, const std::vector<Eigen::Vector2d>& prof, TunnelMesh& out) {
  auto pick = [&](const std::string& m) { return m.empty() ? t.material : m; };
  const std::array<std::string, kGroups> mats = {pick(t.floor_material), pick(t.wall_material), pick(t.wall_material),
                                                 pick(t.ceiling_material), pick(t.face_material)};
  const int last = static_cast<int>(st.at.size()) - 1;
  int k0 = 0;
  while (k0 < last) {
    int k1 = k0 + 1;
    while (k1 < last && st.arc[k1] - st.arc[k0] < t.chunk_length_m) ++k1;
    ChunkGroups groups;
    chunkLining(t, st, prof, k0, k1, groups);
    if (k1 == last && t.dead_end) endFace(st.at[last], prof, groups[kEnd]);
    for (int g = 0; g < kGroups; ++g)
      if (!groups[g].triangles.empty()) {
        out.pieces.push_back(std::move(groups[g]));
        out.piece_material.push_back(mats[g]);
      }
    ++out.chunk_count;
    k0 = k1;
  }
}

// The galleries: rectangular tunnels of their own, from the opening in the main wall.
void addGalleries(const TunnelDef& t, const Stations& st, TunnelMesh& out) {
  const double half_w = t.profile.width_m / 2;
  for (const GalleryDef& g : t.galleries) {
    std::size_t k = 0;
    while (k + 1 < st.arc.size() && st.arc[k] < g.at_m - 1e-6) ++k;
    const Station& s = st.at[k];
    const Eigen::Vector3d lat(-std::sin(s.heading_rad), std::cos(s.heading_rad), 0);
    TunnelDef gt;
    gt.profile.kind = ProfileKind::Rectangle;
    gt.profile.width_m = g.width_m;
    gt.profile.height_m = g.height_m;
    gt.segments = {SegmentDef{SegmentKind::Straight, g.length_m}};
    gt.dead_end = g.dead_end;
    gt.material = g.material.empty() ? (t.wall_material.empty() ? t.material : t.wall_material) : g.material;
    gt.entrance_W = s.c_W + g.side * half_w * lat;
    gt.yaw_deg = degrees(s.heading_rad + g.side * kPi / 2);
    gt.station_spacing_m = t.station_spacing_m;
    gt.chunk_length_m = t.chunk_length_m;
    TunnelMesh gm = buildTunnel(gt);
    for (std::size_t i = 0; i < gm.pieces.size(); ++i) {
      out.pieces.push_back(std::move(gm.pieces[i]));
      out.piece_material.push_back(gm.piece_material[i]);
    }
    out.chunk_count += gm.chunk_count;
    out.gallery_profiles.push_back(gt.profile);
    out.gallery_centrelines.push_back(std::move(gm.centreline));
  }
}

}  // namespace

TunnelMesh buildTunnel(const TunnelDef& t) {
  validateTunnel(t);
  validateGalleries(t);
  if (!t.mesh_file.empty()) return meshTunnel(t);
  Stations st = centrelineStations(t);
  TunnelMesh out;
  out.length_m = st.arc.back();
  breakAtGalleries(t, st);
  addChunks(t, st, profileWithGalleries(t), out);
  addGalleries(t, st, out);
  out.centreline = std::move(st.at);
  return out;
}

namespace {
bool insideSweep(const ProfileDef& profile, const std::vector<Station>& centreline, const Eigen::Vector3d& p_W,
                 double margin_m) {
  if (centreline.empty()) return false;
  std::size_t best = 0;
  for (std::size_t i = 1; i < centreline.size(); ++i)
    if ((centreline[i].c_W - p_W).squaredNorm() < (centreline[best].c_W - p_W).squaredNorm()) best = i;
  const Station& s = centreline[best];
  const Eigen::Vector3d fwd(std::cos(s.heading_rad), std::sin(s.heading_rad), 0.0);
  const Eigen::Vector3d left(-fwd.y(), fwd.x(), 0.0);
  const Eigen::Vector3d d = p_W - s.c_W;
  const double along = d.dot(fwd);
  if (best == 0 && along < margin_m - 1e-9) return false;                       // in front of the entrance
  if (best + 1 == centreline.size() && along > -margin_m + 1e-9) return false;  // beyond the end
  const Eigen::Vector2d q(d.dot(left), d.z());
  const std::vector<Eigen::Vector2d> poly = profilePolygon(profile);
  bool in = false;  // even-odd rule, then the distance to the nearest edge
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[j];
    if ((a.y() > q.y()) != (b.y() > q.y()) && q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
    const Eigen::Vector2d ab = b - a;
    const double u = std::clamp((q - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
    nearest = std::min(nearest, (a + u * ab - q).norm());
  }
  return in && nearest >= margin_m;
}
}  // namespace

bool insideTunnel(const TunnelDef& t, const TunnelMesh& m, const Eigen::Vector3d& p_W, double margin_m) {
  if (insideSweep(t.profile, m.centreline, p_W, margin_m)) return true;
  for (std::size_t i = 0; i < m.gallery_centrelines.size(); ++i)
    if (insideSweep(m.gallery_profiles[i], m.gallery_centrelines[i], p_W, margin_m)) return true;
  return false;
}

}  // namespace adit
