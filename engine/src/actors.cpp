#include "engine/actors.hpp"

#include <cmath>
#include <string>

#include "engine/errors.hpp"

namespace adit {
namespace {

// Point and direction at arc length s along the (open or closed) polyline.
ActorPose atArc(const std::vector<Eigen::Vector3d>& pts, bool closed, double s) {
  ActorPose a;
  const std::size_t n = pts.size();
  const std::size_t segs = closed ? n : n - 1;
  for (std::size_t i = 0; i < segs; ++i) {
    const Eigen::Vector3d& p0 = pts[i];
    const Eigen::Vector3d& p1 = pts[(i + 1) % n];
    const double len = (p1 - p0).norm();
    if (s <= len || i + 1 == segs) {
      const Eigen::Vector3d d = len > 0 ? Eigen::Vector3d((p1 - p0) / len) : Eigen::Vector3d::UnitX();
      a.p_W = p0 + d * std::min(std::max(s, 0.0), len);
      a.yaw_rad = std::atan2(d.y(), d.x());
      a.v_W = d;
      return a;
    }
    s -= len;
  }
  a.p_W = pts.front();
  return a;
}

}  // namespace

double pathLength(const PathDef& path) {
  const auto& p = path.points;
  double len = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) len += (p[i] - p[i - 1]).norm();
  if (path.mode == PathMode::Loop && p.size() > 2) len += (p.front() - p.back()).norm();
  return len;
}

ActorPose poseOnPath(const PathDef& path, double t_s) {
  ActorPose a;
  if (path.points.empty()) return a;
  if (path.points.size() == 1 || path.speed_mps <= 0.0) {
    a.p_W = path.points.front();
    return a;
  }
  const double len = std::max(pathLength(path), 1e-9);
  const double travelled = std::max(0.0, t_s - path.start_delay_s) * path.speed_mps;
  const bool moving = t_s > path.start_delay_s;
  const bool closed = path.mode == PathMode::Loop && path.points.size() > 2;
  double s = travelled;
  double dir = 1.0;
  // A two-point loop walks the line and back.
  const PathMode mode = path.mode == PathMode::Loop && !closed ? PathMode::BackAndForth : path.mode;
  switch (mode) {
    case PathMode::Loop: s = std::fmod(travelled, len); break;
    case PathMode::BackAndForth: {
      const double m = std::fmod(travelled, 2.0 * len);
      s = m <= len ? m : 2.0 * len - m;
      dir = m <= len ? 1.0 : -1.0;
      break;
    }
    case PathMode::Once: s = std::min(travelled, len); break;
  }
  a = atArc(path.points, closed, s);
  const bool stopped = !moving || (path.mode == PathMode::Once && travelled >= len);
  a.v_W = stopped ? Eigen::Vector3d::Zero() : Eigen::Vector3d(a.v_W * dir * path.speed_mps);
  if (dir < 0) a.yaw_rad += 3.14159265358979323846;
  return a;
}

void validatePath(const PathDef& p, const std::string& path) {
  const DefCheck c(path);
  for (std::size_t i = 0; i < p.points.size(); ++i)
    if (!p.points[i].allFinite()) c.fail("path", "point " + std::to_string(i + 1) + " must be finite");
  c.atLeastZero("speed", p.speed_mps);
  c.atLeastZero("start_delay", p.start_delay_s);
}

void validatePerson(const PersonDef& p, const std::string& path) {
  const DefCheck c(path);
  if (p.path.points.empty()) c.fail("at", "a person needs a place (at) or a path");
  validatePath(p.path, path);
  c.positive("radius", p.radius_m);
  c.positive("height", p.height_m);
}

void validateForklift(const ForkliftDef& f, const std::string& path) {
  const DefCheck c(path);
  c.finite("at", f.p_W);
  c.finite("yaw", f.yaw_deg);
  validatePath(f.path, path);
  c.extents("size", f.size_m);
}

}  // namespace adit
