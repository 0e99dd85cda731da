// The onboard side a scenario tunes: sensors, mapping and planner, and the mocap log and plot view.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "loader.hpp"

namespace adit::load {
namespace {

// The ranges are checked by the Defs' validate(), after reading.
int rateOf(TableReader& t, int fallback) { return t.integer("rate", fallback); }

void readCamera(TableReader& t, CameraModel& c) {
  c.width = t.integer("width", c.width);
  c.height = t.integer("height", c.height);
  c.hfov_deg = t.number("hfov", c.hfov_deg);
  c.vfov_deg = t.number("vfov", c.vfov_deg);
}

// Runs body on the sub-table `key` of t when present.
template <class F>
void sub(lua_State* L, TableReader& t, const char* key, F&& body) {
  if (t.push(key) != LUA_TNIL) {
    TableReader s(L, -1, t.keyPath(key));
    body(s);
    s.finish();
  }
  lua_pop(L, 1);
}

}  // namespace

int lSensors(lua_State* L, Loader& ld) {
  TableReader t(L, 1, "sensors");
  SensorsDef& s = ld.def.sensors;
  sub(L, t, "depth", [&](TableReader& r) {
    DepthCameraDef& d = s.depth;
    d.enabled = r.boolean("enabled", d.enabled);
    d.rate_hz = rateOf(r, d.rate_hz);
    readCamera(r, d.camera);
    d.min_range_m = r.number("min_range", d.min_range_m);
    d.max_range_m = r.number("max_range", d.max_range_m);
    d.noise_base_m = r.number("noise", d.noise_base_m);
    d.noise_quadratic_per_m = r.number("noise_per_m2", d.noise_quadratic_per_m);
    d.reflective_dropout = r.number("reflective_dropout", d.reflective_dropout);
    d.reflective_garbage = r.number("reflective_garbage", d.reflective_garbage);
    d.absorbing_dropout = r.number("absorbing_dropout", d.absorbing_dropout);
    d.pitch_deg = r.number("pitch", d.pitch_deg);
    d.p_BC = r.vec3("mount", d.p_BC);
  });
  sub(L, t, "rgb", [&](TableReader& r) {
    s.rgb.enabled = r.boolean("enabled", s.rgb.enabled);
    s.rgb.segmentation = r.boolean("segmentation", s.rgb.segmentation);
    s.rgb.rate_hz = rateOf(r, s.rgb.rate_hz);
    readCamera(r, s.rgb.camera);
    s.rgb.p_BC = r.vec3("mount", s.rgb.p_BC);
  });
  sub(L, t, "detector", [&](TableReader& r) {
    DetectorDef& d = s.detector;
    d.enabled = r.boolean("enabled", d.enabled);
    d.rate_hz = rateOf(r, d.rate_hz);
    d.recall = r.number("recall", d.recall);
    d.false_positives_per_frame = r.number("false_positives", d.false_positives_per_frame);
    d.max_range_m = r.number("max_range", d.max_range_m);
    d.latency_s = r.number("latency", d.latency_s);
    d.min_pixels = r.integer("min_pixels", d.min_pixels);
  });
  sub(L, t, "vio", [&](TableReader& r) {
    VioDef& d = s.vio;
    d.enabled = r.boolean("enabled", d.enabled);
    d.rate_hz = rateOf(r, d.rate_hz);
    d.position_noise_m = r.number("position_noise", d.position_noise_m);
    d.velocity_noise_mps = r.number("velocity_noise", d.velocity_noise_mps);
    d.attitude_noise_rad = r.number("attitude_noise", d.attitude_noise_rad);
    d.drift_per_m = r.number("drift", d.drift_per_m);
    d.yaw_drift_rad_per_m = r.number("yaw_drift", d.yaw_drift_rad_per_m);
    d.tracking_loss = r.boolean("tracking_loss", d.tracking_loss);
  });
  sub(L, t, "imu", [&](TableReader& r) {
    s.imu.enabled = r.boolean("enabled", s.imu.enabled);
    s.imu.rate_hz = rateOf(r, s.imu.rate_hz);
    s.imu.gyro_noise_density = r.number("gyro_noise", s.imu.gyro_noise_density);
    s.imu.accel_noise_density = r.number("accel_noise", s.imu.accel_noise_density);
    s.imu.gyro_bias_walk = r.number("gyro_bias_walk", s.imu.gyro_bias_walk);
    s.imu.accel_bias_walk = r.number("accel_bias_walk", s.imu.accel_bias_walk);
  });
  sub(L, t, "compass", [&](TableReader& r) {
    s.compass.enabled = r.boolean("enabled", s.compass.enabled);
    s.compass.rate_hz = rateOf(r, s.compass.rate_hz);
    s.compass.heading_noise_rad = r.number("noise", s.compass.heading_noise_rad);
  });
  sub(L, t, "battery", [&](TableReader& r) {
    s.battery.enabled = r.boolean("enabled", s.battery.enabled);
    s.battery.rate_hz = rateOf(r, s.battery.rate_hz);
  });
  t.finish();
  validateSensors(s);
  return 0;
}

int lMocap(lua_State* L, Loader& ld) {
  TableReader t(L, 1, "mocap");
  MocapDef& m = ld.def.mocap;
  m.rate_hz = t.integer("rate", 120);
  if (m.rate_hz < 1 || m.rate_hz > 1000) throw InputError(t.keyPath("rate") + ": expected whole hertz in 1..1000");
  m.noise_m = t.number("noise", 0.0002);
  if (!(m.noise_m >= 0 && m.noise_m < 1)) throw InputError(t.keyPath("noise") + ": expected 0..1 m");
  t.finish();
  return 0;
}

int lPlot(lua_State* L, Loader& ld) {
  TableReader t(L, 1, "plot");
  ld.def.plot.view = t.string("view", ld.def.plot.view);
  if (ld.def.plot.view != "top" && ld.def.plot.view != "side")
    throw InputError(t.keyPath("view") + ": expected \"top\" (x-y) or \"side\" (x-z), got \"" + ld.def.plot.view +
                     "\"" + didYouMean(ld.def.plot.view, {"top", "side"}));
  t.finish();
  return 0;
}

int lMapping(lua_State* L, Loader& ld) {
  TableReader t(L, 1, "mapping");
  autonomy::MapperDef& m = ld.def.mapping;
  m.enabled = t.boolean("enabled", m.enabled);
  m.resolution_m = t.number("resolution", m.resolution_m);
  m.every_nth_frame = t.integer("every_nth_frame", m.every_nth_frame);
  m.pixel_stride = t.integer("pixel_stride", m.pixel_stride);
  m.max_range_m = t.number("max_range", m.max_range_m);
  m.free_range_m = t.number("free_range", m.free_range_m);
  m.discretize = t.boolean("discretize", m.discretize);
  t.finish();
  autonomy::validateMapper(m);
  return 0;
}

int lPlanner(lua_State* L, Loader& ld) {
  TableReader t(L, 1, "planner");
  autonomy::PlannerDef& p = ld.def.planner;
  p.cruise_speed_mps = t.number("cruise_speed", p.cruise_speed_mps);
  p.yaw_rate_radps = t.number("yaw_rate", p.yaw_rate_radps);
  p.takeoff_height_m = t.number("takeoff_height", p.takeoff_height_m);
  p.collision_box_m = t.vec3("collision_box", p.collision_box_m);
  p.front_safe_m = t.number("front_safe", p.front_safe_m);
  p.side_safe_m = t.number("side_safe", p.side_safe_m);
  p.start_box_m = t.number("start_box", p.start_box_m);
  p.new_path_m = t.number("new_path", p.new_path_m);
  p.standoff_m = t.number("standoff", p.standoff_m);
  p.row_overlap = t.number("row_overlap", p.row_overlap);
  p.rrt_iterations = t.integer("rrt_iterations", p.rrt_iterations);
  p.reduce_vertices_steps = t.integer("reduce_vertices_steps", p.reduce_vertices_steps);
  p.backward_max_m = t.number("backward_max", p.backward_max_m);
  p.stop_hover_s = t.number("stop_hover", p.stop_hover_s);
  p.person_keepout_m = t.number("person_keepout", p.person_keepout_m);
  p.person_retreat_m = t.number("person_retreat", p.person_retreat_m);
  p.walkway_pass_m = t.number("walkway_pass", p.walkway_pass_m);
  p.row_walkway_clear_m = t.number("row_walkway_clear", p.row_walkway_clear_m);
  p.person_memory_s = t.number("person_memory", p.person_memory_s);
  p.look_behind_s = t.number("look_behind", p.look_behind_s);
  t.finish();
  autonomy::validatePlanner(p);
  return 0;
}

}  // namespace adit::load
