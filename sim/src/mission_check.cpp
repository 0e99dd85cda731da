#include "sim/mission_check.hpp"

#include <cstdio>

#include "autonomy/geometry.hpp"

#include "engine/errors.hpp"

namespace adit {
std::optional<std::string> blockedStep(const MissionStepDef& s, const Eigen::Vector3d& from_W, double ground_z,
                                       const World& world) {
  char buf[320];
  // Past the world's radius a run ends as "left the world": a typo, whatever is in the way.
  const double radius = world.def().world_radius_m;
  const Eigen::Vector3d goal = s.kind == StepKind::GoTo ? s.target_W
                               : s.kind == StepKind::Takeoff
                                   ? Eigen::Vector3d(from_W.x(), from_W.y(), ground_z + s.height_m)
                                   : from_W;
  if (goal.norm() > radius) {
    if (s.kind == StepKind::GoTo)
      std::snprintf(buf, sizeof buf,
                    "go_to{%g, %g, %g}: the target is %.4g m from the origin, past the world's edge at %g m", goal.x(),
                    goal.y(), goal.z(), goal.norm(), radius);
    else
      std::snprintf(buf, sizeof buf,
                    "takeoff(%g): the climb ends %.4g m from the origin, past the world's edge at %g m", s.height_m,
                    goal.norm(), radius);
    return std::string(buf);
  }
  if (s.through_walls) return std::nullopt;
  if (s.kind == StepKind::GoTo) {
    const auto hit = world.firstStaticHit(from_W, s.target_W);
    if (!hit) return std::nullopt;
    std::snprintf(buf, sizeof buf, "go_to{%g, %g, %g}: the straight line from %s passes through '", s.target_W.x(),
                  s.target_W.y(), s.target_W.z(), pointText(from_W).c_str());
    return std::string(buf) + hit->name + "' at " + pointText(hit->p_W) +
           " (if flying into it is the point, write go_to{..., through_walls = true})";
  }
  if (s.kind == StepKind::Takeoff) {
    const double top_z = ground_z + s.height_m + kTakeoffHeadroom_m;
    const Eigen::Vector3d base(from_W.x(), from_W.y(), std::min(from_W.z(), ground_z) + 0.05);
    const auto hit = world.firstStaticHit(base, Eigen::Vector3d(from_W.x(), from_W.y(), top_z));
    if (!hit) return std::nullopt;
    std::snprintf(buf, sizeof buf, "takeoff(%g): the climb above (%.2f, %.2f) meets '", s.height_m, from_W.x(),
                  from_W.y());
    std::string why = std::string(buf) + hit->name;
    std::snprintf(buf, sizeof buf,
                  "' at z = %.2f; the vehicle needs %.2f m above its centre, so take off to at most %.2f m (or write "
                  "takeoff{ height = %g, through_walls = true })",
                  hit->p_W.z(), kTakeoffHeadroom_m, hit->p_W.z() - ground_z - kTakeoffHeadroom_m, s.height_m);
    return why + buf;
  }
  return std::nullopt;
}

void checkMissionOpening(const ScenarioDef& def, const World& world) {
  const double ground_z = def.world.drone.start_W.z();
  Eigen::Vector3d p = def.world.drone.start_W;
  for (const int i : def.mission_opening) {
    const MissionStepDef& s = def.mission[static_cast<std::size_t>(i)];
    if (const auto why = blockedStep(s, p, ground_z, world))
      throw InputError((s.where.empty() ? std::string() : s.where + ": ") + *why);
    if (s.kind == StepKind::Takeoff) p = Eigen::Vector3d(p.x(), p.y(), ground_z + s.height_m);
    if (s.kind == StepKind::GoTo) p = s.target_W;
  }
}

}  // namespace adit
