#include "sim/face_coverage.hpp"

#include <algorithm>
#include <cmath>

#include "engine/tunnel.hpp"
#include "sim/depth_return.hpp"

namespace adit {
namespace {
// Point-in-polygon (even-odd) in the profile's (lateral, up) plane.
bool inside(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}
double distanceToEdge(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  double best = 1e9;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d ab = poly[i] - poly[j];
    const double t = std::clamp((p - poly[j]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (poly[j] + t * ab - p).norm());
  }
  return best;
}
}  // namespace

FaceCoverage::FaceCoverage(const WorldDef& w, double spacing_m, double max_range_m) : max_range_m_(max_range_m) {
  if (!w.tunnel || !w.tunnel->dead_end) return;
  const TunnelMesh mesh = buildTunnel(*w.tunnel);
  if (mesh.centreline.empty()) return;
  const Station& end = mesh.centreline.back();
  const Eigen::Vector3d left(-std::sin(end.heading_rad), std::cos(end.heading_rad), 0.0);
  const std::vector<Eigen::Vector2d> poly = profilePolygon(w.tunnel->profile);
  Eigen::Vector2d lo = poly.front(), hi = poly.front();
  for (const auto& p : poly) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  // Samples on a grid, kept a little inside the edges (the corners belong to the walls too).
  for (double u = lo.y() + 0.5 * spacing_m; u < hi.y(); u += spacing_m)
    for (double l = lo.x() + 0.5 * spacing_m; l < hi.x(); l += spacing_m) {
      const Eigen::Vector2d q(l, u);
      if (!inside(poly, q) || distanceToEdge(poly, q) < 0.1) continue;
      samples_.push_back(end.c_W + left * l + Eigen::Vector3d(0, 0, u));
    }
  seen_.assign(samples_.size(), 0);
}

void FaceCoverage::observe(const Eigen::Isometry3d& T_WC, const autonomy::DepthImage& d) {
  if (samples_.empty() || d.width <= 0) return;
  const Eigen::Isometry3d T_CW = T_WC.inverse();
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    if (seen_[i]) continue;
    if (!returnedOn(d, T_CW * samples_[i], max_range_m_)) continue;  // by the face, not what is before it
    seen_[i] = 1;
    ++seen_count_;
  }
}

bool FaceCoverage::wouldSee(const Eigen::Isometry3d& T_WC, const autonomy::DepthImage& d) const {
  if (seen_count_ == samples_.size() || d.width <= 0) return false;
  const Eigen::Isometry3d T_CW = T_WC.inverse();
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    if (seen_[i]) continue;
    const Eigen::Vector3d p = T_CW * samples_[i];
    if (p.z() <= 0.05 || p.norm() > max_range_m_) continue;
    const double u = d.fx * p.x() / p.z() + d.cx, v = d.fy * p.y() / p.z() + d.cy;
    if (u >= 0 && v >= 0 && u < d.width && v < d.height) return true;
  }
  return false;
}

double FaceCoverage::fraction() const {
  return samples_.empty() ? 0.0 : static_cast<double>(seen_count_) / static_cast<double>(samples_.size());
}

}  // namespace adit
