// The world as written must be one that can be flown: each check throws InputError naming
// the item ("person[2] 'walker'", "prop[3] 'crate'"), where, and what is in the way. The
// loader adds the file:line; `adit check` runs them all by building the world.
#include "world_impl.hpp"

#include <algorithm>
#include <cstdio>

#include "autonomy/geometry.hpp"

namespace adit {

namespace {

// The deepest overlap between one body and the others a contact test offers it.
struct Overlap : btCollisionWorld::ContactResultCallback {
  explicit Overlap(const btCollisionObject* body) : self(body) {}
  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* a, int, int,
                           const btCollisionObjectWrapper* b, int, int) override {
    if (cp.getDistance() < -depth_m) {
      depth_m = -cp.getDistance();
      const bool self_is_a = a->getCollisionObject() == self;
      other = self_is_a ? b->getCollisionObject() : a->getCollisionObject();
      p_W = eig(self_is_a ? cp.getPositionWorldOnB() : cp.getPositionWorldOnA());
    }
    return 0;
  }
  const btCollisionObject* self;
  const btCollisionObject* other = nullptr;
  double depth_m = 0.0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
};

// A prop may rest on the floor and touch a wall; deeper than this it is in the rock.
constexpr double kLiningTolerance_m = 0.05;

}  // namespace

void World::Impl::checkStart() {
  const Eigen::Vector3d& p0 = def.drone.start_W;
  const bool swept = def.tunnel && def.tunnel->mesh_file.empty();  // a mesh tunnel has no centreline
  if (swept && !insideTunnel(*def.tunnel, tunnel_mesh, p0 + Eigen::Vector3d(0, 0, 0.05))) {
    const Eigen::Vector3d& e = def.tunnel->entrance_W;
    throw InputError("drone.start " + pointText(p0) +
                     " is not inside the tunnel (it would start in the rock or outside the portal); the tunnel's "
                     "floor centre starts at " +
                     pointText(e));
  }
  Overlap cb(drone_body);
  world.contactTest(drone_body, cb);
  if (cb.other != nullptr && cb.depth_m > 0.005) {
    std::ostringstream s;
    s << "drone.start " << pointText(p0) << " puts the vehicle inside '" << infos[cb.other->getUserIndex()].name
      << "' (overlap " << cb.depth_m << " m)";
    throw InputError(s.str());
  }
}

// People and forklifts walk their paths through open space: not through walls or props,
// and not through a forklift parked for the whole run; no point of a path inside one.
void World::Impl::checkPaths() {
  const bool swept = def.tunnel && def.tunnel->mesh_file.empty();
  std::vector<const btCollisionObject*> parked;
  for (std::size_t i = 0; i < def.forklifts.size(); ++i)
    if (def.forklifts[i].path.points.empty()) parked.push_back(forklift_bodies[i]);
  const auto isParked = [&](const btCollisionObject& o) {
    return std::find(parked.begin(), parked.end(), &o) != parked.end();
  };
  const auto name = [&](const btCollisionObject& o) {
    const std::string& n = infos[static_cast<std::size_t>(o.getUserIndex())].name;
    return (isParked(o) ? "the parked forklift '" : "'") + n + "'";
  };
  auto checkPath = [&](const PathDef& path, const std::string& what, const btCollisionObject* self) {
    constexpr double kHeight_m = 1.0;  // legs are tested at hip height, above kerbs and rails
    const auto inTheWay = [&](const btCollisionObject& o) { return isFixed(o) || (&o != self && isParked(o)); };
    for (std::size_t i = 0; i < path.points.size(); ++i) {
      const Eigen::Vector3d a = path.points[i] + Eigen::Vector3d(0, 0, kHeight_m);
      char at[64];
      std::snprintf(at, sizeof at, "(%.2f, %.2f)", path.points[i].x(), path.points[i].y());
      const std::string point = what + ".path[" + std::to_string(i + 1) + "] " + at;
      if (swept && !insideTunnel(*def.tunnel, tunnel_mesh, a)) throw InputError(point + " is not inside the tunnel");
      if (const btCollisionObject* o = containing(a, inTheWay)) throw InputError(point + " is inside " + name(*o));
      if (i + 1 == path.points.size()) break;
      const Eigen::Vector3d b = path.points[i + 1] + Eigen::Vector3d(0, 0, kHeight_m);
      if (const auto hit = firstHit(a, b, inTheWay))
        throw InputError(what + ": its path's leg from point " + std::to_string(i + 1) + " to " +
                         std::to_string(i + 2) + " passes through " + name(*hit->body) + " at " +
                         pointText(hit->hit.p_W));
    }
  };
  for (std::size_t i = 0; i < def.persons.size(); ++i)
    checkPath(def.persons[i].path, "person[" + std::to_string(i + 1) + "] '" + def.persons[i].name + "'",
              person_bodies[i]);
  for (std::size_t i = 0; i < def.forklifts.size(); ++i)
    checkPath(def.forklifts[i].path, "forklift[" + std::to_string(i + 1) + "] '" + def.forklifts[i].name + "'",
              forklift_bodies[i]);
}

// A prop half in the rock is a typo in its position or size: its hidden half would still
// stop the vehicle and the rays. Boxes and cylinders are tested against the lining (a mesh
// prop against a mesh tunnel is two concave shapes, which Bullet does not pair).
void World::Impl::checkProps() {
  for (std::size_t i = 0; i < def.props.size(); ++i) {
    if (def.props[i].shape == PropShape::Mesh) continue;
    btRigidBody* prop = prop_bodies[i];
    btVector3 lo, hi;
    prop->getAabb(lo, hi);
    Overlap cb(prop);
    for (btRigidBody* piece : tunnel_bodies) {
      btVector3 plo, phi;
      piece->getAabb(plo, phi);
      if (TestAabbAgainstAabb2(lo, hi, plo, phi)) world.contactPairTest(prop, piece, cb);
    }
    if (cb.depth_m > kLiningTolerance_m) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.2f m", cb.depth_m);
      throw InputError("prop[" + std::to_string(i + 1) + "] '" + def.props[i].name + "' reaches " + buf +
                       " into the tunnel's lining at " + pointText(cb.p_W) +
                       ": move it into the open or make it smaller (props stand in the tunnel, not in the rock)");
    }
  }
}

// A fan blows from inside the tunnel or from the open ground in front of the portal; its
// outlet in the rock would blow a jet nobody could place.
void World::Impl::checkFans() {
  if (!def.tunnel || !def.tunnel->mesh_file.empty()) return;
  const Eigen::Vector3d& e = def.tunnel->entrance_W;
  const double yaw = radians(def.tunnel->yaw_deg);
  const Eigen::Vector3d into(std::cos(yaw), std::sin(yaw), 0.0);
  for (std::size_t i = 0; i < def.fans.size(); ++i) {
    const Eigen::Vector3d& p = def.fans[i].p_W;
    const bool before_portal = (p - e).dot(into) < 0.0;
    if (!before_portal && !insideTunnel(*def.tunnel, tunnel_mesh, p))
      throw InputError("fan[" + std::to_string(i + 1) + "] '" + def.fans[i].name + "' at " + pointText(p) +
                       " is not inside the tunnel (its outlet would be in the rock); fans stand in the tunnel or "
                       "in front of its portal");
  }
}

// The tunnel, the ground and the props. Bullet flags the actors static too (mass 0), so
// the kind decides: a person standing on a line does not make it an input error.
bool World::Impl::isFixed(const btCollisionObject& o) const {
  const BodyKind k = infos[static_cast<std::size_t>(o.getUserIndex())].kind;
  return k == BodyKind::Tunnel || k == BodyKind::Ground || k == BodyKind::Prop;
}

std::optional<World::Impl::BodyHit> World::Impl::firstHit(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                                          const Accept& accept) const {
  if ((b - a).norm() < 1e-9) return std::nullopt;
  struct Cb : btCollisionWorld::ClosestRayResultCallback {
    Cb(const btVector3& from, const btVector3& to, const Accept& f) : ClosestRayResultCallback(from, to), accept(f) {}
    bool needsCollision(btBroadphaseProxy* proxy) const override {
      const auto* o = static_cast<const btCollisionObject*>(proxy->m_clientObject);
      return accept(*o) && ClosestRayResultCallback::needsCollision(proxy);
    }
    const Accept& accept;
  } cb(bt(a), bt(b), accept);
  world.rayTest(bt(a), bt(b), cb);
  if (!cb.hasHit()) return std::nullopt;
  const std::string& name = infos[static_cast<std::size_t>(cb.m_collisionObject->getUserIndex())].name;
  return BodyHit{World::Hit{eig(cb.m_hitPointWorld), name}, cb.m_collisionObject};
}

// A ray from inside a convex body never hits it: a point is tested with a small sphere.
const btCollisionObject* World::Impl::containing(const Eigen::Vector3d& p, const Accept& accept) {
  btSphereShape sphere(0.02);
  btCollisionObject probe;
  probe.setCollisionShape(&sphere);
  btTransform at;
  at.setIdentity();
  at.setOrigin(bt(p));
  probe.setWorldTransform(at);
  struct Cb : btCollisionWorld::ContactResultCallback {
    Cb(const btCollisionObject* self, const Accept& f) : probe(self), accept(f) {}
    bool needsCollision(btBroadphaseProxy* proxy) const override {
      return accept(*static_cast<const btCollisionObject*>(proxy->m_clientObject));
    }
    btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* a, int, int,
                             const btCollisionObjectWrapper* b, int, int) override {
      const btCollisionObject* other =
          a->getCollisionObject() == probe ? b->getCollisionObject() : a->getCollisionObject();
      if (cp.getDistance() < 0 && found == nullptr) found = other;
      return 0;
    }
    const btCollisionObject* probe;
    const Accept& accept;
    const btCollisionObject* found = nullptr;
  } cb(&probe, accept);
  world.contactTest(&probe, cb);
  return cb.found;
}

std::optional<World::Hit> World::Impl::staticHit(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  const auto hit = firstHit(a, b, [this](const btCollisionObject& o) { return isFixed(o); });
  if (!hit) return std::nullopt;
  return hit->hit;
}

}  // namespace adit

namespace adit {

// Bullet's contactTest looks for partners with the body's own box, so a wall a metre away is
// never offered: the partners come from the broadphase with the box grown by max_m, and each
// pair is asked for its closest points within max_m.
double World::Impl::clearance(double max_m) {
  struct Near : btBroadphaseAabbCallback {
    Near(const btCollisionObject* body, const std::vector<BodyInfo>& bodies) : self(body), infos(bodies) {}
    bool process(const btBroadphaseProxy* proxy) override {
      auto* o = static_cast<btCollisionObject*>(proxy->m_clientObject);
      if (o != self && !infos[static_cast<std::size_t>(o->getUserIndex())].floor) found.push_back(o);
      return true;
    }
    const btCollisionObject* self;
    const std::vector<BodyInfo>& infos;
    std::vector<btCollisionObject*> found;
  } near(drone_body, infos);
  btVector3 lo, hi;
  drone_body->getCollisionShape()->getAabb(drone_body->getWorldTransform(), lo, hi);
  const btVector3 grow(max_m, max_m, max_m);
  broadphase.aabbTest(lo - grow, hi + grow, near);
  struct Closest : btCollisionWorld::ContactResultCallback {
    Closest(const btCollisionObject* body, const World::Impl& impl, double max_m) : self(body), w(impl), best(max_m) {
      m_closestDistanceThreshold = static_cast<btScalar>(max_m);
    }
    btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* a, int, int,
                             const btCollisionObjectWrapper* b, int, int) override {
      const bool self_is_a = a->getCollisionObject() == self;
      const btCollisionObject* other = self_is_a ? b->getCollisionObject() : a->getCollisionObject();
      const BodyKind kind = w.infos[static_cast<std::size_t>(other->getUserIndex())].kind;
      // The floor, by the rule a contact is classed with (its normal points up at the drone).
      const double nz = (self_is_a ? 1.0 : -1.0) * cp.m_normalWorldOnB.z();
      if ((kind == BodyKind::Tunnel || kind == BodyKind::Ground) && nz > 0.7) return 0;
      best = std::min(best, static_cast<double>(cp.getDistance()));
      return 0;
    }
    const btCollisionObject* self;
    const World::Impl& w;
    double best;
  } closest(drone_body, *this, max_m);
  for (btCollisionObject* o : near.found) world.contactPairTest(drone_body, o, closest);
  return closest.best;
}

double World::clearance(double max_m) const { return impl_->clearance(max_m); }

double World::droneReach_m() const {
  btVector3 centre;
  btScalar radius = 0;
  impl_->drone_body->getCollisionShape()->getBoundingSphere(centre, radius);
  return centre.length() + radius;
}

double World::obstacleSpeedBound_mps() const {
  double v = 0.0;
  for (const PersonDef& p : impl_->def.persons) v = std::max(v, p.path.speed_mps);
  for (const ForkliftDef& f : impl_->def.forklifts)
    if (f.path.points.size() > 1) return std::numeric_limits<double>::infinity();
  return v;
}

}  // namespace adit
