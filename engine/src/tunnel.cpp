#include "engine/tunnel.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <cmath>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/mesh.hpp"

namespace adit {
namespace {

constexpr double kPi = 3.14159265358979323846;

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

void validateTunnel(const TunnelDef& t) {
  if (!t.mesh_file.empty()) {
    if (!(t.mesh_scale.minCoeff() > 0.0)) throw InputError("tunnel.scale must be positive");
    return;
  }
  auto positive = [](double x, const std::string& key) {
    if (!(x > 0.0) || !std::isfinite(x)) {
      std::ostringstream s;
      s << key << " must be a positive number, got " << x;
      throw InputError(s.str());
    }
  };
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
}

TunnelMesh buildTunnel(const TunnelDef& t) {
  validateTunnel(t);
  TunnelMesh out;
  if (!t.mesh_file.empty()) {
    TriangleMesh m = loadMeshFile(t.mesh_file, t.mesh_scale);
    const double c = std::cos(t.yaw_deg * kPi / 180.0), s = std::sin(t.yaw_deg * kPi / 180.0);
    for (Eigen::Vector3d& v : m.vertices)
      v = t.entrance_W + Eigen::Vector3d(c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z());
    m.surface.assign(m.triangles.size(), Surface::Wall);
    out.pieces.push_back(std::move(m));
    out.piece_material.push_back(t.wall_material.empty() ? t.material : t.wall_material);
    out.chunk_count = 1;
    return out;
  }
  // Centreline stations.
  Station st{t.entrance_W, t.yaw_deg * kPi / 180.0};
  out.centreline.push_back(st);
  std::vector<double> arc{0.0};
  std::vector<int> seg_of;  // segment index of each interval between stations
  for (const SegmentDef& s : t.segments) {
    const double len = s.kind == SegmentKind::Bend ? s.radius_m * std::abs(s.angle_deg) * kPi / 180.0 : s.length_m;
    const int n = std::max(1, static_cast<int>(std::ceil(len / t.station_spacing_m)));
    const double ds = len / n;
    for (int i = 0; i < n; ++i) {
      if (s.kind == SegmentKind::Bend) {
        const double dth = (s.angle_deg * kPi / 180.0) / n;
        const double chord = 2.0 * s.radius_m * std::sin(std::abs(dth) / 2.0);
        st.c_W += chord * Eigen::Vector3d(std::cos(st.heading_rad + dth / 2), std::sin(st.heading_rad + dth / 2), 0);
        st.heading_rad += dth;
      } else {
        st.c_W += ds * Eigen::Vector3d(std::cos(st.heading_rad), std::sin(st.heading_rad), 0);
        if (s.kind == SegmentKind::Slope) st.c_W.z() += ds * std::tan(s.angle_deg * kPi / 180.0);
      }
      out.centreline.push_back(st);
      arc.push_back(arc.back() + ds);
      seg_of.push_back(static_cast<int>(&s - t.segments.data()));
    }
  }
  out.length_m = arc.back();

  const std::vector<Eigen::Vector2d> prof = profilePolygon(t.profile);
  const int np = static_cast<int>(prof.size());
  auto ringPoint = [&](const Station& s, const Eigen::Vector2d& q) {
    const Eigen::Vector3d lat(-std::sin(s.heading_rad), std::cos(s.heading_rad), 0);
    return Eigen::Vector3d(s.c_W + lat * q.x() + Eigen::Vector3d::UnitZ() * q.y());
  };

  // Split into chunks of about chunk_length_m of arc, and each chunk into pieces by surface
  // and side (floor, left wall, right wall, ceiling, end face). Each piece has a thin AABB,
  // so the broadphase culls all but the surfaces the drone is really near.
  enum Group { kFloor, kLeft, kRight, kCeiling, kEnd, kGroups };
  const int last = static_cast<int>(out.centreline.size()) - 1;
  int k0 = 0;
  while (k0 < last) {
    int k1 = k0 + 1;
    while (k1 < last && arc[k1] - arc[k0] < t.chunk_length_m) ++k1;
    std::array<TriangleMesh, kGroups> groups;
    auto add = [&](int g, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
      TriangleMesh& m = groups[g];
      const int i = static_cast<int>(m.vertices.size());
      m.vertices.insert(m.vertices.end(), {a, b, c});
      addTriangle(m, i, i + 1, i + 2);
    };
    for (int k = k0; k < k1;) {
      // Intervals of one straight or slope segment are coplanar: one quad spans them all
      // (a tenth of the triangles to render and collide with); bends keep every station.
      int k2 = k + 1;
      if (t.segments[static_cast<std::size_t>(seg_of[k])].kind != SegmentKind::Bend)
        while (k2 < k1 && seg_of[k2] == seg_of[k]) ++k2;
      const Station& s0 = out.centreline[k];
      const Station& s1 = out.centreline[k2];
      k = k2;
      for (int j = 0; j < np; ++j) {
        const int jn = (j + 1) % np;
        const Eigen::Vector3d a = ringPoint(s0, prof[j]), b = ringPoint(s0, prof[jn]);
        const Eigen::Vector3d c = ringPoint(s1, prof[jn]), d = ringPoint(s1, prof[j]);
        // Winding chosen so normals face into the tunnel.
        const Surface surf = classify((d - a).cross(c - a).normalized());
        const int g = surf == Surface::Floor     ? kFloor
                      : surf == Surface::Ceiling ? kCeiling
                      : prof[j].x() + prof[jn].x() > 0 ? kLeft
                                                        : kRight;
        add(g, a, d, c);
        add(g, a, c, b);
      }
    }
    if (k1 == last && t.dead_end) {
      const Station& s = out.centreline[last];
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      for (int j = 0; j < np; ++j) centroid += ringPoint(s, prof[j]);
      centroid /= np;
      const Eigen::Vector3d fwd(std::cos(s.heading_rad), std::sin(s.heading_rad), 0);
      for (int j = 0; j < np; ++j) {
        Eigen::Vector3d a = ringPoint(s, prof[j]), b = ringPoint(s, prof[(j + 1) % np]);
        if ((a - centroid).cross(b - centroid).dot(fwd) > 0) std::swap(a, b);  // face back into the tunnel
        add(kEnd, centroid, a, b);
        groups[kEnd].surface.back() = Surface::Wall;
      }
    }
    auto pick = [&](const std::string& m) { return m.empty() ? t.material : m; };
    const std::array<std::string, kGroups> mats = {pick(t.floor_material), pick(t.wall_material), pick(t.wall_material),
                                                   pick(t.ceiling_material), pick(t.face_material)};
    for (int g = 0; g < kGroups; ++g)
      if (!groups[g].triangles.empty()) {
        out.pieces.push_back(std::move(groups[g]));
        out.piece_material.push_back(mats[g]);
      }
    ++out.chunk_count;
    k0 = k1;
  }
  return out;
}

bool insideTunnel(const TunnelDef& t, const TunnelMesh& m, const Eigen::Vector3d& p_W, double margin_m) {
  if (m.centreline.empty()) return false;
  std::size_t best = 0;
  for (std::size_t i = 1; i < m.centreline.size(); ++i)
    if ((m.centreline[i].c_W - p_W).squaredNorm() < (m.centreline[best].c_W - p_W).squaredNorm()) best = i;
  const Station& s = m.centreline[best];
  const Eigen::Vector3d fwd(std::cos(s.heading_rad), std::sin(s.heading_rad), 0.0);
  const Eigen::Vector3d left(-fwd.y(), fwd.x(), 0.0);
  const Eigen::Vector3d d = p_W - s.c_W;
  const double along = d.dot(fwd);
  if (best == 0 && along < margin_m - 1e-9) return false;  // in front of the entrance
  if (best + 1 == m.centreline.size() && along > -margin_m + 1e-9) return false;  // beyond the end
  const Eigen::Vector2d q(d.dot(left), d.z());
  const std::vector<Eigen::Vector2d> poly = profilePolygon(t.profile);
  bool in = false;  // even-odd rule, then the distance to the nearest edge
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[j];
    if ((a.y() > q.y()) != (b.y() > q.y()) && q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x()) in = !in;
    const Eigen::Vector2d ab = b - a;
    const double u = std::clamp((q - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
    nearest = std::min(nearest, (a + u * ab - q).norm());
  }
  return in && nearest >= margin_m;
}

}  // namespace adit
