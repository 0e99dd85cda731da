#pragma once
// People and forklifts: kinematic bodies that follow polyline paths. They do not stop for
// the drone.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace adit {

enum class PathMode { Loop, BackAndForth, Once };

struct PathDef {
  std::vector<Eigen::Vector3d> points;  // z is the ground height under the actor
  double speed_mps = 1.2;
  PathMode mode = PathMode::Loop;
  double start_delay_s = 0.0;
};

struct PersonDef {
  std::string name = "person";
  PathDef path;
  double radius_m = 0.25;
  double height_m = 1.75;
};

struct ForkliftDef {
  std::string name = "forklift";
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // parked position (ground point), if no path
  double yaw_deg = 0.0;
  PathDef path;                                      // empty: parked
  Eigen::Vector3d size_m = Eigen::Vector3d(2.5, 1.2, 2.1);
};

struct ActorPose {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // ground point under the actor
  double yaw_rad = 0.0;
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
};

// Where an actor is at time t on its path (pure function of t).
ActorPose poseOnPath(const PathDef& path, double t_s);
double pathLength(const PathDef& path);  // closed for Loop

}  // namespace adit
