#include "scripting/script.hpp"

#include <cmath>

#include "script_state.hpp"
#include "scripting/lua_state.hpp"

namespace adit {
namespace {

void field(lua_State* L, const char* k, double v) {
  lua_pushnumber(L, v);
  lua_setfield(L, -2, k);
}

// The view as the scenario's functions get it: s.time, s.x, s.y, s.z, s.speed, ...
void pushView(lua_State* L, const ScriptView& v) {
  lua_createtable(L, 0, 16);
  field(L, "time", v.t_s);
  field(L, "x", v.p_W.x());
  field(L, "y", v.p_W.y());
  field(L, "z", v.p_W.z());
  field(L, "vx", v.v_W.x());
  field(L, "vy", v.v_W.y());
  field(L, "vz", v.v_W.z());
  field(L, "speed", v.v_W.norm());
  field(L, "yaw", v.yaw_deg);
  field(L, "battery_left", v.battery_left_pct);
  field(L, "separation", v.separation_m);
  field(L, "distance_from_start", v.distance_from_start_m);
  field(L, "altitude", v.altitude_m);
  lua_pushinteger(L, v.collisions);
  lua_setfield(L, -2, "collisions");
  lua_pushstring(L, v.state.c_str());
  lua_setfield(L, -2, "state");
  lua_pushboolean(L, v.landed);
  lua_setfield(L, -2, "landed");
}

// Calls the function below its nargs arguments; a Lua error becomes an InputError.
void call(lua_State* L, int nargs, int nresults) {
  std::string spent;
  if (budgetExhausted(L, &spent)) throw InputError(spent);  // the script is over
  budgetEnter(L);
  const int rc = lua_pcall(L, nargs, nresults, 0);
  budgetLeave(L);
  if (budgetExhausted(L, &spent)) {
    lua_settop(L, 0);
    throw InputError(spent);
  }
  if (rc != LUA_OK) {
    const std::string msg = luaFailure(L, -1);
    lua_pop(L, 1);
    throw InputError(msg);
  }
}

std::string stringField(lua_State* L, int index, const char* k) {
  lua_getfield(L, index, k);
  std::string v = lua_isstring(L, -1) ? lua_tostring(L, -1) : "";
  lua_pop(L, 1);
  return v;
}

}  // namespace

ScenarioScript::ScenarioScript(std::unique_ptr<ScriptState> s, std::function<std::unique_ptr<ScriptState>()> reload)
    : s_(std::move(s)), reload_(std::move(reload)) {}

ScenarioScript::~ScenarioScript() = default;

const MissionStepDef& ScenarioScript::step(int i) const { return s_->steps.at(static_cast<std::size_t>(i)); }

void ScenarioScript::begin() {
  if (used_) s_ = reload_();
  used_ = true;
  wake_ = 0.0;
  last_poll_ = -1.0;
  poll_ = false;
  lua_State* L = s_->L.get();
  resetBudget(L, s_->budget);
  lua_getglobal(L, "__adit_begin");
  lua_rawgeti(L, LUA_REGISTRYINDEX, s_->mission_ref);
  call(L, 1, 0);
}

bool ScenarioScript::due(double t_s, bool step_done) const {
  return step_done || t_s >= wake_ - 1e-9 || (poll_ && t_s - last_poll_ >= kScriptPollPeriod_s - 1e-9);
}

ScriptTick ScenarioScript::tick(const ScriptView& v, bool step_done) {
  lua_State* L = s_->L.get();
  const int top = lua_gettop(L);
  lua_getglobal(L, "__adit_tick");
  pushView(L, v);
  lua_pushboolean(L, step_done);
  call(L, 2, 5);
  ScriptTick k;
  k.start_step = lua_isinteger(L, top + 1) ? static_cast<int>(lua_tointeger(L, top + 1)) : -1;
  k.finished = lua_toboolean(L, top + 2) != 0;
  wake_ = lua_isnumber(L, top + 3) ? lua_tonumber(L, top + 3) : std::numeric_limits<double>::infinity();
  poll_ = lua_toboolean(L, top + 4) != 0;
  if (poll_) last_poll_ = v.t_s;
  if (lua_istable(L, top + 5)) {
    const lua_Integer n = luaL_len(L, top + 5);
    for (lua_Integer i = 1; i <= n; ++i) {
      lua_rawgeti(L, top + 5, i);
      WorldEvent e;
      const std::string kind = stringField(L, -1, "kind");
      if (kind == "start")
        e.kind = WorldEvent::Kind::Start;
      else if (kind == "stop")
        e.kind = WorldEvent::Kind::Stop;
      else if (kind == "fan")
        e.kind = WorldEvent::Kind::Fan;
      else
        throw std::logic_error("world event of unknown kind '" + kind + "'");  // the prelude makes only these
      e.name = stringField(L, -1, "name");
      lua_getfield(L, -1, "on");
      e.on = lua_toboolean(L, -1) != 0;
      lua_pop(L, 1);
      lua_getfield(L, -1, "speed");
      if (lua_isnumber(L, -1)) e.speed_mps = lua_tonumber(L, -1);
      lua_pop(L, 2);
      k.events.push_back(e);
    }
  }
  lua_settop(L, top);
  return k;
}

ScenarioScript::Checked ScenarioScript::check(int index, const ScriptView& v) {
  lua_State* L = s_->L.get();
  const int top = lua_gettop(L);
  lua_getglobal(L, "__adit_check");
  lua_pushinteger(L, index);
  pushView(L, v);
  call(L, 2, 2);
  Checked c;
  c.ok = lua_toboolean(L, top + 1) != 0;
  if (lua_type(L, top + 2) == LUA_TNUMBER) {
    c.number = lua_tonumber(L, top + 2);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", *c.number);
    c.actual = buf;
  } else if (lua_isstring(L, top + 2)) {
    c.actual = lua_tostring(L, top + 2);
  }
  lua_settop(L, top);
  return c;
}

}  // namespace adit
