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
  bool wait_for_start = false;  // stands at its first point until a scenario event starts it
};

// An actor's own clock: its path time runs only while it is started. Scenario events start
// and stop it; a path is a pure function of this time.
struct ActorClock {
  bool running = true;
  double tau0_s = 0.0, t_resume_s = 0.0;
  double at(double t_s) const { return running ? tau0_s + (t_s - t_resume_s) : tau0_s; }
  void start(double t_s) {
    if (!running) running = true, t_resume_s = t_s;
  }
  void stop(double t_s) {
    if (running) tau0_s = at(t_s), running = false;
  }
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
  PathDef path;  // empty: parked
  Eigen::Vector3d size_m = Eigen::Vector3d(2.5, 1.2, 2.1);
};

struct ActorPose {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // ground point under the actor
  double yaw_rad = 0.0;
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
};

// Throw InputError naming path.key ("person[2].radius") for values an actor cannot have.
// World's constructor calls them; so does the scenario loader.
void validatePath(const PathDef& p, const std::string& path);
void validatePerson(const PersonDef& p, const std::string& path);
void validateForklift(const ForkliftDef& f, const std::string& path);

// Where an actor is at time t on its path (pure function of t).
ActorPose poseOnPath(const PathDef& path, double t_s);
double pathLength(const PathDef& path);  // closed for Loop

}  // namespace adit
