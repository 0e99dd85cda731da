#pragma once
// World::Impl, private to the engine: the Bullet world and everything the run mutates.
// world.cpp steps it; world_checks.cpp refuses worlds that cannot be flown as written.
#include "engine/world.hpp"
#include "autonomy/geometry.hpp"

#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/errors.hpp"
#include "engine/mesh.hpp"
#include "engine/rotor.hpp"
#include "engine/state_hash.hpp"

namespace adit {
namespace world_detail {

enum class BodyKind { Drone, Tunnel, Ground, Prop, Person, Forklift };

inline btVector3 bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d eig(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
inline btTransform poseYaw(const Eigen::Vector3d& p, double yaw_rad) {
  btTransform t;
  t.setIdentity();
  t.setOrigin(bt(p));
  t.setRotation(btQuaternion(btVector3(0, 0, 1), yaw_rad));
  return t;
}

struct BodyInfo {
  std::string name;
  BodyKind kind;
  bool floor = false;  // the ground slab or a tunnel piece that is all floor: no clearance to it
};

struct ActiveContact {
  int key;
  std::size_t event;
  bool seen;
  bool seen_before = false;  // false until the first step of the episode is counted
};

}  // namespace world_detail
using world_detail::bt;
using world_detail::eig;
using world_detail::poseYaw;

struct World::Impl {
  using BodyKind = world_detail::BodyKind;
  using BodyInfo = world_detail::BodyInfo;
  using ActiveContact = world_detail::ActiveContact;
  WorldDef def;
  double dt = 0.001;
  std::uint32_t dt_us = 1000;
  std::uint64_t tick = 0;

  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};

  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btTriangleMesh>> meshes;
  std::vector<std::unique_ptr<btDefaultMotionState>> motion_states;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<BodyInfo> infos;
  std::vector<btRigidBody*> tunnel_bodies, prop_bodies, person_bodies, forklift_bodies;
  std::vector<ActorClock> person_clocks, forklift_clocks;
  TunnelMesh tunnel_mesh;  // centreline kept for the start, path and fan checks

  btRigidBody* drone_body = nullptr;
  std::array<RotorDef, 4> rotors{};
  RotorModel rotor_model;
  MotorLag lag;
  DroneState drone;
  WindField wind;

  std::vector<ContactEvent> contacts;
  std::vector<ActiveContact> active;
  int collisions = 0;
  bool crashed = false;
  std::string failure;

  static const WorldDef& checked(const WorldDef& d) {
    validateWorld(d);
    return d;
  }

  // Names resolve to indices once: events find their people, forklifts and fans here.
  using NameIndex = std::unordered_map<std::string, std::vector<std::size_t>>;
  NameIndex person_ids, forklift_ids, fan_ids;

  Impl(const WorldDef& d, std::uint64_t seed) : def(checked(d)), wind(d.fans, streamSeed(seed, Stream::Wind)) {
    for (std::size_t i = 0; i < def.persons.size(); ++i) person_ids[def.persons[i].name].push_back(i);
    for (std::size_t i = 0; i < def.forklifts.size(); ++i) forklift_ids[def.forklifts[i].name].push_back(i);
    for (std::size_t i = 0; i < def.fans.size(); ++i) fan_ids[def.fans[i].name].push_back(i);
  }
  static const std::vector<std::size_t>& ids(const NameIndex& index, const std::string& name) {
    static const std::vector<std::size_t> none;
    const auto it = index.find(name);
    return it == index.end() ? none : it->second;
  }

  btRigidBody* addBody(btCollisionShape* shape, const btTransform& pose, double mass, BodyInfo info, int group,
                       int mask) {
    auto ms = std::make_unique<btDefaultMotionState>(pose);
    btVector3 inertia(0, 0, 0);
    btRigidBody::btRigidBodyConstructionInfo ci(mass, ms.get(), shape, inertia);
    auto body = std::make_unique<btRigidBody>(ci);
    body->setUserIndex(static_cast<int>(infos.size()));
    infos.push_back(std::move(info));
    world.addRigidBody(body.get(), group, mask);
    btRigidBody* raw = body.get();
    motion_states.push_back(std::move(ms));
    bodies.push_back(std::move(body));
    return raw;
  }

  btCollisionShape* meshShape(const TriangleMesh& m) {
    auto tm = std::make_unique<btTriangleMesh>(true, false);
    for (const auto& t : m.triangles)
      tm->addTriangle(bt(m.vertices[t[0]]), bt(m.vertices[t[1]]), bt(m.vertices[t[2]]), false);
    shapes.push_back(std::make_unique<btBvhTriangleMeshShape>(tm.get(), true));
    meshes.push_back(std::move(tm));
    return shapes.back().get();
  }

  template <class Shape, class... Args>
  Shape* makeShape(Args&&... args) {
    auto s = std::make_unique<Shape>(std::forward<Args>(args)...);
    Shape* raw = s.get();
    shapes.push_back(std::move(s));
    return raw;
  }

  void buildStatic() {
    constexpr int kStatic = btBroadphaseProxy::StaticFilter;
    constexpr int kStaticMask = btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter;
    btTransform id;
    id.setIdentity();
    if (def.ground_plane) {
      // A large slab rather than btStaticPlaneShape: the plane's infinite AABB keeps a
      // narrowphase pair with the drone alive at any height; the slab's top face culls it.
      const double half = def.world_radius_m;
      auto* slab = makeShape<btBoxShape>(btVector3(half, half, 0.5));
      btTransform below = id;
      below.setOrigin(btVector3(0, 0, -0.5));
      addBody(slab, below, 0.0, {"ground", BodyKind::Ground, true}, kStatic, kStaticMask)->setFriction(0.8);
    }
    if (def.tunnel) {
      tunnel_mesh = buildTunnel(*def.tunnel);
      const TunnelMesh& tm = tunnel_mesh;
      for (const TriangleMesh& piece : tm.pieces) {
        const bool floor =
            std::all_of(piece.surface.begin(), piece.surface.end(), [](Surface f) { return f == Surface::Floor; });
        tunnel_bodies.push_back(
            addBody(meshShape(piece), id, 0.0, {"tunnel", BodyKind::Tunnel, floor}, kStatic, kStaticMask));
      }
      for (btRigidBody* b : tunnel_bodies) b->setFriction(0.8);
    }
    for (const PropDef& p : def.props) {
      btCollisionShape* shape = nullptr;
      btTransform pose = poseYaw(p.p_W, radians(p.yaw_deg));
      switch (p.shape) {
        case PropShape::Box:
          shape = makeShape<btBoxShape>(bt(p.size_m / 2));
          pose.getOrigin() += btVector3(0, 0, p.size_m.z() / 2);
          break;
        case PropShape::Cylinder:
          shape = makeShape<btCylinderShapeZ>(btVector3(p.radius_m, p.radius_m, p.height_m / 2));
          pose.getOrigin() += btVector3(0, 0, p.height_m / 2);
          break;
        case PropShape::Mesh: shape = meshShape(loadMeshFile(p.mesh_file, p.mesh_frame)); break;
      }
      prop_bodies.push_back(addBody(shape, pose, 0.0, {p.name, BodyKind::Prop}, kStatic, kStaticMask));
    }
  }

  btRigidBody* addKinematic(btCollisionShape* shape, BodyInfo info) {
    btTransform id;
    id.setIdentity();
    btRigidBody* b = addBody(shape, id, 0.0, std::move(info), btBroadphaseProxy::KinematicFilter,
                             btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
    b->setCollisionFlags(b->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    b->setActivationState(DISABLE_DEACTIVATION);
    return b;
  }

  void buildActors() {
    for (const PersonDef& p : def.persons) {
      const double cyl = std::max(0.0, p.height_m - 2.0 * p.radius_m);
      person_bodies.push_back(addKinematic(makeShape<btCapsuleShapeZ>(p.radius_m, cyl), {p.name, BodyKind::Person}));
      person_clocks.push_back(ActorClock{!p.path.wait_for_start});
    }
    for (const ForkliftDef& f : def.forklifts) {
      forklift_bodies.push_back(addKinematic(makeShape<btBoxShape>(bt(f.size_m / 2)), {f.name, BodyKind::Forklift}));
      forklift_clocks.push_back(ActorClock{!f.path.wait_for_start});
    }
    placeActors(0.0);
  }

  ActorPose forkliftPose(std::size_t i, double t) const {
    const ForkliftDef& f = def.forklifts[i];
    if (f.path.points.empty()) return ActorPose{f.p_W, radians(f.yaw_deg), Eigen::Vector3d::Zero()};
    return onClock(f.path, forklift_clocks[i], t);
  }
  ActorPose personPose(std::size_t i, double t) const { return onClock(def.persons[i].path, person_clocks[i], t); }
  static ActorPose onClock(const PathDef& path, const ActorClock& c, double t) {
    ActorPose a = poseOnPath(path, c.at(t));
    if (!c.running) a.v_W.setZero();
    return a;
  }

  void placeActors(double t) {
    for (std::size_t i = 0; i < person_bodies.size(); ++i) {
      const ActorPose a = personPose(i, t);
      const btTransform tr = poseYaw(a.p_W + Eigen::Vector3d(0, 0, def.persons[i].height_m / 2), a.yaw_rad);
      person_bodies[i]->getMotionState()->setWorldTransform(tr);
      person_bodies[i]->setWorldTransform(tr);
    }
    for (std::size_t i = 0; i < forklift_bodies.size(); ++i) {
      const ActorPose a = forkliftPose(i, t);
      const btTransform tr = poseYaw(a.p_W + Eigen::Vector3d(0, 0, def.forklifts[i].size_m.z() / 2), a.yaw_rad);
      forklift_bodies[i]->getMotionState()->setWorldTransform(tr);
      forklift_bodies[i]->setWorldTransform(tr);
    }
  }

  void buildDrone() {
    const VehicleDef& v = def.drone.vehicle;
    rotors = rotorLayout(v);
    rotor_model = rotorModel(v);
    lag = motorLag(rotor_model, dt);
    constexpr double kMargin = 0.002;
    auto* compound = makeShape<btCompoundShape>(true, 8);
    btTransform local;
    local.setIdentity();
    auto* frame = makeShape<btBoxShape>(bt(v.frame_size_m / 2));
    frame->setMargin(kMargin);
    compound->addChildShape(local, frame);
    for (const RotorDef& r : rotors) {  // guard ring around each propeller (its swept disc)
      auto* ring = makeShape<btCylinderShapeZ>(btVector3(v.guard_radius_m, v.guard_radius_m, v.guard_height_m / 2));
      ring->setMargin(kMargin);
      local.setOrigin(bt(r.p_B));
      compound->addChildShape(local, ring);
    }
    const double skid_len = std::max(v.frame_size_m.x() * 1.1, 0.12);
    for (int side = -1; side <= 1; side += 2) {  // landing skids, bottoms at -gear_height
      auto* skid = makeShape<btBoxShape>(btVector3(skid_len / 2, 0.006, 0.006));
      skid->setMargin(kMargin);
      local.setOrigin(btVector3(0, side * v.gear_span_m / 2, -v.gear_height_m + 0.006));
      compound->addChildShape(local, skid);
    }
    const Eigen::Vector3d p0 = def.drone.start_W + Eigen::Vector3d(0, 0, v.gear_height_m + 0.001);
    drone_body = addBody(compound, poseYaw(p0, radians(def.drone.start_yaw_deg)), v.mass_kg, {"drone", BodyKind::Drone},
                         btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
    drone_body->setMassProps(v.mass_kg, bt(v.inertia_kgm2));
    drone_body->updateInertiaTensor();
    drone_body->setActivationState(DISABLE_DEACTIVATION);  // vehicles never sleep
    drone_body->setDamping(0.0, 0.0);
    drone_body->setFriction(0.8);
    drone_body->setRestitution(0.1);
    drone_body->setSleepingThresholds(0.0, 0.0);
    drone.battery = batteryInitial(v.battery);
    readDrone();
  }

  // world_checks.cpp: each throws InputError naming the item and what is in the way.
  void checkStart();  // the vehicle's start pose overlaps nothing and lies inside the tunnel
  void checkPaths();  // people and forklifts walk through open space and around parked forklifts
  void checkProps();  // no prop reaches into the tunnel's lining
  void checkFans();   // every fan stands inside the tunnel
  // The first body on the segment a -> b that `accept` takes (staticHit: the fixed ones),
  // and the body a point lies inside.
  using Accept = std::function<bool(const btCollisionObject&)>;
  struct BodyHit {
    World::Hit hit;
    const btCollisionObject* body;
  };
  std::optional<BodyHit> firstHit(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Accept& accept) const;
  const btCollisionObject* containing(const Eigen::Vector3d& p, const Accept& accept);
  std::optional<World::Hit> staticHit(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
  double clearance(double max_m);
  bool isFixed(const btCollisionObject& o) const;

  void readDrone() {
    const btTransform& tr = drone_body->getCenterOfMassTransform();
    const btQuaternion q = tr.getRotation();
    drone.p_WB = eig(tr.getOrigin());
    drone.q_WB = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
    drone.v_WB = eig(drone_body->getLinearVelocity());
    drone.w_WB_B = drone.q_WB.conjugate() * eig(drone_body->getAngularVelocity());
  }

  void applyDroneForces() {
    const VehicleDef& v = def.drone.vehicle;
    const Eigen::Matrix3d R = drone.q_WB.toRotationMatrix();
    const Eigen::Vector3d wind_W = wind.airVelocity(drone.p_WB);
    const Eigen::Vector3d w_W = R * drone.w_WB_B;
    const double w_max = maxRotorSpeed(v, drone.battery.voltage_V);
    Eigen::Vector3d f_B = Eigen::Vector3d::Zero(), tau_B = Eigen::Vector3d::Zero();
    double shaft_W = 0.0;
    for (int i = 0; i < 4; ++i) {
      const double target = std::clamp(drone.command[i], 0.0, 1.0) * w_max;
      drone.omega_radps[i] = motorLagStep(lag, drone.omega_radps[i], target);
      const Eigen::Vector3d v_hub_W = drone.v_WB + w_W.cross(R * rotors[i].p_B) - wind_W;
      const RotorWrench rw = rotorWrench(rotor_model, rotors[i], drone.omega_radps[i], R.transpose() * v_hub_W);
      f_B += rw.f_B;
      tau_B += rw.tau_B;
      shaft_W += rw.shaft_power_W;
    }
    const Eigen::Vector3d v_air_B = R.transpose() * (drone.v_WB - wind_W);
    f_B -= 0.5 * kAirDensity * v.drag_area_m2.cwiseProduct(v_air_B.cwiseAbs()).cwiseProduct(v_air_B);
    drone_body->applyCentralForce(bt(R * f_B));
    drone_body->applyTorque(bt(R * tau_B));
    batteryStep(v.battery, drone.battery, shaft_W / v.motor_efficiency + v.battery.avionics_power_W, dt);
  }

  void scanContacts(double t) {
    for (auto& a : active) a.seen = false;
    const int n = dispatcher.getNumManifolds();
    for (int m = 0; m < n; ++m) {
      const btPersistentManifold* mf = dispatcher.getManifoldByIndexInternal(m);
      const btCollisionObject* a = mf->getBody0();
      const btCollisionObject* b = mf->getBody1();
      if (a != drone_body && b != drone_body) continue;
      const bool drone_is_a = a == drone_body;
      const btCollisionObject* other = drone_is_a ? b : a;
      double impulse = 0.0;
      int points = 0;
      Eigen::Vector3d normal = Eigen::Vector3d::Zero(), where = Eigen::Vector3d::Zero();
      for (int p = 0; p < mf->getNumContacts(); ++p) {
        const btManifoldPoint& pt = mf->getContactPoint(p);
        if (pt.getDistance() > 0.001) continue;
        impulse += pt.getAppliedImpulse();
        normal += eig(pt.m_normalWorldOnB) * (drone_is_a ? 1.0 : -1.0);  // from the other body to the drone
        where = eig(pt.getPositionWorldOnB());
        ++points;
      }
      if (points == 0) continue;
      const BodyInfo& info = infos[other->getUserIndex()];
      ContactKind kind = ContactKind::Wall;
      switch (info.kind) {
        case BodyKind::Tunnel:
        case BodyKind::Ground: {
          const double nz = normal.normalized().z();
          kind = nz > 0.7 ? ContactKind::Floor : nz < -0.7 ? ContactKind::Ceiling : ContactKind::Wall;
          break;
        }
        case BodyKind::Prop: kind = ContactKind::Prop; break;
        case BodyKind::Person: kind = ContactKind::Person; break;
        case BodyKind::Forklift: kind = ContactKind::Forklift; break;
        case BodyKind::Drone: break;
      }
      const int key = other->getUserIndex() * 8 + static_cast<int>(kind);
      ActiveContact* ac = nullptr;
      for (auto& x : active)
        if (x.key == key) ac = &x;
      bool was_collision = false;
      if (ac == nullptr) {
        ContactEvent ev;
        ev.other = info.name;
        ev.kind = kind;
        ev.t_start_s = t;
        ev.p_W = where;
        contacts.push_back(ev);
        active.push_back({key, contacts.size() - 1, true});
        ac = &active.back();
      }
      ac->seen = true;
      ContactEvent& ev = contacts[ac->event];
      if (ac->seen_before) was_collision = ev.isCollision();
      ac->seen_before = true;
      ev.peak_impulse_Ns = std::max(ev.peak_impulse_Ns, impulse);
      if (ev.peak_impulse_Ns > def.drone.vehicle.crash_impulse_Ns && !ev.crash) {
        ev.crash = true;
        crashed = true;
      }
      if (ev.isCollision() && !was_collision) ++collisions;
    }
    for (std::size_t i = 0; i < active.size();) {
      if (!active[i].seen) {
        contacts[active[i].event].t_end_s = t;
        active[i] = active.back();
        active.pop_back();
      } else {
        ++i;
      }
    }
  }

  void checkHealth(double t) {
    std::ostringstream s;
    const double speed = drone.v_WB.norm();
    if (!drone.p_WB.allFinite() || !drone.v_WB.allFinite() || !drone.w_WB_B.allFinite() ||
        !drone.q_WB.coeffs().allFinite()) {
      s << "numerical blow-up: non-finite vehicle state at t=" << t << " s";
    } else if (speed > def.max_speed_mps) {
      s << "numerical blow-up: speed " << speed << " m/s exceeds " << def.max_speed_mps << " m/s at t=" << t << " s";
    } else if (drone.w_WB_B.norm() > 200.0) {
      s << "numerical blow-up: body rate " << drone.w_WB_B.norm() << " rad/s at t=" << t << " s";
    } else if (drone.p_WB.norm() > def.world_radius_m) {
      s << "the vehicle left the world (" << drone.p_WB.norm() << " m from the origin) at t=" << t << " s";
    } else {
      return;
    }
    failure = s.str();
  }
};

}  // namespace adit
