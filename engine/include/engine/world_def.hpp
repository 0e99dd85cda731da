#pragma once
// Everything a world is built from. Plain data with defaults; the Lua layer fills it in,
// C++ tests build it directly.
#include <optional>
#include <string>
#include <vector>

#include "engine/actors.hpp"
#include "engine/tunnel.hpp"
#include "engine/vehicle_def.hpp"
#include "engine/wind.hpp"

namespace adit {

enum class PropShape { Box, Cylinder, Mesh };

struct PropDef {
  std::string name = "prop";
  PropShape shape = PropShape::Box;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // box/cylinder: centre of the base; mesh: origin
  double yaw_deg = 0.0;
  Eigen::Vector3d size_m = Eigen::Vector3d(1, 1, 1);  // box: full extents
  double radius_m = 0.5, height_m = 1.0;              // cylinder (vertical)
  std::string mesh_file;                              // mesh
  MeshFrame mesh_frame;  // mesh: up axis, scale, roll and pitch (yaw is yaw_deg)
  std::string material = "steel";
};

// Throws InputError naming path.key ("prop[3].size") for a prop that cannot be built.
void validateProp(const PropDef& p, const std::string& path);

struct DroneDef {
  VehicleDef vehicle;
  Eigen::Vector3d start_W = Eigen::Vector3d(0, 0, 0);  // ground point under the vehicle
  double start_yaw_deg = 0.0;
};

// Meshes the renderer draws actors with; empty: simple boxes and cylinders.
struct AppearanceDef {
  std::string person_mesh, forklift_mesh, drone_mesh, fan_mesh;
};

struct WorldDef {
  // How many of each a world may hold: far beyond a construction site, and each is a body
  // (or a jet) the physics steps every tick, so no scenario loop can exhaust memory.
  static constexpr std::size_t kMaxProps = 10000, kMaxPersons = 1000, kMaxForklifts = 1000, kMaxFans = 100;
  double physics_rate_hz = 1000.0;
  AppearanceDef appearance;
  std::optional<TunnelDef> tunnel;
  bool ground_plane = true;  // an infinite floor at z = 0 (open space); off inside tunnels
  std::vector<PropDef> props;
  std::vector<PersonDef> persons;
  std::vector<ForkliftDef> forklifts;
  std::vector<FanDef> fans;
  DroneDef drone;
  double max_speed_mps = 40.0;  // beyond this the run is a numerical blow-up
  double world_radius_m = 2000.0;
};

// The world's own checks (physics rate, vehicle) and every prop's, person's, forklift's and
// fan's validate(). World's constructor calls it.
void validateWorld(const WorldDef& def);
// 100..20000 Hz, a whole number of microseconds per step (key names it in the message).
void validatePhysicsRate(double rate_hz, const std::string& key);
// Refuses the n-th of `what` ("person") past limit; the loader calls it as each is declared.
void validateCount(std::size_t n, std::size_t limit, const std::string& what);

}  // namespace adit
