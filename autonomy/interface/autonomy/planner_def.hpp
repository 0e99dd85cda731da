#pragma once
// Parameters of the tunnel-inspection planner and the people tracker, plain data so scenarios
// can set them. Defaults are DESIGN.md section 1's (the published CMU implementation's).
#include <Eigen/Core>
#include <string>

#include "autonomy/def_check.hpp"

namespace adit::autonomy {

struct PlannerDef {
  double tick_hz = 30.0;          // the FSM's rate
  double takeoff_height_m = 1.0;  // Init hovers here above the start
  Eigen::Vector3d collision_box_m{0.75, 0.75, 0.3};
  double front_safe_m = 2.0;  // free space demanded beyond a new path's end
  double side_safe_m = 1.5;   // zigzag keeps this far from the side walls
  double cruise_speed_mps = 0.3;
  double yaw_rate_radps = 0.3;
  double start_box_m = 1.0;          // cube around the start treated as free
  double new_path_m = 1.0;           // Forward: length of one "new path" segment
  double forward_search_deg = 30.0;  // Forward: headings tried either side of the current one
  double gather_search_deg = 75.0;   // AfterInfoGatherForward: wider search after looking around
  double gather_sidestep_m = 1.5;    // ... and from points up to this far to either side
  double unknown_cell_m = 0.2;       // unknown space is judged on cells of this size
  // RRT (OMPL), stopped on iteration counts, never on wall time
  int rrt_iterations = 20000;
  double rrt_range_m = 1.5;
  double rrt_goal_bias = 0.1;
  int reduce_vertices_steps = 1000;  // clean-up method 1
  double motion_check_m = 0.05;      // resolution of straight-segment checks
  // zigzag over the dead-end face
  // <= 3 m, the depth camera's accurate range; 2.3 m lets the footprint reach the side walls
  // of a 4 m tunnel while the vehicle keeps the side safe distance.
  double standoff_m = 2.3;
  double camera_hfov_deg = 70.0, camera_vfov_deg = 55.0;
  double row_overlap = 0.3;
  double min_height_m = 0.8;      // lowest zigzag row above the floor
  double ceiling_margin_m = 0.9;  // highest row this far below the face's top
  // Backward and Stop
  double backward_max_m = 15.0;  // longest straight leg before looking around again
  double home_tolerance_m = 0.3;
  double stop_hover_s = 3.0;
  // people
  // Distances between the vehicle's centre and a person's centre, on the floor plane.
  // 1.0 m of separation to the body (radius ~0.25 m) plus the tracker's error.
  double person_keepout_m = 1.45;  // hold when a tracked person is predicted this close
  double person_retreat_m = 1.25;  // back away when one is closer than this
  double person_pass_m = 1.7;      // new paths keep this far to the side of people ahead
  // New paths keep this far, where the walls allow, from where people were seen walking:
  // they come back, and from behind, where the cameras do not look. Forward weighs it
  // against the side safe distance. 0 = off. On by default since the face's direction comes
  // from the side walls: the experiments pass on seeds 1..10 either way, and with it people
  // are passed farther off (docs/validation.md).
  double walkway_pass_m = 2.0;
  // Zigzag row ends keep this far (centre to centre) from where people were seen walking or
  // standing, and from the line ahead of one seen walking toward the face: a walker's turn
  // at the far end of a hall is behind the cameras while the rows are flown, and
  // large_hall.lua's walker turns 0.7 m behind the rows and 0.5 m across from their ends. An
  // end comes nearer the face first, else moves in (no further than the row's middle), and
  // turns toward the face's edge where its footprint no longer reaches it. Only rows 2 m
  // long or more move (inspection_face.cpp says why). 0 = off.
  double row_walkway_clear_m = 1.6;
  // A person no longer tracked is kept this long where last seen, standing: they may still be
  // there, beside or behind, where the cameras do not look (the tracker forgets a track
  // after 3 s unseen; at the cruise speed 20 s is 6 m). Holds and steps aside count them as
  // the tracked. 0 = off.
  double person_memory_s = 20.0;
  // Before a Forward leg the vehicle looks behind (turns 150 deg toward the walkway's side
  // and back, in place: the camera's 70 deg then pass straight behind) when someone was seen
  // walking along the way within 10 m and this long has passed since the last look (or the
  // start): a walker comes back, and overtakes from behind, where the cameras do not look.
  // The study's look-around turns 90 deg either way and never sees behind. Forward only: with
  // looks on the way home as well, missions ran out of time (docs/validation.md). 0 = never.
  double look_behind_s = 0.0;
  double person_lookahead_s = 2.0;
  double person_clear_s = 1.5;    // resume after the way has been clear this long
  double person_radius_m = 0.45;  // depth points this close to a track are the person's
};

struct TrackerDef {
  double gate_m = 1.0;             // a detection this close to a track's prediction updates it
  // Detections before a track counts: with 2, two of the detector's false positives (0.02
  // a frame, anywhere in the view) within a metre made a "person" the vehicle stepped aside
  // from, toward a real one (tunnel_inspection.lua seed 2).
  int confirm_hits = 3;
  double forget_s = 3.0;           // a track not seen for this long is dropped
  double alpha = 0.5;              // position gain: new = prediction + alpha * (detection - prediction)
  // Velocity is the least-squares slope of the track's detections over this window, once
  // they span three quarters of it (before, the track counts as standing). An alpha-beta
  // filter's velocity at the detector's 10 Hz, from ranges with 5 % noise, made a person
  // standing 10 m ahead "walk" at 3 m/s (forklift_tunnel.lua seed 6: a step aside onto the
  // forklift); over 2 s the slope's noise is ~0.15 m/s at 8 m.
  double velocity_window_s = 2.0;
  double body_depth_m = 0.15;      // the detector's range is to the surface; centre is behind it
};

// Throws InputError naming path.key for values the planner cannot work with.
inline void validatePlanner(const PlannerDef& p, const std::string& path = "planner") {
  const DefCheck c(path);
  c.positive("tick_hz", p.tick_hz);
  c.positive("cruise_speed", p.cruise_speed_mps);
  c.positive("yaw_rate", p.yaw_rate_radps);
  c.positive("takeoff_height", p.takeoff_height_m);
  if (!p.collision_box_m.allFinite() || (p.collision_box_m.array() <= 0).any())
    c.fail("collision_box", "sizes must be > 0");
  c.positive("front_safe", p.front_safe_m);
  c.positive("side_safe", p.side_safe_m);
  c.positive("start_box", p.start_box_m);
  c.positive("new_path", p.new_path_m);
  c.positive("standoff", p.standoff_m);
  if (p.standoff_m > 3.0) c.fail("standoff", "at most 3 m (the depth camera's accurate range)");
  if (!(p.row_overlap >= 0 && p.row_overlap < 0.9)) c.fail("row_overlap", "expected 0..0.9");
  if (p.rrt_iterations < 1) c.fail("rrt_iterations", "must be >= 1");
  if (p.reduce_vertices_steps < 0) c.fail("reduce_vertices_steps", "must be >= 0");
  c.positive("backward_max", p.backward_max_m);
  c.positive("stop_hover", p.stop_hover_s);
  c.positive("person_keepout", p.person_keepout_m);
  c.positive("person_retreat", p.person_retreat_m);
  c.atLeastZero("walkway_pass", p.walkway_pass_m, "must be >= 0 (0 = off)");
  c.atLeastZero("row_walkway_clear", p.row_walkway_clear_m, "must be >= 0 (0 = off)");
  c.atLeastZero("person_memory", p.person_memory_s, "must be >= 0 (0 = off)");
  c.atLeastZero("look_behind", p.look_behind_s, "must be >= 0 (0 = never)");
}

}  // namespace adit::autonomy
