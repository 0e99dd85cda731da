// The world a scenario describes: tunnel, prop, mesh, person, forklift, fan and drone.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "loader.hpp"
#include <filesystem>

#include "engine/materials.hpp"
#include "engine/mesh.hpp"

namespace adit::load {
namespace fs = std::filesystem;
namespace {

ProfileDef readProfile(lua_State* L, TableReader& t) {
  ProfileDef p;
  if (t.push("profile") == LUA_TNIL) {
    lua_pop(L, 1);
    return p;
  }
  const std::string kind = kindOf(L, -1);
  TableReader r(L, -1, "tunnel.profile");
  if (kind == "rectangle")
    p.kind = ProfileKind::Rectangle;
  else if (kind == "horseshoe")
    p.kind = ProfileKind::Horseshoe;
  else if (kind == "circle")
    p.kind = ProfileKind::Circle;
  else
    throw InputError("tunnel.profile: expected rectangle{...}, horseshoe{...} or circle{...}");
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

// Whether path (made canonical: symbolic links and ".." resolved) lies below folder.
bool inside(const fs::path& path, const fs::path& folder) {
  std::error_code ec;
  const fs::path f = fs::weakly_canonical(folder.empty() ? fs::path(".") : folder, ec);
  if (ec) return false;
  auto p = path.begin();
  for (auto q = f.begin(); q != f.end(); ++q, ++p)
    if (p == path.end() || *p != *q) return false;
  return p != path.end();
}

// A mesh file named by `key`, next to the scenario or in assets/ (the caller reads it with
// its frame, so a file that does not load or place is an error at this line). Nothing else
// may be read: a path that leads out of both folders gets one message whether or not there
// is a file, so a scenario cannot probe the file system.
std::string meshFileAt(Loader& ld, TableReader& t, const char* key) {
  const std::string file = t.string(key, "");
  if (file.empty()) throw InputError(t.keyPath(key) + ": missing (a mesh file path is required)");
  const fs::path assets = assetsDir();
  std::error_code ec;
  std::optional<fs::path> found;
  bool outside = true;
  for (const fs::path& folder : {ld.dir, assets}) {
    const fs::path p = fs::weakly_canonical(folder.empty() ? fs::path(file) : folder / file, ec);
    if (ec) continue;
    if (!inside(p, folder)) {
      // A link inside the folder that points out of it is refused as a path out would be.
      if (fs::exists(fs::symlink_status(folder.empty() ? fs::path(file) : folder / file, ec))) break;
      continue;
    }
    outside = false;
    if (fs::exists(p, ec)) {
      found = folder.empty() ? fs::path(file) : folder / file;  // as the user spelt it, for messages
      break;
    }
  }
  if (outside)
    throw InputError(t.keyPath(key) + ": \"" + file +
                     "\" leads outside the scenario's folder and assets/; a scenario reads files only there");
  if (!found) throw InputError(t.keyPath(key) + ": no such file \"" + file + "\" next to the scenario or in assets/");
  if (!fs::is_regular_file(*found, ec))
    throw InputError(t.keyPath(key) + ": \"" + file + "\" is not a regular file (a folder, a device or a pipe)");
  ld.def.inputs.push_back(found->string());
  return found->string();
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

// A mesh's frame: up = "y" (which of the file's axes is up; "file": what it says), scale,
// roll and pitch in degrees.
MeshFrame readMeshFrame(lua_State* L, TableReader& t) {
  MeshFrame f;
  const std::string up = t.string("up", "file");
  if (!parseMeshUp(up, &f.up))
    throw InputError(t.keyPath("up") +
                     ": expected \"x\", \"y\", \"z\", \"-x\", \"-y\", \"-z\" or \"file\" (what the file says), "
                     "got \"" +
                     up + "\"");
  f.scale = readScale(L, t, f.scale);
  f.roll_deg = t.number("roll", 0.0);
  f.pitch_deg = t.number("pitch", 0.0);
  return f;
}

// tunnel.segments, the list on top of the stack (nil for a mesh tunnel).
std::vector<SegmentDef> readSegments(lua_State* L) {
  std::vector<SegmentDef> out;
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
    out.push_back(seg);
    lua_pop(L, 1);
  }
  return out;
}

// tunnel.galleries, the list on top of the stack.
std::vector<GalleryDef> readGalleries(lua_State* L) {
  if (!lua_istable(L, -1) || !kindOf(L, -1).empty())
    throw InputError("tunnel.galleries: expected a list such as { gallery { at = 15, side = \"left\", length = 8 } }");
  std::vector<GalleryDef> out;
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
    out.push_back(gd);
    lua_pop(L, 1);
  }
  return out;
}

// tunnel.material and tunnel.materials { floor, walls, ceiling, face }.
void readTunnelMaterials(lua_State* L, TableReader& t, TunnelDef& d) {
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
}

}  // namespace

int lTunnel(lua_State* L, Loader& ld) {
  if (ld.have_tunnel) throw InputError("tunnel { } given twice (one tunnel per scenario)");
  ld.def.where_of["tunnel"] = whereNow(L);
  TableReader t(L, 1, "tunnel");
  TunnelDef d;
  if (t.has("mesh")) {  // a modelled or surveyed tunnel
    d.mesh_file = meshFileAt(ld, t, "mesh");
    d.mesh_frame = readMeshFrame(L, t);
    validateMeshFrame(d.mesh_frame, "tunnel");
    loadMeshFile(d.mesh_file, d.mesh_frame);
    for (const char* k : {"profile", "segments", "dead_end", "chunk_length"})
      if (t.has(k)) throw InputError(t.keyPath(k) + ": a mesh tunnel takes its shape from the mesh; leave out " + k);
  } else {
    for (const char* k : {"up", "scale", "roll", "pitch"})
      if (t.has(k)) throw InputError(t.keyPath(k) + ": only a mesh tunnel (tunnel { mesh = \"file\" }) takes " + k);
  }
  d.profile = readProfile(L, t);
  if (!d.mesh_file.empty()) {
    lua_pushnil(L);  // no segments: skip the sweep
  } else if (t.push("segments") != LUA_TTABLE) {
    lua_pop(L, 1);
    throw InputError("tunnel.segments: expected a list such as {straight(20), bend{radius = 30, angle = 15}}");
  }
  d.segments = readSegments(L);
  lua_pop(L, 1);
  d.dead_end = t.boolean("dead_end", d.dead_end);
  if (t.push("galleries") != LUA_TNIL) d.galleries = readGalleries(L);
  lua_pop(L, 1);
  readTunnelMaterials(L, t, d);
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
  validateCount(ld.def.world.props.size() + 1, WorldDef::kMaxProps, "prop");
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
  } else if (shape == "cylinder") {
    p.shape = PropShape::Cylinder;
    p.radius_m = t.number("radius", p.radius_m);
    p.height_m = t.number("height", p.height_m);
  } else {
    throw InputError(t.keyPath("shape") + ": expected \"box\" or \"cylinder\" (meshes: mesh { file = ... }), got \"" +
                     shape + "\"");
  }
  t.finish();
  validateProp(p, path);
  ld.def.world.props.push_back(p);
  return 0;
}

int lMesh(lua_State* L, Loader& ld) {
  validateCount(ld.def.world.props.size() + 1, WorldDef::kMaxProps, "mesh");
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
  p.mesh_frame = readMeshFrame(L, t);
  t.finish();
  validateProp(p, path);
  loadMeshFile(p.mesh_file, p.mesh_frame);
  ld.def.world.props.push_back(p);
  return 0;
}

int lPerson(lua_State* L, Loader& ld) {
  validateCount(ld.def.world.persons.size() + 1, WorldDef::kMaxPersons, "person");
  const std::string path = "person[" + std::to_string(ld.def.world.persons.size() + 1) + "]";
  ld.def.where_of[path] = whereNow(L);
  TableReader t(L, 1, path);
  PersonDef p;
  p.name = t.string("name", "person" + std::to_string(ld.def.world.persons.size() + 1));
  p.path = readPathDef(L, t, PathMode::Loop);
  if (p.path.points.empty()) p.path.points.push_back(t.vec3("at", true));
  p.radius_m = t.number("radius", p.radius_m);
  p.height_m = t.number("height", p.height_m);
  t.finish({"at"});
  validatePerson(p, path);
  ld.def.world.persons.push_back(p);
  return 0;
}

int lForklift(lua_State* L, Loader& ld) {
  validateCount(ld.def.world.forklifts.size() + 1, WorldDef::kMaxForklifts, "forklift");
  const std::string path = "forklift[" + std::to_string(ld.def.world.forklifts.size() + 1) + "]";
  ld.def.where_of[path] = whereNow(L);
  TableReader t(L, 1, path);
  ForkliftDef f;
  f.name = t.string("name", "forklift" + std::to_string(ld.def.world.forklifts.size() + 1));
  f.path = readPathDef(L, t, PathMode::Once);
  if (f.path.points.empty()) f.p_W = t.vec3("at", true);
  f.yaw_deg = t.number("yaw", 0.0);
  f.size_m = t.vec3("size", f.size_m);
  t.finish({"at"});
  validateForklift(f, path);
  ld.def.world.forklifts.push_back(f);
  return 0;
}

int lFan(lua_State* L, Loader& ld) {
  validateCount(ld.def.world.fans.size() + 1, WorldDef::kMaxFans, "fan");
  const std::string path = "fan[" + std::to_string(ld.def.world.fans.size() + 1) + "]";
  ld.def.where_of[path] = whereNow(L);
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
    throw InputError(
        "drone.controller_state: expected \"truth\" (fly on the true state) or \"estimator\" (on the "
        "onboard EKF), got \"" +
        state + "\"" + didYouMean(state, {"truth", "estimator"}));
  ld.def.controller_state = state == "truth" ? ControllerState::Truth : ControllerState::Estimator;
  t.finish();
  ld.def.world.drone = d;
  ld.have_drone = true;
  return 0;
}

}  // namespace adit::load
