#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <set>

#include "autonomy/seed_tree.hpp"
#include "engine/materials.hpp"
#include "engine/mesh.hpp"
#include "scripting/distributions.hpp"
#include "scripting/lua_state.hpp"
#include "scripting/scenario_def.hpp"
#include "scripting/script.hpp"
#include "scripting/table_reader.hpp"
#include "script_state.hpp"

namespace adit {
namespace fs = std::filesystem;

namespace {

const char* const kPrelude =
#include "prelude.lua.inc"
    ;

}  // namespace

struct Loader {
  ScenarioDef def;
  Overrides overrides;
  std::set<std::string> declared_params;
  std::vector<VehicleDef> vehicles;
  fs::path dir;
  ScriptState* st = nullptr;
  KeyOverrides keys;
  int max_draws = 1000;
  bool have_scenario = false, have_drone = false, have_mission = false, have_tunnel = false;
};

namespace {

ScriptState& stateOf(lua_State* L) { return *static_cast<ScriptState*>(lua_touserdata(L, lua_upvalueindex(1))); }

std::string whereNow(lua_State* L) {
  luaWhereUser(L);
  std::string w = lua_tostring(L, -1);
  lua_pop(L, 1);
  if (w.size() >= 2) w.resize(w.size() - 2);
  return w;
}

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
  p.wait_for_start = t.boolean("wait_for_start", false);
  return p;
}

std::string readMaterial(TableReader& t, const char* key, const std::string& fallback) {
  const std::string m = t.string(key, fallback);
  if (m.empty() && fallback.empty()) return m;  // optional, and not given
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
  ld.max_draws = t.integer("max_draws", ld.max_draws);
  ld.def.near_miss_m = t.positive("near_miss", ld.def.near_miss_m);
  if (ld.max_draws < 1 || ld.max_draws > 1000000) throw InputError(t.keyPath("max_draws") + ": expected 1..1000000");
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
  if (t.push("vio") != LUA_TNIL) {
    TableReader b(L, -1, path + ".vio");
    v.vio_wander_m = b.number("wander_m", v.vio_wander_m);
    v.vio_wander_time_s = b.positive("wander_time_s", v.vio_wander_time_s);
    v.vio_latency_s = b.number("latency_s", v.vio_latency_s);
    b.finish();
    if (!(v.vio_wander_m >= 0 && v.vio_wander_m < 10)) throw InputError(path + ".vio.wander_m: expected 0..10 m");
    if (!(v.vio_latency_s >= 0 && v.vio_latency_s <= 1)) throw InputError(path + ".vio.latency_s: expected 0..1 s");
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
  std::sort(names.begin(), names.end());  // directory order is not defined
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
  VehicleDef v = readVehicle(L, -1, "vehicle");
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

// A mesh file named by `key`, next to the scenario or in assets/; read once here, so a file
// that does not load is an error at this line.
std::string meshFileAt(const Loader& ld, TableReader& t, const char* key) {
  const std::string file = t.string(key, "");
  fs::path f = ld.dir / file;
  if (!fs::exists(f)) f = fs::path(assetsDir()) / file;
  if (file.empty() || !fs::exists(f))
    throw InputError(t.keyPath(key) + ": no such file \"" + file + "\" next to the scenario or in assets/");
  loadMeshFile(f.string());
  return f.string();
}

// `scale = s` or `scale = {x, y, z}`.
Eigen::Vector3d readScale(lua_State* L, TableReader& t, const Eigen::Vector3d& fallback) {
  if (t.push("scale") == LUA_TNUMBER) {
    const Eigen::Vector3d v = Eigen::Vector3d::Constant(lua_tonumber(L, -1));
    lua_pop(L, 1);
    return v;
  }
  lua_pop(L, 1);
  return t.vec3("scale", fallback);
}

int lTunnel(lua_State* L, Loader& ld) {
  if (ld.have_tunnel) throw InputError("tunnel { } given twice (one tunnel per scenario)");
  ld.def.where_of["tunnel"] = whereNow(L);
  TableReader t(L, 1, "tunnel");
  TunnelDef d;
  if (t.has("mesh")) {  // a modelled or surveyed tunnel
    d.mesh_file = meshFileAt(ld, t, "mesh");
    d.mesh_scale = readScale(L, t, d.mesh_scale);
    for (const char* k : {"profile", "segments", "dead_end", "chunk_length"})
      if (t.has(k)) throw InputError(t.keyPath(k) + ": a mesh tunnel takes its shape from the mesh; leave out " + k);
  }
  d.profile = readProfile(L, t);
  if (!d.mesh_file.empty()) {
    lua_pushnil(L);  // no segments: skip the sweep
  } else if (t.push("segments") != LUA_TTABLE) {
    lua_pop(L, 1);
    throw InputError("tunnel.segments: expected a list such as {straight(20), bend{radius = 30, angle = 15}}");
  }
  const lua_Integer n = lua_istable(L, -1) ? luaL_len(L, -1) : 0;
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
  if (t.push("galleries") != LUA_TNIL) {
    if (!lua_istable(L, -1) || !kindOf(L, -1).empty())
      throw InputError("tunnel.galleries: expected a list such as { gallery { at = 15, side = \"left\", length = 8 } }");
    for (lua_Integer i = 1; i <= luaL_len(L, -1); ++i) {
      lua_rawgeti(L, -1, i);
      const std::string key = "tunnel.galleries[" + std::to_string(i) + "]";
      if (kindOf(L, -1) != "gallery") throw InputError(key + ": expected gallery { at = ..., side = ..., length = ... }");
      TableReader g(L, -1, key);
      GalleryDef gd;
      gd.at_m = g.number("at");
      const std::string side = g.string("side", "left");
      if (side != "left" && side != "right")
        throw InputError(g.keyPath("side") + ": expected \"left\" or \"right\", got \"" + side + "\"" +
                         didYouMean(side, {"left", "right"}));
      gd.side = side == "left" ? 1 : -1;
      gd.length_m = g.positive("length", gd.length_m);
      gd.width_m = g.positive("width", gd.width_m);
      gd.height_m = g.positive("height", gd.height_m);
      gd.dead_end = g.boolean("dead_end", gd.dead_end);
      gd.material = readMaterial(g, "material", "");
      g.finish();
      d.galleries.push_back(gd);
      lua_pop(L, 1);
    }
  }
  lua_pop(L, 1);
  d.material = readMaterial(t, "material", d.material);
  if (t.push("materials") != LUA_TNIL) {
    TableReader m(L, -1, "tunnel.materials");
    d.floor_material = readMaterial(m, "floor", "");
    d.wall_material = readMaterial(m, "walls", "");
    d.ceiling_material = readMaterial(m, "ceiling", "");
    d.face_material = readMaterial(m, "face", "");
    m.finish();
  }
  lua_pop(L, 1);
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
  ld.def.where_of[path] = whereNow(L);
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
  ld.def.where_of[path] = whereNow(L);
  TableReader t(L, 1, path);
  PropDef p;
  p.shape = PropShape::Mesh;
  const std::string file = t.string("file", "");
  if (file.empty()) throw InputError(t.keyPath("file") + ": missing (a mesh file path is required)");
  p.mesh_file = meshFileAt(ld, t, "file");
  p.name = t.string("name", fs::path(file).stem().string());
  p.p_W = t.vec3("at", p.p_W);
  p.yaw_deg = t.number("yaw", 0.0);
  p.material = readMaterial(t, "material", p.material);
  p.scale = readScale(L, t, p.scale);
  if (!(p.scale.minCoeff() > 0)) throw InputError(t.keyPath("scale") + ": must be positive");
  t.finish();
  ld.def.world.props.push_back(p);
  return 0;
}

int lPerson(lua_State* L, Loader& ld) {
  const std::string path = "person[" + std::to_string(ld.def.world.persons.size() + 1) + "]";
  ld.def.where_of[path] = whereNow(L);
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
  ld.def.where_of[path] = whereNow(L);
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
  f.speed_mps = t.number("speed");
  f.ref_distance_m = t.positive("ref_distance", f.ref_distance_m);
  f.outlet_radius_m = t.positive("radius", f.outlet_radius_m);
  f.spread_rate = t.positive("spread", f.spread_rate);
  f.turbulence_intensity = t.number("turbulence", f.turbulence_intensity);
  f.turbulence_time_s = t.positive("turbulence_time", f.turbulence_time_s);
  f.turbulence_lateral = t.number("turbulence_lateral", f.turbulence_lateral);
  f.on_at_s = t.number("on_at", 0.0);
  if (!t.boolean("on", true)) {  // off until a scenario event switches it on
    if (t.has("on_at")) throw InputError(t.keyPath("on") + ": give either on = false or on_at, not both");
    f.on_at_s = std::numeric_limits<double>::infinity();
  }
  t.finish();
  validateFan(f, path);  // the engine's checks, here with the fan's line
  f.dir_W.normalize();
  ld.def.world.fans.push_back(f);
  return 0;
}

int lDrone(lua_State* L, Loader& ld) {
  if (ld.have_drone) throw InputError("drone { } given twice (one vehicle per scenario)");
  ld.def.where_of["drone"] = whereNow(L);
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
    throw InputError(t.keyPath("view") + ": expected \"top\" (x-y) or \"side\" (x-z), got \"" + ld.def.plot.view + "\"" +
                     didYouMean(ld.def.plot.view, {"top", "side"}));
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
  p.walkway_pass_m = t.number("walkway_pass", p.walkway_pass_m);
  if (p.walkway_pass_m < 0) throw InputError(t.keyPath("walkway_pass") + ": must be >= 0 (0 = off)");
  t.finish();
  return 0;
}

// ---- mission and expectations ----------------------------------------------------------------

// A step as its constructor made it (takeoff(1), go_to{...}): checked here, at the line that
// made it, and kept by index.
MissionStepDef readStep(lua_State* L, int index, const std::string& kind, const std::string& key) {
  TableReader s(L, index, key);
  MissionStepDef m;
  if (kind != "yaw") m.yaw_deg = s.number("yaw", m.yaw_deg);
  if (kind == "takeoff") {
    m.kind = StepKind::Takeoff;
    m.height_m = s.positive("height", m.height_m);
    m.speed_mps = s.positive("speed", 0.5);
  } else if (kind == "go_to") {
    m.kind = StepKind::GoTo;
    m.target_W = s.vec3("at");
    m.speed_mps = s.positive("speed", m.speed_mps);
    m.tolerance_m = s.positive("tolerance", m.tolerance_m);
    m.through_walls = s.boolean("through_walls", false);
    m.measure_drift = s.boolean("measure_drift", false);
  } else if (kind == "hold") {
    m.kind = StepKind::Hold;
    m.duration_s = s.positive("duration", 1.0);
    m.settle_s = s.number("settle", 0.0);
    if (!(m.settle_s >= 0)) throw InputError(s.keyPath("settle") + ": expected seconds >= 0");
  } else if (kind == "land") {
    m.kind = StepKind::Land;
    m.speed_mps = s.positive("speed", 0.4);
  } else if (kind == "yaw") {
    m.kind = StepKind::Yaw;
    m.yaw_deg = s.number("to");
    m.yaw_rate_dps = s.positive("rate", m.yaw_rate_dps);
  } else if (kind == "look_around") {
    m.kind = StepKind::LookAround;
    m.yaw_rate_dps = s.positive("rate", m.yaw_rate_dps);
  } else if (kind == "autonomy") {
    m.kind = StepKind::Autonomy;
    m.behaviour = s.string("behaviour", "");
    if (m.behaviour != "tunnel_inspection")
      throw InputError("autonomy \"" + m.behaviour + "\": unknown behaviour" +
                       didYouMean(m.behaviour, {"tunnel_inspection"}) + "; there is \"tunnel_inspection\"");
  } else {
    throw std::logic_error("readStep: unknown kind " + kind);
  }
  s.finish({"__name", "__step", "__where"});
  return m;
}

// __adit_step(kind, table): the prelude's step constructors end here.
int lStep(lua_State* L) {
  ScriptState& st = stateOf(L);
  return guardedCall(L, [&st](lua_State* s) {
    const std::string kind = luaL_checkstring(s, 1);
    luaL_checktype(s, 2, LUA_TTABLE);
    const int n = static_cast<int>(st.steps.size());
    MissionStepDef m = readStep(s, 2, kind, kind + "#" + std::to_string(n + 1));
    luaWhereUser(s);
    std::string where = lua_tostring(s, -1);
    lua_pop(s, 1);
    if (where.size() >= 2) where.resize(where.size() - 2);  // "file:line: " -> "file:line"
    m.where = where;
    if (m.kind == StepKind::Autonomy) {
      if (st.loader == nullptr && !st.autonomy_planned)
        throw InputError("autonomy \"" + m.behaviour + "\" made inside a mission function: make it while the scenario "
                         "loads (e.g. local inspect = autonomy \"" + m.behaviour + "\" at the top of the file) so the "
                         "planner and the map are set up for the run");
      st.autonomy_planned = true;
    }
    st.steps.push_back(m);
    lua_pushinteger(s, n);
    lua_setfield(s, 2, "__step");
    lua_pushstring(s, where.c_str());
    lua_setfield(s, 2, "__where");
    lua_pushvalue(s, 2);
    return 1;
  });
}

// Checks a mission tree (steps, sequence, parallel, wait, wait_until, functions).
void checkMissionTree(lua_State* L, int index, const std::string& key, Loader& ld, int depth) {
  index = lua_absindex(L, index);
  if (depth > 64) throw InputError(key + ": steps nested deeper than 64 (a sequence inside itself?)");
  if (lua_type(L, index) == LUA_TFUNCTION) return;
  const std::string kind = kindOf(L, index);
  lua_getfield(L, index, "__step");
  const bool is_step = lua_isinteger(L, -1);
  lua_pop(L, 1);
  if (is_step) return;
  if (kind == "wait") {
    TableReader w(L, index, key + " wait");
    const double d = w.number("duration");
    if (!(d >= 0)) throw InputError(key + ": wait(seconds): expected a duration >= 0");
    lua_pushnumber(L, d);  // a sampled duration is fixed for the run
    lua_setfield(L, index, "duration");
    return;
  }
  if (kind == "wait_until") return;
  if (kind == "sequence" || kind == "parallel" || (depth == 0 && kind.empty() && lua_istable(L, index))) {
    const lua_Integer n = luaL_len(L, index);
    for (lua_Integer i = 1; i <= n; ++i) {
      lua_rawgeti(L, index, i);
      const std::string sub = depth == 0 ? key + "[" + std::to_string(i) + "]" : key + "." + kind + "[" + std::to_string(i) + "]";
      if (lua_type(L, -1) != LUA_TFUNCTION && !lua_istable(L, -1))
        throw InputError(sub + ": expected a mission step (takeoff, go_to, hold, yaw, look_around, wait, land, "
                               "autonomy, sequence, parallel) or a function, got " + luaTypeAndValue(L, -1));
      checkMissionTree(L, -1, sub, ld, depth + 1);
      lua_pop(L, 1);
    }
    if (depth == 0 && n == 0) throw InputError("mission { }: at least one step is needed");
    return;
  }
  throw InputError(key + ": expected a mission step (takeoff, go_to, hold, yaw, look_around, wait, land, autonomy, "
                         "sequence, parallel) or a function, got " + luaTypeAndValue(L, index));
}

int lMission(lua_State* L, Loader& ld) {
  if (ld.have_mission) throw InputError("mission { } given twice");
  if (!lua_istable(L, 1) || !kindOf(L, 1).empty())
    throw InputError("mission { ... }: expected a list of steps, e.g. mission { takeoff(1), hold(5), land() }");
  checkMissionTree(L, 1, "mission", ld, 0);
  lua_pushstring(L, "sequence");
  lua_setfield(L, 1, "__kind");
  lua_pushvalue(L, 1);
  ld.st->mission_ref = luaL_ref(L, LUA_REGISTRYINDEX);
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
      {"intrinsic_drift", Signal::IntrinsicDrift},
      {"mapped_fraction", Signal::MappedFraction},
      {"battery_left_pct", Signal::BatteryLeftPct},
      {"state", Signal::State}};
  for (const auto& [name, s] : kSignals)
    if (name == id) return s;
  throw InputError(key + ": unknown signal '" + id + "'");
}

const std::vector<std::string>& stateNames() {
  static const std::vector<std::string> kStates = {"Init", "Forward", "AfterInfoGatherForward", "PreInspection",
                                                   "Inspection", "Backward", "AfterInfoGatherBackward", "Stop",
                                                   "Takeoff", "GoTo", "Hold", "Land", "Landed", "Autonomy",
                                                   "Yaw", "LookAround", "Wait"};
  return kStates;
}

void readPredicate(lua_State* L, int index, const std::string& key, ExpectDef& e) {
  TableReader p(L, index, key);
  if (p.has("check")) {  // a user function
    e.kind = ExpectDef::Kind::UserCheck;
    e.check = p.integer("check", -1);
    if (e.name.empty()) e.name = p.string("name", "");
    p.finish({"name"});
    return;
  }
  e.signal = signalFromId(p.string("signal", ""), key);
  const std::string op = p.string("op", "<");
  e.op = op == "<" ? CompareOp::Less : op == "<=" ? CompareOp::LessEq : op == ">" ? CompareOp::Greater : CompareOp::GreaterEq;
  e.threshold = p.number("value");
  e.target = p.string("arg", "");
  if (e.name.empty()) e.name = p.string("name", "");
  p.finish({"name"});
  if (e.signal == Signal::State && std::find(stateNames().begin(), stateNames().end(), e.target) == stateNames().end())
    throw InputError(key + ": state \"" + e.target + "\": no such state" + didYouMean(e.target, stateNames()));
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
      const std::vector<std::string>& kStates = stateNames();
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
    } else if (kind == "always" || kind == "eventually" || kind == "never" || kind == "within") {
      e.temporal = kind == "always" ? Temporal::Always : kind == "eventually" ? Temporal::Eventually
                 : kind == "never" ? Temporal::Never : Temporal::Within;
      lua_getfield(L, -1, "name");
      e.name = lua_tostring(L, -1);
      lua_pop(L, 1);
      lua_getfield(L, -1, "seconds");
      e.within_s = lua_tonumber(L, -1);
      lua_pop(L, 1);
      lua_getfield(L, -1, "pred");
      readPredicate(L, -1, key + ".pred", e);
      lua_pop(L, 1);
      if (e.signal == Signal::MappedFraction)
        throw InputError(where + ": " + key + ": " + e.name + ": the map is judged at the end of the run; write " +
                         "the comparison without " + kind + "()");
    } else {
      throw InputError(key + ": expected an expectation such as no_collision(), max_drift(\"x\"):below(0.05), "
                             "always(separation_to_people():above(1.0)) or check(name, function), got " +
                       luaTypeAndValue(L, -1));
    }
    ld.def.expects.push_back(e);
    lua_pop(L, 1);
  }
  return 0;
}

std::string matrixValue(lua_State* L, int index, const std::string& key) {
  if (lua_type(L, index) == LUA_TNUMBER) return formatNumber(lua_tonumber(L, index));
  if (lua_type(L, index) == LUA_TSTRING) return lua_tostring(L, index);
  if (lua_type(L, index) == LUA_TBOOLEAN) return lua_toboolean(L, index) ? "true" : "false";
  throw InputError(key + ": expected a number, string or boolean, got " + luaTypeAndValue(L, index));
}

int lMatrix(lua_State* L, Loader& ld) {
  if (!ld.def.matrix.empty()) throw InputError("matrix { } given twice");
  ld.def.where_of["matrix"] = whereNow(L);
  TableReader t(L, 1, "matrix");
  lua_pushnil(L);
  while (lua_next(L, 1) != 0) {
    if (lua_type(L, -2) != LUA_TSTRING) throw InputError("matrix: axes are named, e.g. matrix { wind = {0, 2.3} }");
    const std::string axis = lua_tostring(L, -2);
    if (axis == "exclude" || axis == "table") {
      lua_pop(L, 1);
      continue;
    }
    if (!lua_istable(L, -1)) throw InputError("matrix." + axis + ": expected a list of values");
    std::vector<std::string> values;
    const lua_Integer n = luaL_len(L, -1);
    for (lua_Integer i = 1; i <= n; ++i) {
      lua_rawgeti(L, -1, i);
      const std::string v = matrixValue(L, -1, "matrix." + axis + "[" + std::to_string(i) + "]");
      if (std::find(values.begin(), values.end(), v) != values.end())
        throw InputError("matrix." + axis + "[" + std::to_string(i) + "]: " + v + " is listed twice");
      values.push_back(v);
      lua_pop(L, 1);
    }
    if (values.empty()) throw InputError("matrix." + axis + ": needs at least one value");
    ld.def.matrix[axis] = values;
    lua_pop(L, 1);
  }
  if (ld.def.matrix.empty()) throw InputError("matrix { }: needs at least one axis, e.g. matrix { wind = {0, 2.3} }");
  if (lua_getfield(L, 1, "table") != LUA_TNIL) {
    if (!lua_istable(L, -1))
      throw InputError("matrix.table: expected a list of metric names, e.g. { \"max_drift_m.x\", \"max_drift_m.y\" }");
    const lua_Integer n = luaL_len(L, -1);
    for (lua_Integer i = 1; i <= n; ++i) {
      lua_rawgeti(L, -1, i);
      const std::string key = "matrix.table[" + std::to_string(i) + "]";
      if (lua_type(L, -1) != LUA_TSTRING) throw InputError(key + ": expected a metric name such as \"max_drift_m.x\"");
      ld.def.matrix_table.push_back(lua_tostring(L, -1));  // checked against the report: checkTableMetrics
      lua_pop(L, 1);
    }
  }
  lua_pop(L, 1);
  if (lua_getfield(L, 1, "exclude") != LUA_TNIL) {
    if (!lua_istable(L, -1)) throw InputError("matrix.exclude: expected a list of combinations, e.g. {{wind = 0, fan = \"off\"}}");
    const lua_Integer n = luaL_len(L, -1);
    for (lua_Integer i = 1; i <= n; ++i) {
      const std::string key = "matrix.exclude[" + std::to_string(i) + "]";
      lua_rawgeti(L, -1, i);
      if (!lua_istable(L, -1)) throw InputError(key + ": expected a table of axis = value");
      std::map<std::string, std::string> combo;
      lua_pushnil(L);
      while (lua_next(L, -2) != 0) {
        if (lua_type(L, -2) != LUA_TSTRING) throw InputError(key + ": expected axis = value pairs");
        const std::string axis = lua_tostring(L, -2);
        std::vector<std::string> axes;
        for (const auto& kv : ld.def.matrix) axes.push_back(kv.first);
        const auto it = ld.def.matrix.find(axis);
        if (it == ld.def.matrix.end()) throw InputError(key + ": no axis '" + axis + "'" + didYouMean(axis, axes));
        const std::string v = matrixValue(L, -1, key + "." + axis);
        if (std::find(it->second.begin(), it->second.end(), v) == it->second.end())
          throw InputError(key + "." + axis + ": " + v + " is not one of the axis' values");
        combo[axis] = v;
        lua_pop(L, 1);
      }
      if (combo.empty()) throw InputError(key + ": an empty combination would exclude everything");
      ld.def.matrix_exclude.push_back(combo);
      lua_pop(L, 1);
    }
  }
  lua_pop(L, 1);
  return 0;
}

template <int (*F)(lua_State*, Loader&)>
int bound(lua_State* L) {
  ScriptState& st = stateOf(L);
  return guardedCall(L, [&st](lua_State* s) {
    if (st.loader == nullptr)
      throw InputError("this function builds the scenario while it loads; it cannot be called from a mission function");
    return F(s, *st.loader);
  });
}

// __adit_reject(reason): a require(condition, reason) failed; the loader redraws.
int lReject(lua_State* L) {
  ScriptState& st = stateOf(L);
  const char* reason = luaL_checkstring(L, 1);
  if (st.loader == nullptr) return luaL_error(L, "require(condition, reason) is checked while the scenario loads");
  st.rejected = true;
  st.reject_reason = reason;
  luaWhereUser(L);
  st.reject_where = lua_tostring(L, -1);
  lua_pop(L, 1);
  if (st.reject_where.size() >= 2) st.reject_where.resize(st.reject_where.size() - 2);
  return luaL_error(L, "sample rejected: %s", reason);
}

// __adit_module(name): require("name") of a Lua module next to the scenario or in assets/.
int lModule(lua_State* L) {
  ScriptState& st = stateOf(L);
  return guardedCall(L, [&st](lua_State* s) {
    const std::string name = luaL_checkstring(s, 1);
    if (st.loader == nullptr) throw InputError("require(\"" + name + "\"): modules are loaded while the scenario loads");
    bool ok = !name.empty() && name.front() != '.' && name.back() != '.';
    for (char c : name) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-');
    if (!ok || name.find("..") != std::string::npos)
      throw InputError("require(\"" + name + "\"): a module name has letters, digits, '_', '-' and dots between "
                       "folders (no paths)");
    std::string rel = name;
    std::replace(rel.begin(), rel.end(), '.', '/');
    rel += ".lua";
    lua_getfield(s, LUA_REGISTRYINDEX, "adit.modules");
    if (lua_getfield(s, -1, name.c_str()) != LUA_TNIL) return 1;  // loaded before: the same value
    lua_pop(s, 1);
    const fs::path here = st.loader->dir / rel, shared = fs::path(assetsDir()) / rel;
    const fs::path file = fs::is_regular_file(here) ? here : shared;
    if (!fs::is_regular_file(file))
      throw InputError("require(\"" + name + "\"): no module " + here.string() + " (next to the scenario) or " +
                       shared.string() + " (assets)");
    lua_pushboolean(s, 1);  // a module that requires itself sees true, not a loop
    lua_setfield(s, -2, name.c_str());
    if (luaL_loadfilex(s, file.string().c_str(), "t") != LUA_OK) throw InputError(lua_tostring(s, -1));
    lua_call(s, 0, 1);
    if (lua_isnil(s, -1)) {
      lua_pop(s, 1);
      lua_pushboolean(s, 1);
    }
    lua_pushvalue(s, -1);
    lua_setfield(s, -3, name.c_str());
    return 1;
  });
}

int lDidYouMean(lua_State* L) {
  const std::string word = luaL_checkstring(L, 1);
  std::vector<std::string> list;
  if (lua_istable(L, 2))
    for (lua_Integer i = 1; i <= luaL_len(L, 2); ++i) {
      lua_rawgeti(L, 2, i);
      if (lua_type(L, -1) == LUA_TSTRING) list.emplace_back(lua_tostring(L, -1));
      lua_pop(L, 1);
    }
  lua_pushstring(L, didYouMean(word, list).c_str());
  return 1;
}

void setNameSet(lua_State* L, const char* field, const std::vector<std::string>& names) {
  lua_newtable(L);
  for (const auto& n : names) {
    lua_pushboolean(L, 1);
    lua_setfield(L, -2, n.c_str());
  }
  lua_setfield(L, -2, field);
}

struct Draw {
  std::unique_ptr<ScriptState> st;
  ScenarioDef def;
};

// One load of the scenario file with the samples of draw `draw`. A failed require() leaves
// st->rejected set and def empty.
Draw loadOnce(const std::string& path, const Overrides& overrides, std::uint64_t seed, int draw, const LuaBudget& budget,
              int* max_draws) {
  Loader ld;
  ld.def.file = path;
  ld.def.name = fs::path(path).stem().string();
  ld.overrides = overrides;
  ld.dir = fs::path(path).parent_path();
  auto st = std::make_unique<ScriptState>();
  st->file = path;
  st->budget = budget;
  st->loader = &ld;
  ld.st = st.get();
  st->L = newSandboxedState(budget);
  lua_State* L = st->L.get();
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
                                 {"mocap", bound<lMocap>},       {"plot", bound<lPlot>},
                                 {"__adit_step", lStep},         {"__adit_reject", lReject},
                                 {"__adit_module", lModule},     {"__adit_did_you_mean", lDidYouMean},
                                 {nullptr, nullptr}};
  lua_pushglobaltable(L);
  lua_pushlightuserdata(L, st.get());
  luaL_setfuncs(L, api, 1);
  lua_pop(L, 1);
  lua_newtable(L);
  lua_setfield(L, LUA_REGISTRYINDEX, "adit.modules");
  lua_newtable(L);  // filled in once the world is known
  lua_setglobal(L, "__adit_names");
  // math.random draws from a fixed seed so a scenario file always builds the same world;
  // distributions draw from the run's seed (and the draw), apart from the world's streams.
  luaL_dostring(L, "math.randomseed(0)");
  st->sampler = Sampler{childSeed(streamSeed(seed, Stream::Sampler), static_cast<std::uint64_t>(draw)),
                        &ld.def.parameters};
  installSampler(L, &st->sampler);
  ld.keys.values = &ld.overrides;
  installOverrides(L, &ld.keys);
  lockGlobalReads(L);  // a misspelt function or variable is an error with a suggestion

  if (luaL_loadfilex(L, path.c_str(), "t") != LUA_OK) throw InputError(lua_tostring(L, -1));
  budgetEnter(L);
  const int rc = lua_pcall(L, 0, 0, 0);
  budgetLeave(L);
  *max_draws = ld.max_draws;
  if (st->rejected) return Draw{std::move(st), {}};  // even if the scenario caught the error
  if (rc != LUA_OK) {
    const std::string msg = luaFailure(L, -1);
    throw InputError(memoryBudgetExceeded(L) ? path + ": " + msg + " while loading the scenario" : msg);
  }
  for (const auto& [k, v] : overrides) {
    if (ld.declared_params.count(k) || ld.keys.used(k)) continue;
    std::vector<std::string> names(ld.declared_params.begin(), ld.declared_params.end());
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    for (const auto& n : ld.keys.paths) names.push_back(n);
    throw InputError(path + ": --set " + k + "=" + v + ": the scenario has no parameter or key '" + k + "'" +
                     didYouMean(k, names) + (list.empty() ? "; it declares no param()" : "; its parameters: " + list) +
                     " (any key it sets can be overridden by its path, e.g. tunnel.profile.width)");
  }
  for (const auto& [axis, values] : ld.def.matrix) {
    if (ld.declared_params.count(axis) || ld.keys.paths.count(axis)) continue;
    std::vector<std::string> names(ld.declared_params.begin(), ld.declared_params.end());
    throw InputError(ld.def.where_of["matrix"] + ": matrix." + axis + ": the scenario has no parameter or key '" + axis + "' for this axis" +
                     didYouMean(axis, names) + " (declare it with param(\"" + axis + "\", default))");
  }
  for (const auto& [k, v] : ld.keys.applied) ld.def.parameters.emplace_back(k, v);
  if (!ld.have_drone) throw InputError(path + ": no drone { vehicle = ..., start = {...} } in the scenario");
  const std::string meshes = assetsDir() + "/meshes/";
  ld.def.world.appearance = {meshes + "person.obj", meshes + "forklift.obj", meshes + "drone.obj", meshes + "fan.obj"};
  if (!ld.have_mission) throw InputError(path + ": no mission { ... } in the scenario");
  ld.def.mission = st->steps;
  for (const MissionStepDef& m : ld.def.mission)
    if (m.kind == StepKind::Autonomy && !ld.def.sensors.depth.enabled)
      throw InputError(m.where + ": autonomy \"" + m.behaviour +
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
  // The world's names, for start(), stop(), fan_on() while the mission runs.
  std::vector<std::string> actors, fans;
  for (const PersonDef& p : ld.def.world.persons) actors.push_back(p.name);
  for (const ForkliftDef& f : ld.def.world.forklifts) actors.push_back(f.name);
  for (const FanDef& f : ld.def.world.fans) fans.push_back(f.name);
  lua_getglobal(L, "__adit_names");
  setNameSet(L, "actors", actors);
  setNameSet(L, "fans", fans);
  lua_pop(L, 1);
  lockGlobalWrites(L);
  st->loader = nullptr;
  st->sampler.record = nullptr;  // steps made during the run sample but are not parameters
  installOverrides(L, nullptr);
  return Draw{std::move(st), std::move(ld.def)};
}

}  // namespace

std::string withLocation(const ScenarioDef& def, const std::string& msg) {
  std::string best;
  for (const auto& [key, where] : def.where_of)
    if (msg.rfind(key, 0) == 0 && key.size() > best.size()) best = key;
  return (best.empty() ? def.file : def.where_of.at(best)) + ": " + msg;
}

std::string assetsDir() {
  if (const char* env = std::getenv("ADIT_ASSETS"); env != nullptr && *env != '\0') return env;
  return ADIT_SOURCE_DIR "/assets";
}

ScenarioDef loadScenario(const std::string& path, const Overrides& overrides, std::uint64_t seed) {
  return loadScenario(path, overrides, seed, LuaBudget{});
}

ScenarioDef loadScenario(const std::string& path, const Overrides& overrides, std::uint64_t seed,
                         const LuaBudget& budget) {
  if (!fs::is_regular_file(path)) throw InputError(path + ": no such scenario file");
  // require(condition, reason) rejects a draw of the sampled values; redraw within the budget.
  std::map<std::string, int> rejected;  // "where: reason" -> draws it rejected
  int max_draws = 1000;
  for (int draw = 0;; ++draw) {
    Draw d = loadOnce(path, overrides, seed, draw, budget, &max_draws);
    if (!d.st->rejected) {
      d.def.draws = draw + 1;
      auto reload = [path, overrides, seed, draw, budget]() {
        int unused = 0;
        return loadOnce(path, overrides, seed, draw, budget, &unused).st;
      };
      d.def.script = std::make_shared<ScenarioScript>(std::move(d.st), reload);
      return std::move(d.def);
    }
    ++rejected[d.st->reject_where + ": require(..., \"" + d.st->reject_reason + "\")"];
    if (draw + 1 >= max_draws) {
      auto worst = std::max_element(rejected.begin(), rejected.end(),
                                    [](const auto& a, const auto& b) { return a.second < b.second; });
      std::string msg = worst->first + " rejected " + std::to_string(worst->second) + " of " +
                        std::to_string(draw + 1) + " draws of the sampled values";
      if (rejected.size() > 1) msg += " (other requirements rejected the rest)";
      msg += "; no draw satisfied every require() within the budget (scenario { max_draws = " +
             std::to_string(max_draws) + " }): widen the distributions or relax the requirement";
      throw InputError(msg);
    }
  }
}

}  // namespace adit
