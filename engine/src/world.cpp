#include "world_impl.hpp"

namespace adit {

const char* contactKindName(ContactKind k) {
  switch (k) {
    case ContactKind::Wall: return "wall";
    case ContactKind::Floor: return "floor";
    case ContactKind::Ceiling: return "ceiling";
    case ContactKind::Prop: return "prop";
    case ContactKind::Person: return "person";
    case ContactKind::Forklift: return "forklift";
  }
  return "?";
}

World::World(const WorldDef& def, std::uint64_t seed) : impl_(std::make_unique<Impl>(def, seed)) {
  Impl& w = *impl_;
  w.dt_us = static_cast<std::uint32_t>(std::lround(1e6 / def.physics_rate_hz));
  w.dt = w.dt_us * 1e-6;
  w.world.setGravity(btVector3(0, 0, -kStandardGravity));
  w.world.setForceUpdateAllAabbs(false);  // static bodies never move: keep their AABBs
  w.buildStatic();
  w.buildActors();
  w.buildDrone();
  w.world.updateAabbs();  // the actors were placed at their start poses: let ray tests find them
  w.checkStart();
  w.checkPaths();
  w.checkProps();
  w.checkFans();
  w.wind.step(0.0, 0.0);
  w.contacts.reserve(64);
  w.active.reserve(16);
}

World::~World() = default;

void World::setMotorCommand(const std::array<double, 4>& u) { impl_->drone.command = u; }

void World::step() {
  Impl& w = *impl_;
  const double t_next = (w.tick + 1) * w.dt;
  w.placeActors(t_next);
  w.wind.step(t_next, w.dt);
  w.applyDroneForces();
  const int steps = w.world.stepSimulation(w.dt, 1, w.dt);
  if (steps != 1) throw std::logic_error("Bullet stepped " + std::to_string(steps) + " times instead of once");
  ++w.tick;
  w.readDrone();
  w.scanContacts(t_next);
  w.checkHealth(t_next);
}

std::uint64_t World::tick() const { return impl_->tick; }
std::uint32_t World::dtMicros() const { return impl_->dt_us; }
double World::time_s() const { return impl_->tick * impl_->dt; }
const WorldDef& World::def() const { return impl_->def; }
const DroneState& World::drone() const { return impl_->drone; }
Eigen::Vector3d World::airVelocityAt(const Eigen::Vector3d& p_W) const { return impl_->wind.airVelocity(p_W); }
const std::vector<ContactEvent>& World::contacts() const { return impl_->contacts; }
int World::collisionCount() const { return impl_->collisions; }
bool World::crashed() const { return impl_->crashed; }
const std::string& World::failure() const { return impl_->failure; }
std::size_t World::personCount() const { return impl_->def.persons.size(); }
ActorPose World::personPose(std::size_t i) const { return impl_->personPose(i, time_s()); }

bool World::startActor(const std::string& name) {
  Impl& w = *impl_;
  const auto &people = Impl::ids(w.person_ids, name), &forklifts = Impl::ids(w.forklift_ids, name);
  for (std::size_t i : people) w.person_clocks[i].start(time_s());
  for (std::size_t i : forklifts) w.forklift_clocks[i].start(time_s());
  return !people.empty() || !forklifts.empty();
}

bool World::stopActor(const std::string& name) {
  Impl& w = *impl_;
  const auto &people = Impl::ids(w.person_ids, name), &forklifts = Impl::ids(w.forklift_ids, name);
  for (std::size_t i : people) w.person_clocks[i].stop(time_s());
  for (std::size_t i : forklifts) w.forklift_clocks[i].stop(time_s());
  return !people.empty() || !forklifts.empty();
}

bool World::setFan(const std::string& name, bool on, double speed_mps) {
  Impl& w = *impl_;
  const auto& fans = Impl::ids(w.fan_ids, name);
  for (std::size_t i : fans) {
    w.wind.switchFan(i, on, time_s());
    if (std::isfinite(speed_mps)) w.wind.setFanSpeed(i, speed_mps);
  }
  return !fans.empty();
}
ActorPose World::forkliftPose(std::size_t i) const { return impl_->forkliftPose(i, time_s()); }

double World::separationToPeople() const {
  double best = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d& p = impl_->drone.p_WB;
  for (std::size_t i = 0; i < personCount(); ++i) {
    const PersonDef& d = impl_->def.persons[i];
    const Eigen::Vector3d g = personPose(i).p_W;
    const double z = std::clamp(p.z(), g.z() + d.radius_m, g.z() + std::max(d.radius_m, d.height_m - d.radius_m));
    best = std::min(best, (p - Eigen::Vector3d(g.x(), g.y(), z)).norm() - d.radius_m);
  }
  return best;
}

std::optional<World::Hit> World::firstStaticHit(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  return impl_->staticHit(a, b);
}

std::uint64_t World::stateHash() const {
  const Impl& w = *impl_;
  StateHasher h;
  h.add(w.tick);
  h.add(w.drone.p_WB);
  h.add(w.drone.q_WB.coeffs());
  h.add(w.drone.v_WB);
  h.add(w.drone.w_WB_B);
  for (double o : w.drone.omega_radps) h.add(o);
  h.add(w.drone.battery.soc);
  h.add(static_cast<std::uint64_t>(w.contacts.size()));
  return h.value();
}

}  // namespace adit
