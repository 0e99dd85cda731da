// The loader's shared helpers (loader.hpp): where the scenario's code is, paths of people
// and forklifts, materials.
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "engine/materials.hpp"
#include "loader.hpp"

namespace adit::load {

ScriptState& stateOf(lua_State* L) { return *static_cast<ScriptState*>(lua_touserdata(L, lua_upvalueindex(1))); }

std::string trimWhere(std::string w) {
  if (w.size() >= 2 && w.compare(w.size() - 2, 2, ": ") == 0) w.resize(w.size() - 2);
  return w;
}

std::string whereNow(lua_State* L) {
  luaWhereUser(L);
  std::string w = lua_tostring(L, -1);
  lua_pop(L, 1);
  return trimWhere(w);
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
  p.mode = readMode(t, fallback);
  p.start_delay_s = t.number("start_delay", 0.0);  // checked by validatePath
  p.wait_for_start = t.boolean("wait_for_start", false);
  return p;
}

std::string readMaterial(TableReader& t, const char* key, const std::string& fallback) {
  const std::string m = t.string(key, fallback);
  if (m.empty() && fallback.empty()) return m;  // optional, and not given
  if (materialIndex(m) < 0) {
    throw InputError(t.keyPath(key) + ": unknown material \"" + m + "\"" + didYouMean(m, materialNames()) +
                     "; materials: " + joinNames(materialNames()));
  }
  return m;
}

std::string withSyntaxHint(const std::string& lua_message) {
  if (lua_message.find("near 'goto'") != std::string::npos)
    return lua_message + " (goto is a Lua keyword: the mission step is go_to { ... })";
  return lua_message;
}

}  // namespace adit::load
