#pragma once
// The tunnel-inspection planner of DESIGN.md section 1: a finite-state machine over the
// onboard map (Init, Forward, AfterInfoGatherForward, PreInspection, Inspection, Backward,
// AfterInfoGatherBackward, Stop) that ticks at 30 Hz and hands setpoints to the flight
// controller through a PathFollower. Tracked people are moving obstacles: it holds, backs
// away and resumes. Every decision is a function of the estimate, the map and the tracks,
// with iteration budgets only, so a run is reproducible.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "autonomy/map_align.hpp"
#include "autonomy/map_checker.hpp"
#include "autonomy/path_follower.hpp"
#include "autonomy/people_tracker.hpp"
#include "autonomy/planner_def.hpp"
#include "autonomy/sensor_frame.hpp"
#include "autonomy/state_estimate.hpp"

namespace octomap {
class OcTree;
}

namespace adit::autonomy {

enum class PlannerState {
  Init,
  Forward,
  AfterInfoGatherForward,
  PreInspection,
  Inspection,
  Backward,
  AfterInfoGatherBackward,
  Stop
};
const char* plannerStateName(PlannerState s);

struct PlannerStats {
  int ticks = 0;
  std::vector<double> tick_s;  // wall time per tick (reports only)
  int rrt_calls = 0, rrt_failures = 0;
  std::vector<double> rrt_solve_s;
  double rrt_raw_length_m = 0.0, rrt_cleaned_length_m = 0.0;
  int replans = 0;             // the map blocked the path being flown: planned anew
  int replans_after_hold = 0;  // a new leg from where a person hold ended (same state)
  int person_holds = 0, person_retreats = 0;
  int zigzag_waypoints = 0, zigzag_skipped = 0;
  double zigzag_walkway_clip_m = 0.0;  // how far row ends moved, in and toward the face, to keep off walkways
  int zigzag_looks = 0;                // turns at row ends toward the face's edge
  int look_behinds = 0;                // looks behind before a leg (PlannerDef::look_behind_s)
  double face_distance_m = 0.0;                                      // from where PreInspection started
  double face_width_m = 0.0, face_bottom_m = 0.0, face_top_m = 0.0;  // extent found in the map
  int zigzag_rows = 0;
  bool relocalised = false;
  Eigen::Vector3d relocalisation_m = Eigen::Vector3d::Zero();  // the last hover point's offset from home
  int relocalisation_fixes = 0;                                // depth frames aligned at home
  // The last fix: points seen, their rms distance to the start map's surfaces before and after
  // the fit, and the along error from where its side's wall begins (NaN: not seen).
  int relocalisation_points = 0;
  double relocalisation_rms_before_m = 0.0, relocalisation_rms_after_m = 0.0;
  double relocalisation_portal_m = std::numeric_limits<double>::quiet_NaN();
  std::string stop_reason;
};

// The planner's probes of the map (inspection_face.cpp), pure, exposed for tests.
// The first occupied voxel along a ray from `from`, probed 0.5 m across (far walls are mapped
// by sparse rays, with holes between them): its distance, -1 when none within max_m; hit_W,
// when given, is set to the voxel's centre.
double firstHitWide(const octomap::OcTree& map, const Eigen::Vector3d& from, const Eigen::Vector3d& dir, double max_m,
                    Eigen::Vector3d* hit_W = nullptr);
// The yaw of the way into the surface ahead of p0, square to it (a face the last legs may
// have crossed at an angle); `guess` where the map does not show a straight surface there.
double faceNormal(const octomap::OcTree& map, const Eigen::Vector3d& p0, double guess);
// The same fit, empty where the map does not show a straight surface there.
std::optional<double> surfaceNormal(const octomap::OcTree& map, const Eigen::Vector3d& p0, double guess);
// The way along the tunnel at p0, from the side walls' lines (each fitted as the face is,
// looking across); empty where neither wall is straight within 30 degrees of `guess` (a hall).
std::optional<double> tunnelAxis(const octomap::OcTree& map, const Eigen::Vector3d& p0, double guess);

class InspectionPlanner {
 public:
  // seed: the run's Stream::Planner seed; RRT call n plans with its child n.
  InspectionPlanner(const PlannerDef& def, std::shared_ptr<const octomap::OcTree> map, std::uint64_t seed);
  ~InspectionPlanner();
  // Starts the mission from the current estimate: the start is below the vehicle.
  void begin(std::uint64_t t_us, const StateEstimate& x, const Eigen::Vector3d& start_W);
  // Called every control tick; the FSM steps at def.tick_hz with the tracker's confirmed
  // people. map_version changes whenever the map did.
  Setpoint update(std::uint64_t t_us, const StateEstimate& x, const PeopleTracker& people, int map_version);
  PlannerState state() const { return state_; }
  bool finished() const { return finished_; }
  // One entry per visit: entering the state it is already in (a replan) adds none.
  const std::vector<PlannerState>& statesEntered() const { return entered_; }
  // The latest depth frame at the estimate it was taken with. Back home, the planner aligns
  // frames that see the portal with the map it built at the start (before VIO drift grew)
  // and corrects where it lands: the "localization" of their Formula 3.
  void observeDepth(const DepthImage& depth, const StateEstimate& x);
  // Whether observeDepth() will use the next frame (only while it looks at the walls' start:
  // in Init and back home).
  bool wantsDepth() const { return want_depth_; }
  const PlannerStats& stats() const { return stats_; }
  const MapChecker& checker() const { return *checker_; }
  double distanceFlown() const { return follower_.distanceFlown(); }
  // The path being flown, from the carrot on (empty when not flying one): for viewers.
  std::vector<Eigen::Vector3d> remainingPath() const { return follower_.remaining(); }
  // The zigzag waypoints planned over the dead-end face (empty before PreInspection).
  const std::vector<Eigen::Vector3d>& zigzag() const { return zigzag_; }

 private:
  void enter(PlannerState s, const StateEstimate& x);
  void step(const StateEstimate& x, int map_version);
  bool replanIfBlocked(const StateEstimate& x, int map_version);
  void afterGatherForward(const StateEstimate& x);
  void stopAtHome();
  void relocalise(int side);
  bool survey(const std::vector<double>& yaws, const std::function<void(int)>& use);
  void recordWallStart(int side);
  // The way into the tunnel at the start, horizontal.
  Eigen::Vector3d alongHome() const { return {std::cos(start_heading_), std::sin(start_heading_), 0.0}; }
  bool planForward(const StateEstimate& x, double search_deg);
  bool planFace(const StateEstimate& x);
  struct FaceExtent {
    double lmin = 0, lmax = 0;  // across the tunnel, left positive, from the face's centre line
    double zmin = 0, zmax = 0;  // world heights
  };
  bool measureFace(const Eigen::Vector3d& p0, FaceExtent& e);
  struct RowEnd {
    double l, standoff_m, look_rad;  // across from the face's centre line; from the face; a look
  };
  static constexpr double kNearestRowEndM = 1.5;  // from the face, where a row end keeps off a walkway
  static constexpr double kRowRoomM = 2.0;        // rows shorter than this keep their ends
  RowEnd placeRowEnd(double l0, double mid, double standoff_m, double edge, bool may_move) const;
  void layZigzag(const FaceExtent& e);
  void flyZigzag(const StateEstimate& x);
  bool planHomeLeg(const StateEstimate& x);
  // Backward on the next leg home, else Stop (with "no path to the start" unless a reason
  // was given already).
  void headHome(const StateEstimate& x);
  // Moves a path's end sideways, away from people near it (and, with walkways on, out of
  // the walkways while doing so); false if it did not move it.
  bool avoidPeople(const Eigen::Vector3d& from, Eigen::Vector3d& end, double heading) const;
  // Where people have been seen walking: points on the floor plane, 0.4 m apart, each with
  // the direction walked there (zero where the person stood).
  void recordWalkways(const std::vector<PersonTrack>& people, std::uint64_t t_us);
  // Distance from segment ab to the walkways along it (those crossing it do not count).
  double walkwayDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
  // What ending a Forward leg at p, going the way `heading`, costs for being inside the
  // walkway passing distance of the walkways along that way (0 without walkways).
  double walkwayCost(const Eigen::Vector3d& p, double heading) const;
  // p_W if the box is free there, else the nearest point within 0.6 m where it is.
  std::optional<Eigen::Vector3d> nearestFree(const Eigen::Vector3d& p_W) const;
  bool rrtTo(const Eigen::Vector3d& from, const Eigen::Vector3d& goal, std::vector<Eigen::Vector3d>& path);
  void lookAround(const StateEstimate& x);
  void handlePeople(const StateEstimate& x, const std::vector<PersonTrack>& people);
  void rememberLost(std::uint64_t t_us);
  // A look behind if one is due before the next leg (PlannerDef::look_behind_s): true when
  // it began one.
  bool lookBehind(const StateEstimate& x);
  const PersonTrack* closestComing(const StateEstimate& x, const std::vector<PersonTrack>& people,
                                   const std::vector<Eigen::Vector3d>& rest) const;
  void resumeWhenClear(const StateEstimate& x);
  void stepAside(const StateEstimate& x, const PersonTrack& worst, const std::vector<PersonTrack>& people);
  bool pathStillFree() const;
  double heightAboveStart(const Eigen::Vector3d& p) const { return p.z() - start_W_.z(); }

  PlannerDef def_;
  std::shared_ptr<const octomap::OcTree> map_;
  std::unique_ptr<MapChecker> checker_;
  std::unique_ptr<MapChecker> roomy_checker_;  // the box with 0.25 m more room (planHomeLeg, nearestFree)
  PathFollower follower_;
  std::uint64_t seed_;
  PlannerState state_ = PlannerState::Init;
  std::vector<PlannerState> entered_;
  bool finished_ = false;
  int phase_ = 0;  // step within the current state
  std::uint64_t tick_period_us_ = 33333, next_tick_us_ = 0;
  double t_s_ = 0.0;
  Eigen::Vector3d start_W_ = Eigen::Vector3d::Zero(), home_W_ = Eigen::Vector3d::Zero();
  double heading_ = 0.0;  // the way forward
  double start_heading_ = 0.0;
  double cruise_z_ = 1.0;
  Eigen::Vector3d face_point_W_ = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> zigzag_;
  std::vector<double> zigzag_look_;  // at each waypoint, a turn toward the face's edge and back (0: none)
  bool leg_reaches_home_ = false;
  std::vector<Eigen::Vector3d> trail_;  // ends of the Forward paths: known free, mid-tunnel
  std::vector<PersonTrack> people_;     // confirmed tracks at the last tick
  std::vector<PersonTrack> lost_;       // tracks lost within person_memory_s: where last seen, standing
  std::vector<PersonTrack> tracked_before_;  // people_ at the tick before
  struct WalkwayPoint {
    Eigen::Vector3d p_W, dir_W;
  };
  std::vector<WalkwayPoint> walkway_;
  std::vector<std::pair<int, std::uint64_t>> walkway_updates_;  // track id, its last update recorded
  std::unique_ptr<octomap::OcTree> start_map_;  // the map as it was when Init ended
  bool want_depth_ = false;
  std::vector<Eigen::Vector3d> reloc_pts_W_;       // seen from home, in the estimate's frame
  std::vector<Eigen::Vector3d> reloc_edge_pts_W_;  // denser, for where the walls begin
  std::vector<bool> reloc_border_;                 // each of those at the image's side border
  struct HomeFix {
    Eigen::Vector3d fit_W;  // across and in height
    double along_m;         // from the wall's start on `side` (NaN: not seen)
    int side;               // 1 left, -1 right
  };
  std::vector<HomeFix> reloc_fixes_;
  WallStarts reloc_then_;  // where the walls begin, seen by the Init survey
  int survey_view_ = 0, survey_phase_ = 0;
  double want_depth_since_ = 0.0;
  int last_map_version_ = -1;
  // people
  std::string face_failure_;  // why planFace found no face, for stop_reason
  bool person_hold_ = false;
  double hold_along_ = 0.0;  // the way it was going when the hold began
  double clear_since_ = -1.0;
  double last_look_behind_s_ = 0.0;
  PlannerStats stats_;
};

}  // namespace adit::autonomy
