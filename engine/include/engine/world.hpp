#pragma once
// The Bullet world: one quadrotor, static tunnel chunks and props, kinematic actors, wind.
// Stepped explicitly, one fixed step per call.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/battery.hpp"
#include "engine/world_def.hpp"

namespace adit {

enum class ContactKind { Wall, Floor, Ceiling, Prop, Person, Forklift };
const char* contactKindName(ContactKind k);

// One contact episode: from first touch until the bodies separate.
struct ContactEvent {
  std::string other;
  ContactKind kind = ContactKind::Wall;
  double t_start_s = 0.0, t_end_s = -1.0;         // t_end < 0: still touching
  double peak_impulse_Ns = 0.0;                   // largest summed impulse in one step
  bool crash = false;                             // peak above the vehicle's crash threshold
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // first contact point
  // A collision is any contact but the floor's (the vehicle stands on it at take-off and
  // landing), however soft: a touch of a wall or the ceiling counts. crash says whether it
  // was also hard (no_crash() judges that).
  bool isCollision() const { return crash || kind != ContactKind::Floor; }
};

struct DroneState {
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_WB_B = Eigen::Vector3d::Zero();
  std::array<double, 4> omega_radps{};
  std::array<double, 4> command{};
  BatteryState battery;
  Eigen::Isometry3d T_WB() const {  // pose of the body in the world
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translate(p_WB);
    T.rotate(q_WB);
    return T;
  }
};

class World {
 public:
  World(const WorldDef& def, std::uint64_t seed);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  void setMotorCommand(const std::array<double, 4>& u);  // normalised throttle, 0..1
  void step();  // one physics tick; throws std::logic_error if Bullet did not step exactly once

  std::uint64_t tick() const;
  std::uint32_t dtMicros() const;
  double time_s() const;
  const WorldDef& def() const;
  const DroneState& drone() const;
  Eigen::Vector3d airVelocityAt(const Eigen::Vector3d& p_W) const;

  const std::vector<ContactEvent>& contacts() const;
  int collisionCount() const;
  bool crashed() const;
  // Non-empty when the state blew up (NaN, runaway speed, left the world): the run must end.
  const std::string& failure() const;

  std::size_t personCount() const;
  ActorPose personPose(std::size_t i) const;
  ActorPose forkliftPose(std::size_t i) const;
  double separationToPeople() const;  // drone centre to the nearest person's capsule surface
  // The smallest distance (m) from the drone's collision shape to anything a touch of which
  // is a collision (walls, ceiling, props, people, forklifts; not the floor under it), at most
  // max_m; negative while they overlap. Changes nothing in the world.
  double clearance(double max_m) const;
  // Bounds for how fast clearance can shrink: the drone's reach (CoM to the farthest point
  // of its collision shape, m) and the fastest an obstacle point moves (m/s; infinite while a
  // forklift drives, since its box turns at once at each corner of its path).
  double droneReach_m() const;
  double obstacleSpeedBound_mps() const;

  // Scenario events (from the mission script; the autonomy never calls these). A started
  // actor's path clock runs, a stopped one stands where it is. False: no such name.
  bool startActor(const std::string& name);
  bool stopActor(const std::string& name);
  // on: switch on (true) or off (false) now; speed_mps: new centreline speed (NaN: keep).
  bool setFan(const std::string& name, bool on, double speed_mps);

  // The first static obstacle (tunnel, prop, ground) on the segment a -> b, if any.
  struct Hit {
    Eigen::Vector3d p_W;
    std::string name;
  };
  std::optional<Hit> firstStaticHit(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;

  std::uint64_t stateHash() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adit
