// The checks a WorldDef must pass before a world is built from it.
#include "engine/world_def.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "engine/errors.hpp"
#include "engine/tunnel.hpp"

namespace adit {

void validateProp(const PropDef& p, const std::string& path) {
  const DefCheck c(path);
  c.finite("at", p.p_W);
  c.finite("yaw", p.yaw_deg);
  switch (p.shape) {
    case PropShape::Box: c.extents("size", p.size_m); break;
    case PropShape::Cylinder:
      c.positive("radius", p.radius_m);
      c.positive("height", p.height_m);
      break;
    case PropShape::Mesh:
      if (p.mesh_file.empty()) c.fail("file", "missing (a mesh file path is required)");
      validateMeshFrame(p.mesh_frame, c.path());
      break;
  }
}

void validateCount(std::size_t n, std::size_t limit, const std::string& what) {
  if (n > limit)
    throw InputError(what + "[" + std::to_string(n) + "]: beyond the limit of " + std::to_string(limit) + " " + what +
                     "s in a world");
}

void validatePhysicsRate(double rate_hz, const std::string& key) {
  std::ostringstream m;
  m << key << ": " << rate_hz << " Hz ";
  if (!(rate_hz >= 100.0 && rate_hz <= 20000.0)) throw InputError(m.str() + "is outside 100..20000 Hz");
  const double dt_us = std::round(1e6 / rate_hz);
  if (std::abs(dt_us * rate_hz - 1e6) > 1e-6)
    throw InputError(m.str() + "does not divide one second into whole microseconds");
}

void validateWorld(const WorldDef& def) {
  validatePhysicsRate(def.physics_rate_hz, "scenario.physics_rate");
  validateVehicle(def.drone.vehicle);
  validateCount(def.props.size(), WorldDef::kMaxProps, "prop");
  validateCount(def.persons.size(), WorldDef::kMaxPersons, "person");
  validateCount(def.forklifts.size(), WorldDef::kMaxForklifts, "forklift");
  validateCount(def.fans.size(), WorldDef::kMaxFans, "fan");
  for (std::size_t i = 0; i < def.props.size(); ++i) validateProp(def.props[i], "prop[" + std::to_string(i + 1) + "]");
  for (std::size_t i = 0; i < def.persons.size(); ++i)
    validatePerson(def.persons[i], "person[" + std::to_string(i + 1) + "]");
  for (std::size_t i = 0; i < def.forklifts.size(); ++i)
    validateForklift(def.forklifts[i], "forklift[" + std::to_string(i + 1) + "]");
  for (std::size_t i = 0; i < def.fans.size(); ++i) validateFan(def.fans[i], "fan[" + std::to_string(i + 1) + "]");
  if (!def.drone.start_W.allFinite() || !std::isfinite(def.drone.start_yaw_deg))
    throw InputError("drone.start: must be finite");
}

}  // namespace adit
