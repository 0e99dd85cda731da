// The scenario's own entries: scenario { }, param(...) and vehicle "name" (assets/vehicles/).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "engine/world_def.hpp"
#include "loader.hpp"
#include <cctype>
#include <filesystem>

#include "engine/vehicle_def.hpp"

namespace adit::load {
namespace fs = std::filesystem;
namespace {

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

}  // namespace

int lScenario(lua_State* L, Loader& ld) {
  if (ld.have_scenario) throw InputError("scenario { } given twice");
  TableReader t(L, 1, "scenario");
  ld.def.name = t.string("name", ld.def.name);
  ld.def.description = t.string("description", "");
  ld.def.duration_s = t.positive("duration", ld.def.duration_s);
  if (ld.def.duration_s > ScenarioDef::kMaxDuration_s)
    throw InputError(t.keyPath("duration") + ": " + std::to_string(static_cast<long long>(ld.def.duration_s)) +
                     " s is beyond the limit of 7200 s (two hours of flight; a battery lasts about 15 min)");
  ld.def.world.physics_rate_hz = t.positive("physics_rate", ld.def.world.physics_rate_hz);
  validatePhysicsRate(ld.def.world.physics_rate_hz, t.keyPath("physics_rate"));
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
    value = t == LUA_TNUMBER    ? formatNumber(lua_tonumber(L, 2))
            : t == LUA_TBOOLEAN ? (lua_toboolean(L, 2) ? "true" : "false")
                                : lua_tostring(L, 2);
    lua_pushvalue(L, 2);
  } else if (t == LUA_TNUMBER) {
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !std::isfinite(v))
      throw InputError("--set " + name + "=" + value + ": expected a number");
    lua_pushnumber(L, v);
  } else if (t == LUA_TBOOLEAN) {
    if (value != "true" && value != "false")
      throw InputError("--set " + name + "=" + value + ": expected true or false");
    lua_pushboolean(L, value == "true");
  } else {
    lua_pushstring(L, value.c_str());
  }
  ld.def.parameters.emplace_back(name, value);
  return 1;
}

int lVehicle(lua_State* L, Loader& ld) {
  const std::string name = luaL_checkstring(L, 1);
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'))
      throw InputError("vehicle \"" + name + "\": a vehicle name has only letters, digits, '_' and '-'");
  const fs::path file = fs::path(assetsDir()) / "vehicles" / (name + ".lua");
  if (!fs::is_regular_file(file)) {
    throw InputError("vehicle \"" + name + "\": no file " + file.string() + didYouMean(name, availableVehicles()) +
                     "; available: " + joinNames(availableVehicles()));
  }
  ld.def.inputs.push_back(file.string());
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

}  // namespace adit::load
