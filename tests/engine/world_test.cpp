#include "engine/world.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "../support/refusal.hpp"
#include "engine/errors.hpp"
#include "engine/rng.hpp"
#include "engine/rotor.hpp"
#include "engine/tunnel.hpp"
#include "../support/temp_file.hpp"

using namespace adit;

namespace {

WorldDef airborne(double z = 20.0) {
  WorldDef w;
  w.ground_plane = false;
  w.drone.start_W = Eigen::Vector3d(0, 0, z);
  return w;
}

// Throttle that makes one rotor give thrust_N at the world's current battery voltage.
double throttleFor(const World& w, double thrust_N) {
  const VehicleDef& v = w.def().drone.vehicle;
  return std::sqrt(thrust_N / thrustCoefficient(v)) / maxRotorSpeed(v, w.drone().battery.voltage_V);
}

}  // namespace

TEST(World, StepsExactlyOnceAtTheFixedRate) {
  World w(airborne(), 1);
  for (int i = 0; i < 1000; ++i) w.step();
  EXPECT_EQ(w.tick(), 1000u);
  EXPECT_EQ(w.dtMicros(), 1000u);
  EXPECT_DOUBLE_EQ(w.time_s(), 1.0);
}

TEST(World, FreeFallAcceleratesAtG) {
  WorldDef d = airborne(100.0);
  d.drone.vehicle.drag_area_m2.setZero();
  World w(d, 1);
  const double z0 = w.drone().p_WB.z();
  for (int i = 0; i < 500; ++i) w.step();
  const double t = 0.5;
  EXPECT_NEAR(w.drone().v_WB.z(), -kStandardGravity * t, 1e-9);
  EXPECT_NEAR(w.drone().p_WB.z(), z0 - 0.5 * kStandardGravity * t * t, 5e-3);  // symplectic Euler, dt = 1 ms
  EXPECT_NEAR(w.drone().v_WB.head<2>().norm(), 0.0, 1e-12);
}

TEST(World, BodyDragSlowsAFall) {
  World with(airborne(100.0), 1);
  WorldDef d = airborne(100.0);
  d.drone.vehicle.drag_area_m2.setZero();
  World without(d, 1);
  for (int i = 0; i < 2000; ++i) with.step(), without.step();
  EXPECT_GT(with.drone().v_WB.z(), without.drone().v_WB.z() + 0.5);
}

TEST(World, HoverThrustEqualsWeight) {
  WorldDef d = airborne();
  d.drone.vehicle.drag_area_m2.setZero();
  d.drone.vehicle.rotor_drag_coefficient = 0.0;
  d.drone.vehicle.prop_pitch_m = 1e6;  // no inflow loss
  World w(d, 1);
  const double per_rotor = d.drone.vehicle.mass_kg * kStandardGravity / 4.0;
  auto step = [&] {
    const double u = throttleFor(w, per_rotor);
    w.setMotorCommand({u, u, u, u});
    w.step();
  };
  for (int i = 0; i < 1000; ++i) step();  // motors spin up
  const double v1 = w.drone().v_WB.z();
  for (int i = 0; i < 1000; ++i) step();
  EXPECT_NEAR(w.drone().v_WB.z(), v1, 2e-3);  // no vertical acceleration
  const double kf = thrustCoefficient(d.drone.vehicle);
  double thrust = 0;
  for (double o : w.drone().omega_radps) thrust += kf * o * o;
  EXPECT_NEAR(thrust, d.drone.vehicle.mass_kg * kStandardGravity, 1e-3);
  EXPECT_NEAR(w.drone().w_WB_B.norm(), 0.0, 1e-6);
}

TEST(World, FasterCounterClockwiseMotorsYawTheBodyClockwise) {
  World w(airborne(), 1);
  for (int i = 0; i < 300; ++i) {
    w.setMotorCommand({0.7, 0.7, 0.5, 0.5});  // motors 0 and 1 spin counter-clockwise
    w.step();
  }
  EXPECT_LT(w.drone().w_WB_B.z(), -0.5);
  EXPECT_NEAR(w.drone().w_WB_B.x(), 0.0, 1e-6);
}

TEST(World, BatteryDrainsUnderThrottle) {
  World w(airborne(), 1);
  const double v0 = w.drone().battery.voltage_V;
  for (int i = 0; i < 1000; ++i) {
    w.setMotorCommand({0.6, 0.6, 0.6, 0.6});
    w.step();
  }
  EXPECT_GT(w.drone().battery.current_A, 10.0);
  EXPECT_LT(w.drone().battery.voltage_V, v0);
  EXPECT_LT(w.drone().battery.soc, 1.0);
}

TEST(World, RestingOnTheFloorIsAFloorContactNotACollision) {
  WorldDef d;
  World w(d, 1);
  for (int i = 0; i < 500; ++i) w.step();
  ASSERT_FALSE(w.contacts().empty());
  EXPECT_EQ(w.contacts()[0].kind, ContactKind::Floor);
  EXPECT_EQ(w.collisionCount(), 0);
  EXPECT_NEAR(w.drone().p_WB.z(), d.drone.vehicle.gear_height_m, 5e-3);
}

TEST(World, GuardRingTouchingAnObstacleIsAContact) {
  // A small block under the front-right guard ring only, away from the frame and the skids.
  WorldDef d;
  d.ground_plane = false;
  const VehicleDef& v = d.drone.vehicle;
  const Eigen::Vector3d hub = rotorLayout(v)[0].p_B;
  PropDef block;
  block.name = "block";
  block.size_m = Eigen::Vector3d(0.03, 0.03, 0.3);
  block.p_W = Eigen::Vector3d(hub.x() + 0.05, hub.y() - 0.05, 0.0);
  d.props.push_back(block);
  d.drone.start_W = Eigen::Vector3d(0, 0, 0.35);
  World w(d, 1);
  for (int i = 0; i < 400 && w.contacts().empty(); ++i) w.step();
  ASSERT_FALSE(w.contacts().empty());
  const ContactEvent& c = w.contacts()[0];
  EXPECT_EQ(c.other, "block");
  EXPECT_EQ(c.kind, ContactKind::Prop);
  const Eigen::Vector2d offset = (c.p_W - w.drone().p_WB).head<2>();
  EXPECT_GT(offset.norm(), 0.5 * v.frame_size_m.head<2>().norm());  // outside the frame: the ring
  EXPECT_GT(c.p_W.z(), w.drone().p_WB.z());                         // the rings are above the centre of mass
}

TEST(World, MeshPropIsACollisionBody) {
  const std::string path = test::tempFile("deck.obj", "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3 4\n");
  WorldDef d;
  d.ground_plane = false;
  PropDef deck;
  deck.name = "deck";
  deck.shape = PropShape::Mesh;
  deck.mesh_file = path;
  deck.mesh_frame.scale = Eigen::Vector3d(2, 2, 1);
  deck.p_W = Eigen::Vector3d(0, 0, 0.5);
  d.props.push_back(deck);
  d.drone.start_W = Eigen::Vector3d(0, 0, 0.55);
  World w(d, 1);
  for (int i = 0; i < 1000; ++i) w.step();
  ASSERT_FALSE(w.contacts().empty());
  EXPECT_EQ(w.contacts()[0].other, "deck");
  EXPECT_NEAR(w.drone().p_WB.z(), 0.5 + d.drone.vehicle.gear_height_m, 5e-3);  // resting on the mesh
}

TEST(World, HardImpactIsACrash) {
  WorldDef d;  // falls 2 m onto the floor: ~6 m/s
  d.drone.start_W = Eigen::Vector3d(0, 0, 2.0);
  World w(d, 1);
  for (int i = 0; i < 1000 && !w.crashed(); ++i) w.step();
  EXPECT_TRUE(w.crashed());
  EXPECT_EQ(w.collisionCount(), 1);
  EXPECT_GT(w.contacts()[0].peak_impulse_Ns, d.drone.vehicle.crash_impulse_Ns);
}

TEST(World, StartInsideAnObstacleIsRefused) {
  WorldDef d;
  PropDef box;
  box.name = "crate";
  box.p_W = Eigen::Vector3d(0, 0, 0);
  d.props.push_back(box);
  try {
    World w(d, 1);
    FAIL() << "a start inside a crate was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("crate"), std::string::npos) << e.what();
  }
}

TEST(World, RunawaySpeedIsReportedAsABlowUp) {
  WorldDef d = airborne();
  d.max_speed_mps = 1.0;
  World w(d, 1);
  for (int i = 0; i < 200 && w.failure().empty(); ++i) w.step();
  EXPECT_NE(w.failure().find("blow-up"), std::string::npos) << w.failure();
}

TEST(World, PersonWalkingThroughTheDroneIsACollision) {
  WorldDef d;  // drone parked on the floor, a worker walks straight through it
  PersonDef p;
  p.path.points = {Eigen::Vector3d(0, -3, 0), Eigen::Vector3d(0, 3, 0)};
  p.path.mode = PathMode::Once;
  d.persons.push_back(p);
  World w(d, 1);
  for (int i = 0; i < 4000; ++i) w.step();
  EXPECT_GE(w.collisionCount(), 1);
  bool person = false;
  for (const auto& c : w.contacts()) person = person || c.kind == ContactKind::Person;
  EXPECT_TRUE(person);
}

TEST(World, SeparationToPeopleIsMeasuredToTheCapsuleSurface) {
  WorldDef d = airborne(1.0);
  PersonDef p;
  p.path.points = {Eigen::Vector3d(3, 0, 0)};
  d.persons.push_back(p);
  World w(d, 1);
  EXPECT_NEAR(w.separationToPeople(), 3.0 - p.radius_m, 1e-9);
}

TEST(World, SameSeedGivesTheSameStateHashAndAnotherSeedDoesNot) {
  WorldDef d = airborne(5.0);
  FanDef f;
  f.p_W = Eigen::Vector3d(-2, 0, 5);
  d.fans.push_back(f);
  auto run = [&](std::uint64_t seed) {
    World w(d, seed);
    for (int i = 0; i < 2000; ++i) {
      w.setMotorCommand({0.55, 0.55, 0.55, 0.55});
      w.step();
    }
    return w.stateHash();
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));
}

TEST(World, ScenarioEventsStartAndStopActorsOnTheirOwnClock) {
  WorldDef d = airborne();
  PersonDef p;
  p.name = "worker";
  p.path.points = {Eigen::Vector3d(10, 0, 0), Eigen::Vector3d(30, 0, 0)};
  p.path.speed_mps = 1.0;
  p.path.mode = PathMode::Once;
  p.path.wait_for_start = true;
  d.persons.push_back(p);
  World w(d, 1);
  for (int i = 0; i < 2000; ++i) w.step();  // 2 s: it waits at its first point
  EXPECT_NEAR(w.personPose(0).p_W.x(), 10.0, 1e-12);
  EXPECT_EQ(w.personPose(0).v_W.norm(), 0.0);
  EXPECT_TRUE(w.startActor("worker"));
  for (int i = 0; i < 3000; ++i) w.step();  // walks 3 m
  EXPECT_NEAR(w.personPose(0).p_W.x(), 13.0, 1e-6);
  EXPECT_TRUE(w.stopActor("worker"));
  for (int i = 0; i < 1000; ++i) w.step();  // stands where it stopped
  EXPECT_NEAR(w.personPose(0).p_W.x(), 13.0, 1e-6);
  EXPECT_EQ(w.personPose(0).v_W.norm(), 0.0);
  EXPECT_TRUE(w.startActor("worker"));
  for (int i = 0; i < 1000; ++i) w.step();  // and goes on from there
  EXPECT_NEAR(w.personPose(0).p_W.x(), 14.0, 1e-6);
  EXPECT_FALSE(w.startActor("nobody"));
}

TEST(World, ScenarioEventsSwitchFansAndChangeTheirSpeed) {
  WorldDef d = airborne();
  FanDef f;
  f.name = "vent";
  f.p_W = Eigen::Vector3d(-3, 0, 20);
  f.dir_W = Eigen::Vector3d::UnitX();
  f.turbulence_intensity = 0.0;
  f.on_at_s = std::numeric_limits<double>::infinity();
  d.fans.push_back(f);
  World w(d, 1);
  w.step();
  const Eigen::Vector3d at(0, 0, 20);
  EXPECT_EQ(w.airVelocityAt(at).norm(), 0.0);
  EXPECT_TRUE(w.setFan("vent", true, std::numeric_limits<double>::quiet_NaN()));
  w.step();
  const double v1 = w.airVelocityAt(at).x();
  EXPECT_GT(v1, 1.0);
  EXPECT_TRUE(w.setFan("vent", true, 2.0 * f.speed_mps));
  w.step();
  EXPECT_NEAR(w.airVelocityAt(at).x(), 2.0 * v1, 1e-9);
  EXPECT_TRUE(w.setFan("vent", false, std::numeric_limits<double>::quiet_NaN()));
  w.step();
  EXPECT_EQ(w.airVelocityAt(at).norm(), 0.0);
  EXPECT_FALSE(w.setFan("nope", true, 1.0));
}

namespace {

WorldDef tunnelWorld() {
  WorldDef d;
  d.ground_plane = false;
  TunnelDef t;
  t.profile.kind = ProfileKind::Rectangle;
  t.profile.width_m = 4.0;
  t.profile.height_m = 3.0;
  t.segments = {SegmentDef{SegmentKind::Straight, 20.0}};
  d.tunnel = t;
  d.drone.start_W = Eigen::Vector3d(2, 0, 0);
  return d;
}

// Why building d is refused (the test fails when it is not).
std::string refusal(const WorldDef& d) {
  return adit::test::refusal([&] { World w(d, 1); });
}

}  // namespace

TEST(World, StartInTheRockAndPathsThroughWallsAreRefused) {
  WorldDef d = tunnelWorld();
  d.drone.start_W = Eigen::Vector3d(5, 0, 0);
  EXPECT_NO_THROW(World(d, 1));
  d.drone.start_W = Eigen::Vector3d(5, 2.5, 0);  // beyond the side wall
  try {
    World w(d, 1);
    FAIL() << "started in the rock";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is not inside the tunnel"), std::string::npos) << e.what();
  }
  d.drone.start_W = Eigen::Vector3d(5, 0, 0);
  PropDef wall;
  wall.name = "pillar";
  wall.p_W = Eigen::Vector3d(10, 0, 0);
  wall.size_m = Eigen::Vector3d(0.5, 3.9, 2.5);
  d.props.push_back(wall);
  PersonDef p;
  p.path.points = {Eigen::Vector3d(8, 0, 0), Eigen::Vector3d(12, 0, 0)};
  d.persons.push_back(p);
  try {
    World w(d, 1);
    FAIL() << "walked through a pillar";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("passes through 'pillar'"), std::string::npos) << e.what();
  }
  World w2(WorldDef{}, 1);
  EXPECT_FALSE(w2.firstStaticHit(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(5, 0, 1)).has_value());
  ASSERT_TRUE(w2.firstStaticHit(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -1)).has_value());  // the ground
}

// Issue 15 item 21: what building the world can tell before any flight.
TEST(World, PropsInTheRockFansInTheRockAndPathsThroughParkedForkliftsAreRefused) {
  WorldDef d = tunnelWorld();
  PropDef crate;
  crate.name = "crate";
  crate.p_W = Eigen::Vector3d(10, 1.4, 0);  // 0.1 m from the wall: fine
  crate.size_m = Eigen::Vector3d(1, 1, 1);
  d.props.push_back(crate);
  EXPECT_NO_THROW(World(d, 1));
  d.props[0].p_W.y() = 1.8;  // 0.3 m into it
  EXPECT_NE(refusal(d).find("prop[1] 'crate' reaches 0.30 m into the tunnel's lining"), std::string::npos)
      << refusal(d);
  d.props.clear();

  FanDef fan;
  fan.name = "blower";
  fan.p_W = Eigen::Vector3d(-3, 0, 1);  // in front of the portal, blowing in: fine
  d.fans.push_back(fan);
  EXPECT_NO_THROW(World(d, 1));
  d.fans[0].p_W = Eigen::Vector3d(10, 3, 1);  // in the rock
  EXPECT_NE(refusal(d).find("fan[1] 'blower' at (10.00, 3.00, 1.00) is not inside the tunnel"), std::string::npos)
      << refusal(d);
  d.fans.clear();

  ForkliftDef parked;
  parked.name = "parked";
  parked.p_W = Eigen::Vector3d(10, -1.2, 0);
  d.forklifts.push_back(parked);
  PersonDef p;
  p.path.points = {Eigen::Vector3d(6, 1.2, 0), Eigen::Vector3d(14, 1.2, 0)};  // beside it
  d.persons.push_back(p);
  EXPECT_NO_THROW(World(d, 1));
  d.persons[0].path.points = {Eigen::Vector3d(6, -1.0, 0), Eigen::Vector3d(14, -1.0, 0)};  // through it
  EXPECT_NE(refusal(d).find("passes through the parked forklift 'parked'"), std::string::npos) << refusal(d);
  // A ray from inside a box never hits it: a path that starts inside is found by the point.
  d.persons[0].path.points = {Eigen::Vector3d(10, -1.2, 0), Eigen::Vector3d(14, -1.2, 0)};
  EXPECT_NE(refusal(d).find("path[1] (10.00, -1.20) is inside the parked forklift 'parked'"), std::string::npos)
      << refusal(d);
  // A forklift that drives is somewhere else by the time anyone gets there: not refused.
  d.forklifts[0].path.points = {Eigen::Vector3d(10, -1.2, 0), Eigen::Vector3d(18, -1.2, 0)};
  EXPECT_NO_THROW(World(d, 1));
}

// The people and forklifts are not the static world: a line through where one stands is
// not a wall (Bullet flags them static, mass 0; the check goes by kind).
TEST(World, AStaticHitIgnoresPeopleAndForklifts) {
  WorldDef d = tunnelWorld();
  PersonDef p;
  p.path.points = {Eigen::Vector3d(8, 0, 0), Eigen::Vector3d(12, 0, 0)};
  d.persons.push_back(p);
  ForkliftDef f;
  f.p_W = Eigen::Vector3d(15, 0, 0);
  d.forklifts.push_back(f);
  World w(d, 1);
  w.step();
  EXPECT_FALSE(w.firstStaticHit(Eigen::Vector3d(3, 0, 1), Eigen::Vector3d(18, 0, 1)).has_value());
  EXPECT_TRUE(w.firstStaticHit(Eigen::Vector3d(3, 0, 1), Eigen::Vector3d(3, 5, 1)).has_value());  // the wall
}

TEST(World, ASideGalleryOpensTheWallAndLeavesNoGapIntoTheRock) {
  WorldDef d;
  d.ground_plane = false;
  TunnelDef t;
  t.profile.kind = ProfileKind::Horseshoe;
  t.profile.width_m = 4.0;
  t.profile.height_m = 4.5;
  t.segments = {SegmentDef{SegmentKind::Straight, 20.0}};
  GalleryDef g;
  g.at_m = 10.0;
  g.side = 1;
  g.length_m = 6.0;
  g.width_m = 3.0;
  g.height_m = 2.5;
  t.galleries.push_back(g);
  d.tunnel = t;
  d.drone.start_W = Eigen::Vector3d(2, 0, 0);
  World w(d, 1);
  auto hitY = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const auto h = w.firstStaticHit(a, b);
    return h ? h->p_W.y() : std::numeric_limits<double>::infinity();
  };
  EXPECT_NEAR(hitY({10, 0, 1}, {10, 20, 1}), 8.0, 1e-6);       // through the opening to the gallery's end face
  EXPECT_NEAR(hitY({10, 0, 1}, {10, -20, 1}), -2.0, 1e-6);     // the other wall is whole
  EXPECT_NEAR(hitY({8, 0, 1}, {8, 20, 1}), 2.0, 1e-6);         // beside the opening
  EXPECT_NEAR(hitY({10, 0, 2.8}, {10, 20, 2.8}), 1.97, 0.03);  // above it the main arch stays
  const auto up = w.firstStaticHit({10, 5, 1}, {10, 5, 10});   // the gallery's own ceiling
  ASSERT_TRUE(up.has_value());
  EXPECT_NEAR(up->p_W.z(), 2.5, 1e-6);
  // Rays from around the junction in every direction end on a surface: no gap into the rock.
  Rng rng(3);
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d a(rng.uniform(8.7, 11.3), rng.uniform(1.0, 3.0), rng.uniform(0.2, 2.3));
    const Eigen::Vector3d dir = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
    EXPECT_TRUE(w.firstStaticHit(a, a + 40.0 * dir).has_value()) << "escaped from " << a.transpose();
  }
  const TunnelMesh m = buildTunnel(t);
  EXPECT_TRUE(insideTunnel(t, m, {10, 5, 0.1}));   // in the gallery
  EXPECT_FALSE(insideTunnel(t, m, {12, 5, 0.1}));  // beside it, in the rock
  t.galleries[0].height_m = 3.0;                   // above the horseshoe's vertical wall (2.5 m)
  EXPECT_THROW(buildTunnel(t), InputError);
}

TEST(World, AParkedForkliftDrivesAwayWhenStarted) {
  WorldDef d = airborne();
  ForkliftDef f;
  f.name = "loader";
  f.path.points = {Eigen::Vector3d(5, 0, 0), Eigen::Vector3d(15, 0, 0)};
  f.path.speed_mps = 2.0;
  f.path.mode = PathMode::Once;
  f.path.wait_for_start = true;
  d.forklifts.push_back(f);
  World w(d, 1);
  for (int i = 0; i < 1000; ++i) w.step();
  EXPECT_NEAR(w.forkliftPose(0).p_W.x(), 5.0, 1e-12);
  EXPECT_TRUE(w.startActor("loader"));
  for (int i = 0; i < 2000; ++i) w.step();
  EXPECT_NEAR(w.forkliftPose(0).p_W.x(), 9.0, 1e-6);
}
