#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "engine/materials.hpp"
#include "scripting/distributions.hpp"
#include "scripting/lua_state.hpp"
#include "scripting/scenario_def.hpp"
#include "scripting/table_reader.hpp"

namespace adit {
namespace fs = std::filesystem;

namespace {

const char* const kPrelude =
#include "prelude.lua.inc"
    ;

struct Loader {
  ScenarioDef def;
  Overrides overrides;
  std::set<std::string> declared_params;
  std::vector<VehicleDef> vehicles;
  fs::path dir;
  bool have_scenario = false, have_drone = false, have_mission = false, have_tunnel = false;
};

Loader& loaderOf(lua_State* L) { return *static_cast<Loader*>(lua_touserdata(L, lua_upvalueindex(1))); }

PathMode readMode(TableReader& t, PathMode fallback) {
  if (t.has("loop") && t.has("mode")) throw InputError(t.keyPath("loop") + ": give either loop or mode, not both");
  if (t.has("loop")) return t.boolean("loop", false) ? PathMode::Loop : PathMode::Once;
  const std::string m = t.string("mode", "");
  if (m.empty()) return fallback;
  if (m == "loop") return PathMode::Loop;
  if (m == "back_and_forth") return PathMode::BackAndForth;
  if (m == "once") return PathMode::Once;
  throw InputError(t.keyPath("mode") + ": expected \"loop\", \"back_and_forth\" or \"once\", got \"" + m + "\"" +
                   didYouMean(m, {"loop", "back_and_forth", "once"}));
}

std::vector<Eigen::Vector3d> readPath(lua_State* L, TableReader& t, const char* key) {
  std::vector<Eigen::Vector3d> pts;
  if (t.push(key) == LUA_TNIL) {
    lua_pop(L, 1);
    return pts;
  }
  if (!lua_istable(L, -1)) {
    const std::string got = luaTypeAndValue(L, -1);
    lua_pop(L, 1);
    throw InputError(t.keyPath(key) + ": expected a list of points {{x, y}, ...}, got " + got);
  }
  const lua_Integer n = luaL_len(L, -1);
  for (lua_Integer i = 1; i <= n; ++i) {
    lua_rawgeti(L, -1, i);
    pts.push_back(readVec3(L, -1, t.keyPath(key) + "[" + std::to_string(i) + "]", true));
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  return pts;
}

PathDef readPathDef(lua_State* L, TableReader& t, PathMode fallback) {
  PathDef p;
  p.points = readPath(L, t, "path");
  p.speed_mps = t.number("speed", p.speed_mps);
  if (p.speed_mps < 0) throw InputError(t.keyPath("speed") + ": must be >= 0");
  p.mode = readMode(t, fallback);
  p.start_delay_s = t.number("start_delay", 0.0);
  if (p.start_delay_s < 0) throw InputError(t.keyPath("start_delay") + ": must be >= 0");
  return p;
}

std::string readMaterial(TableReader& t, const char* key, const std::string& fallback) {
  const std::string m = t.string(key, fallback);
  if (materialIndex(m) < 0) {
    std::string list;
    for (const auto& n : materialNames()) list += (list.empty() ? "" : ", ") + n;
    throw InputError(t.keyPath(key) + ": unknown material \"" + m + "\"" + didYouMean(m, materialNames()) +
                     "; materials: " + list);
  }
  return m;
}

// ---- world ------------------------------------------------------------------------------

int lScenario(lua_State* L, Loader& ld) {
  if (ld.have_scenario) throw InputError("scenario { } given twice");
  TableReader t(L, 1, "scenario");
  ld.def.name = t.string("name", ld.def.name);
  ld.def.description = t.string("description", "");
  ld.def.duration_s = t.positive("duration", ld.def.duration_s);
  ld.def.world.physics_rate_hz = t.positive("physics_rate", ld.def.world.physics_rate_hz);
  t.finish();
  ld.have_scenario = true;
  return 0;
}

int lParam(lua_State* L, Loader& ld) {
  const std::string name = luaL_checkstring(L, 1);
  if (ld.declared_params.count(name)) throw InputError("param \"" + name + "\" declared twice");
  ld.declared_params.insert(name);
  int t = lua_type(L, 2);
  bool overridden_here = false;
  for (const auto& kv : ld.overrides) overridden_here = overridden_here || kv.first == name;
  double sampled = 0.0;
  if (!overridden_here && sampleIfDistribution(L, 2, name, sampled)) {  // recorded by the sampler
    lua_pushnumber(L, sampled);
    return 1;
  }
  if (t == LUA_TTABLE) t = LUA_TNUMBER;  // an overridden distribution: the override is a number
  if (t != LUA_TNUMBER && t != LUA_TSTRING && t != LUA_TBOOLEAN)
    throw InputError("param \"" + name + "\": the default must be a number, string, boolean or distribution");
  std::string value;
  bool overridden = false;
  for (const auto& [k, v] : ld.overrides)
    if (k == name) value = v, overridden = true;
  if (!overridden) {
    value = t == LUA_TNUMBER ? formatNumber(lua_tonumber(L, 2)) : t == LUA_TBOOLEAN ? (lua_toboolean(L, 2) ? "true" : "false")
                                                                                 : lua_tostring(L, 2);
    lua_pushvalue(L, 2);
  } else if (t == LUA_TNUMBER) {
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !std::isfinite(v))
      throw InputError("--set " + name + "=" + value + ": expected a number");
    lua_pushnumber(L, v);
  } else if (t == LUA_TBOOLEAN) {
    if (value != "true" && value != "false") throw InputError("--set " + name + "=" + value + ": expected true or false");
    lua_pushboolean(L, value == "true");
  } else {
    lua_pushstring(L, value.c_str());
  }
  ld.def.parameters.emplace_back(name, value);
  return 1;
}

VehicleDef readVehicle(lua_State* L, int index, const std::string& path) {
  TableReader t(L, index, path);
  VehicleDef v;
  v.name = t.string("name", v.name);
  v.mass_kg = t.number("mass_kg", v.mass_kg);
  v.inertia_kgm2 = t.vec3("inertia_kgm2", v.inertia_kgm2);
  v.diagonal_m = t.number("diagonal_m", v.diagonal_m);
  v.rotor_height_m = t.number("rotor_height_m", v.rotor_height_m);
  v.prop_diameter_m = t.number("prop_diameter_m", v.prop_diameter_m);
  v.prop_pitch_m = t.number("prop_pitch_m", v.prop_pitch_m);
  v.motor_kv = t.number("motor_kv", v.motor_kv);
  v.motor_loaded_speed_fraction = t.number("motor_loaded_speed_fraction", v.motor_loaded_speed_fraction);
  v.motor_efficiency = t.number("motor_efficiency", v.motor_efficiency);
  v.static_thrust_total_kg = t.number("static_thrust_total_kg", v.static_thrust_total_kg);
  v.thrust_reference_voltage_V = t.number("thrust_reference_voltage_V", v.thrust_reference_voltage_V);
  v.km_over_kf_m = t.number("km_over_kf_m", v.km_over_kf_m);
  v.motor_tau_up_s = t.number("motor_tau_up_s", v.motor_tau_up_s);
  v.motor_tau_down_s = t.number("motor_tau_down_s", v.motor_tau_down_s);
  v.rotor_drag_coefficient = t.number("rotor_drag_coefficient", v.rotor_drag_coefficient);
  v.drag_area_m2 = t.vec3("drag_area_m2", v.drag_area_m2);
  v.frame_size_m = t.vec3("frame_size_m", v.frame_size_m);
  v.guard_radius_m = t.number("guard_radius_m", v.guard_radius_m);
  v.guard_height_m = t.number("guard_height_m", v.guard_height_m);
  v.gear_height_m = t.number("gear_height_m", v.gear_height_m);
  v.gear_span_m = t.number("gear_span_m", v.gear_span_m);
  v.crash_impulse_Ns = t.number("crash_impulse_Ns", v.crash_impulse_Ns);
  if (t.push("battery") != LUA_TNIL) {
    TableReader b(L, -1, path + ".battery");
    v.battery.cells = b.integer("cells", v.battery.cells);
    v.battery.capacity_mAh = b.number("capacity_mAh", v.battery.capacity_mAh);
    v.battery.internal_resistance_ohm = b.number("internal_resistance_ohm", v.battery.internal_resistance_ohm);
    v.battery.initial_soc = b.number("initial_soc", v.battery.initial_soc);
    v.battery.avionics_power_W = b.number("avionics_power_W", v.battery.avionics_power_W);
    b.finish();
    if (!(v.battery.initial_soc > 0 && v.battery.initial_soc <= 1))
      throw InputError(path + ".battery.initial_soc: must be in (0, 1]");
  }
  lua_pop(L, 1);
  t.finish({"description"});
  return v;
}

std::vector<std::string> availableVehicles() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(assetsDir()) / "vehicles", ec))
    if (e.path().extension() == ".lua") names.push_back(e.path().stem().string());
  return names;
}

int lVehicle(lua_State* L, Loader& ld) {
  const std::string name = luaL_checkstring(L, 1);
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'))
      throw InputError("vehicle \"" + name + "\": a vehicle name has only letters, digits, '_' and '-'");
  const fs::path file = fs::path(assetsDir()) / "vehicles" / (name + ".lua");
  if (!fs::is_regular_file(file)) {
    std::string list;
    for (const auto& n : availableVehicles()) list += (list.empty() ? "" : ", ") + n;
    throw InputError("vehicle \"" + name + "\": no file " + file.string() + didYouMean(name, availableVehicles()) +
                     "; available: " + list);
  }
  const int top = lua_gettop(L);
  if (luaL_loadfilex(L, file.string().c_str(), "t") != LUA_OK) return lua_error(L);
  lua_newtable(L);  // the vehicle file sees only math
  lua_getglobal(L, "math");
  lua_setfield(L, -2, "math");
  lua_setupvalue(L, -2, 1);
  lua_call(L, 0, 1);
  if (!lua_istable(L, -1)) throw InputError("vehicle file " + file.string() + " must return a table");
  if (top >= 2 && !lua_isnil(L, 2)) {
    TableReader check(L, 2, "vehicle(\"" + name + "\", overrides)");
    lua_getglobal(L, "__adit_merge");
    lua_insert(L, -2);
    lua_pushvalue(L, 2);
    lua_call(L, 2, 1);
  }
  VehicleDef v = readVehicle(L, -1, "vehicle \"" + name + "\"");
  lua_pop(L, 1);
  validateVehicle(v);
  ld.vehicles.push_back(v);
  lua_newtable(L);
  lua_pushstring(L, "vehicle");
  lua_setfield(L, -2, "__kind");
  lua_pushinteger(L, static_cast<lua_Integer>(ld.vehicles.size()));
  lua_setfield(L, -2, "__index");
  lua_pushstring(L, v.name.c_str());
  lua_setfield(L, -2, "name");
  return 1;
}

ProfileDef readProfile(lua_State* L, TableReader& t) {
  ProfileDef p;
  if (t.push("profile") == LUA_TNIL) {
    lua_pop(L, 1);
    return p;
  }
  const std::string kind = kindOf(L, -1);
  TableReader r(L, -1, "tunnel.profile");
  if (kind == "rectangle") p.kind = ProfileKind::Rectangle;
  else if (kind == "horseshoe") p.kind = ProfileKind::Horseshoe;
  else if (kind == "circle") p.kind = ProfileKind::Circle;
  else throw InputError("tunnel.profile: expected rectangle{...}, horseshoe{...} or circle{...}");
  if (p.kind == ProfileKind::Circle) {
    p.radius_m = r.number("radius", p.radius_m);
    p.invert_m = r.number("invert", 0.25 * p.radius_m);
  } else {
    p.width_m = r.number("width", p.width_m);
    p.height_m = r.number("height", p.height_m);
  }
  p.arc_segments = r.integer("arc_segments", p.arc_segments);
  r.finish();
  lua_pop(L, 1);
  return p;
}

int lTunnel(lua_State* L, Loader& ld) {
  if (ld.have_tunnel) throw InputError("tunnel { } given twice (one tunnel per scenario)");
  TableReader t(L, 1, "tunnel");
  TunnelDef d;
  d.profile = readProfile(L, t);
  if (t.push("segments") != LUA_TTABLE) {
    lua_pop(L, 1);
    throw InputError("tunnel.segments: expected a list such as {straight(20), bend{radius = 30, angle = 15}}");
  }
  const lua_Integer n = luaL_len(L, -1);
  for (lua_Integer i = 1; i <= n; ++i) {
    lua_rawgeti(L, -1, i);
    const std::string key = "tunnel.segments[" + std::to_string(i) + "]";
    const std::string kind = kindOf(L, -1);
    TableReader s(L, -1, key);
    SegmentDef seg;
    if (kind == "straight") {
      seg.kind = SegmentKind::Straight;
      seg.length_m = s.number("length");
    } else if (kind == "bend") {
      seg.kind = SegmentKind::Bend;
      seg.radius_m = s.number("radius");
      seg.angle_deg = s.number("angle");
    } else if (kind == "slope") {
      seg.kind = SegmentKind::Slope;
      seg.length_m = s.number("length");
      seg.angle_deg = s.number("angle");
    } else {
      throw InputError(key + ": expected straight(length), bend{radius, angle} or slope{length, angle}");
    }
    s.finish();
    d.segments.push_back(seg);
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  d.dead_end = t.boolean("dead_end", d.dead_end);
  d.material = readMaterial(t, "material", d.material);
  d.entrance_W = t.vec3("at", d.entrance_W);
  d.yaw_deg = t.number("yaw", d.yaw_deg);
  d.chunk_length_m = t.positive("chunk_length", d.chunk_length_m);
  t.finish();
  validateTunnel(d);
  ld.def.world.tunnel = d;
  ld.def.world.ground_plane = false;
  ld.have_tunnel = true;
  return 0;
}

int lProp(lua_State* L, Loader& ld) {
  const std::string path = "prop[" + std::to_string(ld.def.world.props.size() + 1) + "]";
  TableReader t(L, 1, path);
  PropDef p;
  const std::string shape = t.string("shape", "box");
  p.name = t.string("name", shape + std::to_string(ld.def.world.props.size() + 1));
  p.p_W = t.vec3("at");
  p.yaw_deg = t.number("yaw", 0.0);
  p.material = readMaterial(t, "material", p.material);
  if (shape == "box") {
    p.shape = PropShape::Box;
    p.size_m = t.vec3("size", p.size_m);
    if (!(p.size_m.minCoeff() > 0)) throw InputError(t.keyPath("size") + ": every extent must be positive");
  } else if (shape == "cylinder") {
    p.shape = PropShape::Cylinder;
    p.radius_m = t.positive("radius", p.radius_m);
    p.height_m = t.positive("height", p.height_m);
  } else {
    throw InputError(t.keyPath("shape") + ": expected \"box\" or \"cylinder\" (meshes: mesh { file = ... }), got \"" +
                     shape + "\"");
  }
  t.finish();
  ld.def.world.props.push_back(p);
  return 0;
}

int lMesh(lua_State* L, Loader& ld) {
  const std::string path = "mesh[" + std::to_string(ld.def.world.props.size() + 1) + "]";
  TableReader t(L, 1, path);
  PropDef p;
  p.shape = PropShape::Mesh;
  const std::string file = t.string("file", "");
  if (file.empty()) throw InputError(t.keyPath("file") + ": missing (a mesh file path is required)");
  fs::path f = ld.dir / file;
  if (!fs::exists(f)) f = fs::path(assetsDir()) / file;
  if (!fs::exists(f)) throw InputError(t.keyPath("file") + ": no such file \"" + file + "\" next to the scenario or in assets/");
  p.mesh_file = f.string();
  p.name = t.string("name", fs::path(file).stem().string());
  p.p_W = t.vec3("at", p.p_W);
  p.yaw_deg = t.number("yaw", 0.0);
  p.material = readMaterial(t, "material", p.material);
  if (t.push("scale") == LUA_TNUMBER) {
    p.scale = Eigen::Vector3d::Constant(lua_tonumber(L, -1));
    lua_pop(L, 1);
  } else {
    lua_pop(L, 1);
    p.scale = t.vec3("scale", p.scale);
  }
  if (!(p.scale.minCoeff() > 0)) throw InputError(t.keyPath("scale") + ": must be positive");
  t.finish();
  ld.def.world.props.push_back(p);
  return 0;
}

int lPerson(lua_State* L, Loader& ld) {
  const std::string path = "person[" + std::to_string(ld.def.world.persons.size() + 1) + "]";
  TableReader t(L, 1, path);
  PersonDef p;
  p.name = t.string("name", "person" + std::to_string(ld.def.world.persons.size() + 1));
  p.path = readPathDef(L, t, PathMode::Loop);
  if (p.path.points.empty()) p.path.points.push_back(t.vec3("at", true));
  p.radius_m = t.positive("radius", p.radius_m);
  p.height_m = t.positive("height", p.height_m);
  t.finish({"at"});
  ld.def.world.persons.push_back(p);
  return 0;
}

int lForklift(lua_State* L, Loader& ld) {
  const std::string path = "forklift[" + std::to_string(ld.def.world.forklifts.size() + 1) + "]";
  TableReader t(L, 1, path);
  ForkliftDef f;
  f.name = t.string("name", "forklift" + std::to_string(ld.def.world.forklifts.size() + 1));
  f.path = readPathDef(L, t, PathMode::Once);
  if (f.path.points.empty()) f.p_W = t.vec3("at", true);
  f.yaw_deg = t.number("yaw", 0.0);
  f.size_m = t.vec3("size", f.size_m);
  if (!(f.size_m.minCoeff() > 0)) throw InputError(t.keyPath("size") + ": every extent must be positive");
  t.finish({"at"});
  ld.def.world.forklifts.push_back(f);
  return 0;
}

int lFan(lua_State* L, Loader& ld) {
  const std::string path = "fan[" + std::to_string(ld.def.world.fans.size() + 1) + "]";
  TableReader t(L, 1, path);
  FanDef f;
  f.name = t.string("name", "fan" + std::to_string(ld.def.world.fans.size() + 1));
  f.p_W = t.vec3("at");
  f.dir_W = t.vec3("toward");
  if (f.dir_W.norm() < 1e-9) throw InputError(t.keyPath("toward") + ": the direction must not be zero");
  f.dir_W.normalize();
  f.speed_mps = t.number("speed");
  if (f.speed_mps < 0) throw InputError(t.keyPath("speed") + ": must be >= 0");
  f.ref_distance_m = t.positive("ref_distance", f.ref_distance_m);
  f.outlet_radius_m = t.positive("radius", f.outlet_radius_m);
  f.spread_rate = t.positive("spread", f.spread_rate);
  f.turbulence_intensity = t.number("turbulence", f.turbulence_intensity);
  if (f.turbulence_intensity < 0) throw InputError(t.keyPath("turbulence") + ": must be >= 0");
  f.turbulence_time_s = t.positive("turbulence_time", f.turbulence_time_s);
  f.on_at_s = t.number("on_at", 0.0);
  t.finish();
  ld.def.world.fans.push_back(f);
  return 0;
}

int lDrone(lua_State* L, Loader& ld) {
  if (ld.have_drone) throw InputError("drone { } given twice (one vehicle per scenario)");
  TableReader t(L, 1, "drone");
  DroneDef d;
  const int vt = t.push("vehicle");
  if (vt == LUA_TSTRING) {
    lua_getglobal(L, "vehicle");
    lua_insert(L, -2);
    lua_call(L, 1, 1);
  }
  if (kindOf(L, -1) != "vehicle") {
    lua_pop(L, 1);
    throw InputError("drone.vehicle: expected vehicle \"name\" (from assets/vehicles/) or a vehicle name");
  }
  lua_getfield(L, -1, "__index");
  d.vehicle = ld.vehicles.at(static_cast<std::size_t>(lua_tointeger(L, -1)) - 1);
  lua_pop(L, 2);
  d.start_W = t.vec3("start", d.start_W);
  d.start_yaw_deg = t.number("yaw", 0.0);
  const std::string state = t.string("controller_state", "truth");
  if (state != "truth" && state != "estimator")
    throw InputError("drone.controller_state: expected \"truth\" (fly on the true state) or \"estimator\" (on the "
                     "onboard EKF), got \"" + state + "\"" + didYouMean(state, {"truth", "estimator"}));
  ld.def.controller_state = state == "truth" ? ControllerState::Truth : ControllerState::Estimator;
  t.finish();
  ld.def.world.drone = d;
  ld.have_drone = true;
  return 0;
}

// ---- sensors -------------------------------------------------------------------------------

int rateOf(TableReader& t, int fallback) {
  const int r = t.integer("rate", fallback);
  if (r < 1 || r > 10000) throw InputError(t.keyPath("rate") + ": expected whole hertz in 1..10000");
  return r;
}

double fraction(TableReader& t, const char* key, double fallback) {
  const double v = t.number(key, fallback);
  if (!(v >= 0.0 && v <= 1.0)) throw InputError(t.keyPath(key) + ": expected a fraction in [0, 1]");
  return v;
}

void readCamera(TableReader& t, CameraModel& c) {
  c.width = t.integer("width", c.width);
  c.height = t.integer("height", c.height);
  if (c.width < 8 || c.height < 8 || c.width > 4096 || c.height > 4096)
    throw InputError(t.keyPath("width") + ": image size must be within 8..4096 pixels");
  c.hfov_deg = t.positive("hfov", c.hfov_deg);
  c.vfov_deg = t.positive("vfov", c.vfov_deg);
  if (c.hfov_deg >= 170 || c.vfov_deg >= 170) throw InputError(t.keyPath("hfov") + ": field of view must be below 170 deg");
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

int lSensors(lua_State* L, Loader& ld) {
  TableReader t(L, 1, "sensors");
  SensorsDef& s = ld.def.sensors;
  sub(L, t, "depth", [&](TableReader& r) {
    DepthCameraDef& d = s.depth;
    d.enabled = r.boolean("enabled", d.enabled);
    d.rate_hz = rateOf(r, d.rate_hz);
    readCamera(r, d.camera);
    d.min_range_m = r.positive("min_range", d.min_range_m);
    d.max_range_m = r.positive("max_range", d.max_range_m);
    if (d.max_range_m <= d.min_range_m) throw InputError(r.keyPath("max_range") + ": must exceed min_range");
    d.noise_base_m = r.number("noise", d.noise_base_m);
    d.noise_quadratic_per_m = r.number("noise_per_m2", d.noise_quadratic_per_m);
    d.reflective_dropout = fraction(r, "reflective_dropout", d.reflective_dropout);
    d.reflective_garbage = fraction(r, "reflective_garbage", d.reflective_garbage);
    d.absorbing_dropout = fraction(r, "absorbing_dropout", d.absorbing_dropout);
    if (d.reflective_dropout + d.reflective_garbage > 1.0)
      throw InputError(r.keyPath("reflective_garbage") + ": dropout + garbage must not exceed 1");
    d.pitch_deg = r.number("pitch", d.pitch_deg);
    d.p_BC = r.vec3("mount", d.p_BC);
  });
  sub(L, t, "rgb", [&](TableReader& r) {
    s.rgb.enabled = r.boolean("enabled", s.rgb.enabled);
    s.rgb.rate_hz = rateOf(r, s.rgb.rate_hz);
    readCamera(r, s.rgb.camera);
    s.rgb.p_BC = r.vec3("mount", s.rgb.p_BC);
  });
  sub(L, t, "detector", [&](TableReader& r) {
    DetectorDef& d = s.detector;
    d.enabled = r.boolean("enabled", d.enabled);
    d.rate_hz = rateOf(r, d.rate_hz);
    d.recall = fraction(r, "recall", d.recall);
    d.false_positives_per_frame = r.number("false_positives", d.false_positives_per_frame);
    if (d.false_positives_per_frame < 0 || d.false_positives_per_frame > 5)
      throw InputError(r.keyPath("false_positives") + ": expected 0..5 per frame");
    d.max_range_m = r.positive("max_range", d.max_range_m);
    d.latency_s = r.number("latency", d.latency_s);
    if (d.latency_s < 0 || d.latency_s > 5) throw InputError(r.keyPath("latency") + ": expected 0..5 s");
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
  return 0;
}

int lMapping(lua_State* L, Loader& ld) {
  TableReader t(L, 1, "mapping");
  autonomy::MapperDef& m = ld.def.mapping;
  m.enabled = t.boolean("enabled", m.enabled);
  m.resolution_m = t.positive("resolution", m.resolution_m);
  if (m.resolution_m < 0.02 || m.resolution_m > 1.0) throw InputError(t.keyPath("resolution") + ": expected 0.02..1 m");
  m.every_nth_frame = t.integer("every_nth_frame", m.every_nth_frame);
  m.pixel_stride = t.integer("pixel_stride", m.pixel_stride);
  if (m.every_nth_frame < 1 || m.pixel_stride < 1) throw InputError(t.keyPath("pixel_stride") + ": must be >= 1");
  m.max_range_m = t.positive("max_range", m.max_range_m);
  m.free_range_m = t.positive("free_range", m.free_range_m);
  m.discretize = t.boolean("discretize", m.discretize);
  t.finish();
  return 0;
}

int lPlanner(lua_State* L, Loader& ld) {
  TableReader t(L, 1, "planner");
  autonomy::PlannerDef& p = ld.def.planner;
  p.cruise_speed_mps = t.positive("cruise_speed", p.cruise_speed_mps);
  p.yaw_rate_radps = t.positive("yaw_rate", p.yaw_rate_radps);
  p.takeoff_height_m = t.positive("takeoff_height", p.takeoff_height_m);
  p.collision_box_m = t.vec3("collision_box", p.collision_box_m);
  if ((p.collision_box_m.array() <= 0).any()) throw InputError(t.keyPath("collision_box") + ": sizes must be > 0");
  p.front_safe_m = t.positive("front_safe", p.front_safe_m);
  p.side_safe_m = t.positive("side_safe", p.side_safe_m);
  p.start_box_m = t.positive("start_box", p.start_box_m);
  p.new_path_m = t.positive("new_path", p.new_path_m);
  p.standoff_m = t.positive("standoff", p.standoff_m);
  if (p.standoff_m > 3.0) throw InputError(t.keyPath("standoff") + ": at most 3 m (the depth camera's accurate range)");
  p.row_overlap = t.number("row_overlap", p.row_overlap);
  if (p.row_overlap < 0 || p.row_overlap >= 0.9) throw InputError(t.keyPath("row_overlap") + ": expected 0..0.9");
  p.rrt_iterations = t.integer("rrt_iterations", p.rrt_iterations);
  if (p.rrt_iterations < 1) throw InputError(t.keyPath("rrt_iterations") + ": must be >= 1");
  p.reduce_vertices_steps = t.integer("reduce_vertices_steps", p.reduce_vertices_steps);
  p.backward_max_m = t.positive("backward_max", p.backward_max_m);
  p.stop_hover_s = t.positive("stop_hover", p.stop_hover_s);
  p.person_keepout_m = t.positive("person_keepout", p.person_keepout_m);
  p.person_retreat_m = t.positive("person_retreat", p.person_retreat_m);
  t.finish();
  return 0;
}

// ---- mission and expectations ----------------------------------------------------------------

int lMission(lua_State* L, Loader& ld) {
  if (ld.have_mission) throw InputError("mission { } given twice");
  luaL_checktype(L, 1, LUA_TTABLE);
  const lua_Integer n = luaL_len(L, 1);
  for (lua_Integer i = 1; i <= n; ++i) {
    lua_rawgeti(L, 1, i);
    const std::string key = "mission[" + std::to_string(i) + "]";
    const std::string kind = kindOf(L, -1);
    if (kind.empty())
      throw InputError(key + ": expected a mission step (takeoff, go_to, hold, land, autonomy), got " + luaTypeAndValue(L, -1));
    TableReader s(L, -1, key + " " + kind);
    MissionStepDef m;
    m.yaw_deg = s.number("yaw", m.yaw_deg);
    if (kind == "takeoff") {
      m.kind = StepKind::Takeoff;
      m.height_m = s.positive("height", m.height_m);
      m.speed_mps = s.positive("speed", 0.5);
    } else if (kind == "go_to") {
      m.kind = StepKind::GoTo;
      m.target_W = s.vec3("at");
      m.speed_mps = s.positive("speed", m.speed_mps);
      m.tolerance_m = s.positive("tolerance", m.tolerance_m);
    } else if (kind == "hold") {
      m.kind = StepKind::Hold;
      m.duration_s = s.positive("duration", 1.0);
    } else if (kind == "land") {
      m.kind = StepKind::Land;
      m.speed_mps = s.positive("speed", 0.4);
    } else if (kind == "autonomy") {
      m.kind = StepKind::Autonomy;
      m.behaviour = s.string("behaviour", "");
      if (m.behaviour != "tunnel_inspection")
        throw InputError(key + ": autonomy \"" + m.behaviour + "\": unknown behaviour" +
                         didYouMean(m.behaviour, {"tunnel_inspection"}) + "; there is \"tunnel_inspection\"");
    } else {
      throw InputError(key + ": \"" + kind + "\" is not a mission step (takeoff, go_to, hold, land, autonomy)");
    }
    s.finish();
    ld.def.mission.push_back(m);
    lua_pop(L, 1);
  }
  if (ld.def.mission.empty()) throw InputError("mission { }: at least one step is needed");
  ld.have_mission = true;
  return 0;
}

Signal signalFromId(const std::string& id, const std::string& key) {
  static const std::vector<std::pair<std::string, Signal>> kSignals = {
      {"max_drift_x", Signal::MaxDriftX},
      {"max_drift_y", Signal::MaxDriftY},
      {"max_drift_z", Signal::MaxDriftZ},
      {"max_drift_xy", Signal::MaxDriftXY},
      {"collisions", Signal::Collisions},
      {"separation_to_people", Signal::SeparationToPeople},
      {"distance_from_start", Signal::DistanceFromStart},
      {"battery_used_pct", Signal::BatteryUsedPct},
      {"altitude", Signal::Altitude},
      {"speed", Signal::Speed},
      {"sim_time", Signal::SimTime},
      {"face_coverage", Signal::FaceCoverage},
      {"mapped_fraction", Signal::MappedFraction}};
  for (const auto& [name, s] : kSignals)
    if (name == id) return s;
  throw InputError(key + ": unknown signal '" + id + "'");
}

void readPredicate(lua_State* L, int index, const std::string& key, ExpectDef& e) {
  TableReader p(L, index, key);
  e.signal = signalFromId(p.string("signal", ""), key);
  const std::string op = p.string("op", "<");
  e.op = op == "<" ? CompareOp::Less : op == "<=" ? CompareOp::LessEq : op == ">" ? CompareOp::Greater : CompareOp::GreaterEq;
  e.threshold = p.number("value");
  e.target = p.string("arg", "");
  if (e.name.empty()) e.name = p.string("name", "");
  p.finish({"name"});
}

int lExpect(lua_State* L, Loader& ld) {
  luaL_checktype(L, 1, LUA_TTABLE);
  lua_Debug ar;
  std::string where = ld.def.file;
  if (lua_getstack(L, 1, &ar) && lua_getinfo(L, "Sl", &ar)) where += ":" + std::to_string(ar.currentline);
  const lua_Integer n = luaL_len(L, 1);
  for (lua_Integer i = 1; i <= n; ++i) {
    lua_rawgeti(L, 1, i);
    const std::string key = "expect[" + std::to_string(i) + "]";
    const std::string kind = kindOf(L, -1);
    ExpectDef e;
    e.where = where;
    if (kind == "no_collision") {
      e.kind = ExpectDef::Kind::NoCollision;
      e.name = "no_collision()";
    } else if (kind == "returned_to_start") {
      e.kind = ExpectDef::Kind::ReturnedToStart;
      lua_getfield(L, -1, "tolerance");
      e.tolerance_m = lua_tonumber(L, -1);
      lua_pop(L, 1);
      lua_getfield(L, -1, "name");
      e.name = lua_tostring(L, -1);
      lua_pop(L, 1);
    } else if (kind == "states_in_order") {
      e.kind = ExpectDef::Kind::StatesInOrder;
      lua_getfield(L, -1, "name");
      e.name = lua_tostring(L, -1);
      lua_pop(L, 1);
      lua_getfield(L, -1, "states");
      static const std::vector<std::string> kStates = {"Init", "Forward", "AfterInfoGatherForward", "PreInspection",
                                                       "Inspection", "Backward", "AfterInfoGatherBackward", "Stop",
                                                       "Takeoff", "GoTo", "Hold", "Land", "Landed", "Autonomy"};
      const lua_Integer m = luaL_len(L, -1);
      for (lua_Integer j = 1; j <= m; ++j) {
        lua_rawgeti(L, -1, j);
        const std::string st = lua_tostring(L, -1);
        lua_pop(L, 1);
        if (std::find(kStates.begin(), kStates.end(), st) == kStates.end())
          throw InputError(key + ".states[" + std::to_string(j) + "]: unknown state '" + st + "'" + didYouMean(st, kStates));
        e.states.push_back(st);
      }
      lua_pop(L, 1);
    } else if (kind == "predicate") {
      e.temporal = Temporal::AtEnd;
      readPredicate(L, -1, key, e);
    } else if (kind == "always" || kind == "eventually") {
      e.temporal = kind == "always" ? Temporal::Always : Temporal::Eventually;
      lua_getfield(L, -1, "name");
      e.name = lua_tostring(L, -1);
      lua_pop(L, 1);
      lua_getfield(L, -1, "pred");
      readPredicate(L, -1, key + ".pred", e);
      lua_pop(L, 1);
      if (e.signal == Signal::MappedFraction)
        throw InputError(where + ": " + key + ": " + e.name + ": the map is judged at the end of the run; write " +
                         "the comparison without " + kind + "()");
    } else {
      throw InputError(key + ": expected an expectation such as no_collision(), max_drift(\"x\"):below(0.05) or "
                             "always(separation_to_people():above(1.0)), got " + luaTypeAndValue(L, -1));
    }
    ld.def.expects.push_back(e);
    lua_pop(L, 1);
  }
  return 0;
}

int lMatrix(lua_State* L, Loader& ld) {
  TableReader t(L, 1, "matrix");
  lua_pushnil(L);
  while (lua_next(L, 1) != 0) {
    if (lua_type(L, -2) != LUA_TSTRING) throw InputError("matrix: axes are named, e.g. matrix { wind = {0, 2.3} }");
    const std::string axis = lua_tostring(L, -2);
    if (!lua_istable(L, -1)) throw InputError("matrix." + axis + ": expected a list of values");
    std::vector<std::string> values;
    const lua_Integer n = luaL_len(L, -1);
    for (lua_Integer i = 1; i <= n; ++i) {
      lua_rawgeti(L, -1, i);
      if (lua_type(L, -1) == LUA_TNUMBER) values.push_back(formatNumber(lua_tonumber(L, -1)));
      else if (lua_type(L, -1) == LUA_TSTRING || lua_type(L, -1) == LUA_TBOOLEAN) values.push_back(luaL_tolstring(L, -1, nullptr)), lua_pop(L, 1);
      else throw InputError("matrix." + axis + "[" + std::to_string(i) + "]: expected a number, string or boolean");
      lua_pop(L, 1);
    }
    if (values.empty()) throw InputError("matrix." + axis + ": needs at least one value");
    ld.def.matrix[axis] = values;
    lua_pop(L, 1);
  }
  return 0;
}

template <int (*F)(lua_State*, Loader&)>
int bound(lua_State* L) {
  return guardedCall(L, [](lua_State* s) { return F(s, loaderOf(s)); });
}

}  // namespace

std::string assetsDir() {
  if (const char* env = std::getenv("ADIT_ASSETS"); env != nullptr && *env != '\0') return env;
  return ADIT_SOURCE_DIR "/assets";
}

ScenarioDef loadScenario(const std::string& path, const Overrides& overrides, std::uint64_t seed) {
  if (!fs::is_regular_file(path)) throw InputError(path + ": no such scenario file");
  Loader ld;
  ld.def.file = path;
  ld.def.name = fs::path(path).stem().string();
  ld.overrides = overrides;
  ld.dir = fs::path(path).parent_path();
  LuaPtr state = newSandboxedState();
  lua_State* L = state.get();
  if (luaL_loadbufferx(L, kPrelude, std::strlen(kPrelude), "=adit", "t") != LUA_OK || lua_pcall(L, 0, 0, 0) != LUA_OK)
    throw std::logic_error(std::string("scenario prelude: ") + lua_tostring(L, -1));
  static const luaL_Reg api[] = {{"scenario", bound<lScenario>}, {"param", bound<lParam>},
                                 {"vehicle", bound<lVehicle>},   {"tunnel", bound<lTunnel>},
                                 {"prop", bound<lProp>},         {"mesh", bound<lMesh>},
                                 {"person", bound<lPerson>},     {"forklift", bound<lForklift>},
                                 {"fan", bound<lFan>},           {"drone", bound<lDrone>},
                                 {"mission", bound<lMission>},   {"expect", bound<lExpect>},
                                 {"matrix", bound<lMatrix>},     {"sensors", bound<lSensors>},
                                 {"mapping", bound<lMapping>},   {"planner", bound<lPlanner>},
                                 {nullptr, nullptr}};
  lua_pushglobaltable(L);
  lua_pushlightuserdata(L, &ld);
  luaL_setfuncs(L, api, 1);
  lua_pop(L, 1);
  // math.random draws from a fixed seed so a scenario file always builds the same world;
  // sampled distributions take the run's seed (scripting issue).
  luaL_dostring(L, "math.randomseed(0)");
  // Distributions draw from the run's seed, apart from the world's streams.
  Sampler sampler{seed ^ 0x5343454e4152494full, &ld.def.parameters};
  installSampler(L, &sampler);
  lockGlobalReads(L);  // a misspelt function or variable is an error with a suggestion

  if (luaL_loadfilex(L, path.c_str(), "t") != LUA_OK) throw InputError(lua_tostring(L, -1));
  if (lua_pcall(L, 0, 0, 0) != LUA_OK) {
    if (memoryBudgetExceeded(L))
      throw InputError(path + ": memory budget exceeded (" + std::to_string(LuaBudget{}.max_memory_bytes >> 20) +
                       " MiB) while loading the scenario");
    const char* msg = lua_tostring(L, -1);
    throw InputError(msg != nullptr ? msg : path + ": error object is not a string");
  }
  for (const auto& [k, v] : overrides) {
    if (!ld.declared_params.count(k)) {
      std::vector<std::string> names(ld.declared_params.begin(), ld.declared_params.end());
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      throw InputError(path + ": --set " + k + "=" + v + ": the scenario has no parameter '" + k + "'" +
                       didYouMean(k, names) + (list.empty() ? "; it declares none" : "; its parameters: " + list));
    }
  }
  if (!ld.have_drone) throw InputError(path + ": no drone { vehicle = ..., start = {...} } in the scenario");
  const std::string meshes = assetsDir() + "/meshes/";
  ld.def.world.appearance = {meshes + "person.obj", meshes + "forklift.obj", meshes + "drone.obj", meshes + "fan.obj"};
  if (!ld.have_mission) throw InputError(path + ": no mission { ... } in the scenario");
  for (const MissionStepDef& m : ld.def.mission)
    if (m.kind == StepKind::Autonomy && !ld.def.sensors.depth.enabled)
      throw InputError(path + ": mission step autonomy \"" + m.behaviour +
                       "\" maps with the depth camera, which sensors { depth = { enabled = false } } turns off");
  for (const ExpectDef& e : ld.def.expects) {
    if (e.signal != Signal::MappedFraction || e.kind != ExpectDef::Kind::Predicate) continue;
    std::vector<std::string> names;
    for (const PropDef& p : ld.def.world.props) names.push_back(p.name);
    if (std::find(names.begin(), names.end(), e.target) == names.end())
      throw InputError(e.where + ": " + e.name + ": no prop named '" + e.target + "'" + didYouMean(e.target, names));
    const PropDef& p = ld.def.world.props[static_cast<std::size_t>(std::find(names.begin(), names.end(), e.target) - names.begin())];
    if (p.shape != PropShape::Box) throw InputError(e.where + ": " + e.name + ": only box props can be judged");
    if (!ld.def.sensors.depth.enabled || !ld.def.mapping.enabled)
      throw InputError(e.where + ": " + e.name + ": needs the depth camera and mapping on");
  }
  // The planner's zigzag spacing follows the depth camera's field of view.
  ld.def.planner.camera_hfov_deg = ld.def.sensors.depth.camera.hfov_deg;
  ld.def.planner.camera_vfov_deg = ld.def.sensors.depth.camera.vfov_deg;
  ExpectDef done;
  done.kind = ExpectDef::Kind::MissionCompleted;
  done.name = "mission_completed";
  done.where = path;
  ld.def.expects.push_back(done);
  return std::move(ld.def);
}

}  // namespace adit
