// The mission: the steps the prelude's constructors make (__adit_step) and mission { }.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "loader.hpp"

namespace adit::load {
namespace {

// autonomy { command = { "python3", "planner.py" }, timeout = 10, transport = "unix",
// parameters = { name = number, ... }, ground_truth = false }
void readCompanion(lua_State* L, TableReader& s, CompanionDef& c) {
  const std::string key = s.keyPath("command");
  if (s.push("command") != LUA_TTABLE)
    throw InputError(key +
                     ": expected a list of strings, the program and its arguments, such as "
                     "{ \"python3\", \"my_planner.py\" }");
  const auto n = static_cast<lua_Integer>(lua_rawlen(L, -1));
  if (n < 1 || n > 256) throw InputError(key + ": expected 1..256 strings, got " + std::to_string(n));
  for (lua_Integer i = 1; i <= n; ++i) {
    if (lua_rawgeti(L, -1, i) != LUA_TSTRING)
      throw InputError(key + "[" + std::to_string(i) + "]: expected a string, got " + luaL_typename(L, -1));
    std::size_t len = 0;
    const char* text = lua_tolstring(L, -1, &len);
    const std::string arg(text, len);
    if (arg.find('\0') != std::string::npos || (i == 1 && arg.empty()))
      throw InputError(key + "[" + std::to_string(i) + "]: " + (arg.empty() ? "empty" : "contains a NUL byte"));
    c.command.push_back(arg);
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  c.timeout_s = s.number("timeout", c.timeout_s);
  if (!(c.timeout_s >= 0 && c.timeout_s <= 86400))
    throw InputError(s.keyPath("timeout") + ": expected 0..86400 s of wall time (0: no limit)");
  c.transport = s.string("transport", c.transport);
  if (c.transport != "unix" && c.transport != "tcp")
    throw InputError(s.keyPath("transport") + ": expected \"unix\" or \"tcp\", got \"" + c.transport + "\"" +
                     didYouMean(c.transport, {"unix", "tcp"}));
  c.ground_truth = s.boolean("ground_truth", c.ground_truth);
  if (s.push("parameters") != LUA_TNIL) {
    const std::string pkey = s.keyPath("parameters");
    if (!lua_istable(L, -1)) throw InputError(pkey + ": expected a table of name = number");
    lua_pushnil(L);
    while (lua_next(L, -2) != 0) {
      if (lua_type(L, -2) != LUA_TSTRING) throw InputError(pkey + ": keys must be names");
      const std::string name = lua_tostring(L, -2);
      if (name.empty() || name.size() > 64) throw InputError(pkey + "." + name + ": names are 1..64 characters");
      if (lua_type(L, -1) != LUA_TNUMBER && lua_type(L, -1) != LUA_TBOOLEAN)
        throw InputError(pkey + "." + name + ": expected a number or a boolean, got " + luaL_typename(L, -1));
      const double v = lua_isboolean(L, -1) ? (lua_toboolean(L, -1) ? 1.0 : 0.0) : lua_tonumber(L, -1);
      if (!std::isfinite(v)) throw InputError(pkey + "." + name + ": expected a finite number");
      c.parameters.emplace_back(name, v);
      lua_pop(L, 1);
    }
    std::sort(c.parameters.begin(), c.parameters.end());  // lua_next's order is not the file's
  }
  lua_pop(L, 1);
}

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
    m.tolerance_m = s.positive("tolerance", m.tolerance_m);
    m.through_walls = s.boolean("through_walls", false);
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
    m.yaw_rate_degps = s.positive("rate", m.yaw_rate_degps);
  } else if (kind == "look_around") {
    m.kind = StepKind::LookAround;
    m.yaw_rate_degps = s.positive("rate", m.yaw_rate_degps);
  } else if (kind == "autonomy") {
    m.kind = StepKind::Autonomy;
    if (s.has("command")) {
      readCompanion(L, s, m.companion);
      m.behaviour = "client";
      s.finish({"__name", "__step", "__where"});
      return m;
    }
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

// Checks a mission tree (steps, sequence, parallel, wait, wait_until, functions).
void checkMissionTree(lua_State* L, int index, const std::string& key, Loader& ld, int depth) {
  index = lua_absindex(L, index);
  if (depth > 64) throw InputError(key + ": steps nested deeper than 64 (a sequence inside itself?)");
  if (lua_type(L, index) == LUA_TFUNCTION) {
    // A step's constructor itself, not a step: `land` for `land()`.
    for (const char* name : {"takeoff", "go_to", "hold", "land", "yaw", "look_around", "autonomy", "wait", "delay",
                             "sequence", "parallel", "run"}) {
      lua_getglobal(L, name);
      const bool same = lua_rawequal(L, -1, index) != 0;
      lua_pop(L, 1);
      if (same)
        throw InputError(key + ": " + name + " without its parentheses is the step's constructor, not a step; write " +
                         name + (std::string(name) == "land" ? "()" : "(...)"));
    }
    return;
  }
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
      const std::string sub =
          depth == 0 ? key + "[" + std::to_string(i) + "]" : key + "." + kind + "[" + std::to_string(i) + "]";
      if (lua_type(L, -1) != LUA_TFUNCTION && !lua_istable(L, -1))
        throw InputError(sub +
                         ": expected a mission step (takeoff, go_to, hold, yaw, look_around, wait, land, "
                         "autonomy, sequence, parallel) or a function, got " +
                         luaTypeAndValue(L, -1));
      checkMissionTree(L, -1, sub, ld, depth + 1);
      lua_pop(L, 1);
    }
    if (depth == 0 && n == 0) throw InputError("mission { }: at least one step is needed");
    return;
  }
  throw InputError(key +
                   ": expected a mission step (takeoff, go_to, hold, yaw, look_around, wait, land, autonomy, "
                   "sequence, parallel) or a function, got " +
                   luaTypeAndValue(L, index));
}

// Appends the vehicle steps `index` flies, in order from where it starts, while where the
// vehicle goes is fixed when the scenario loads; false once it depends on the run: a
// function, a parallel, the planner (autonomy) or a landing (the ground under it is not
// known here).
bool openingSteps(lua_State* L, int index, const std::vector<MissionStepDef>& steps, std::vector<int>& out, int depth) {
  index = lua_absindex(L, index);
  if (depth > 64 || !lua_istable(L, index)) return false;
  lua_getfield(L, index, "__step");
  if (lua_isinteger(L, -1)) {
    const auto i = static_cast<int>(lua_tointeger(L, -1));
    lua_pop(L, 1);
    out.push_back(i);
    const StepKind k = steps[static_cast<std::size_t>(i)].kind;
    return k != StepKind::Autonomy && k != StepKind::Land;
  }
  lua_pop(L, 1);
  const std::string kind = kindOf(L, index);
  if (kind == "wait" || kind == "wait_until") return true;  // the vehicle holds where it is
  if (kind != "sequence") return false;
  const lua_Integer n = luaL_len(L, index);
  for (lua_Integer i = 1; i <= n; ++i) {
    lua_rawgeti(L, index, i);
    const bool goes_on = openingSteps(L, -1, steps, out, depth + 1);
    lua_pop(L, 1);
    if (!goes_on) return false;
  }
  return true;
}

}  // namespace

int lMission(lua_State* L, Loader& ld) {
  if (ld.have_mission) throw InputError("mission { } given twice");
  if (!lua_istable(L, 1) || !kindOf(L, 1).empty())
    throw InputError("mission { ... }: expected a list of steps, e.g. mission { takeoff(1), hold(5), land() }");
  checkMissionTree(L, 1, "mission", ld, 0);
  lua_pushstring(L, "sequence");
  lua_setfield(L, 1, "__kind");
  openingSteps(L, 1, ld.st->steps, ld.def.mission_opening, 0);
  lua_pushvalue(L, 1);
  ld.st->mission_ref = luaL_ref(L, LUA_REGISTRYINDEX);
  ld.have_mission = true;
  return 0;
}

// __adit_step(kind, table): the prelude's step constructors end here.
int lStep(lua_State* L) {
  ScriptState& st = stateOf(L);
  return guardedCall(L, [&st](lua_State* s) {
    const std::string kind = luaL_checkstring(s, 1);
    luaL_checktype(s, 2, LUA_TTABLE);
    const int n = static_cast<int>(st.steps.size());
    MissionStepDef m = readStep(s, 2, kind, kind + "#" + std::to_string(n + 1));
    const std::string where = whereNow(s);
    m.where = where;
    if (m.kind == StepKind::Autonomy) {
      if (st.loader == nullptr && !st.autonomy_planned)
        throw InputError("autonomy \"" + m.behaviour +
                         "\" made inside a mission function: make it while the scenario "
                         "loads (e.g. local inspect = autonomy \"" +
                         m.behaviour +
                         "\" at the top of the file) so the "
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

}  // namespace adit::load
