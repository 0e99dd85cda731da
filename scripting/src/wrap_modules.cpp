// require("module") of Lua files next to the scenario or in assets/, require(condition, reason), and did-you-mean for
// the prelude.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "loader.hpp"
#include <cctype>
#include <filesystem>

namespace adit::load {
namespace fs = std::filesystem;
// __adit_require(condition, reason): a require() was evaluated, which conditions the draw
// (sampling methods need to know); when the condition is false the loader redraws.
int lRequire(lua_State* L) {
  ScriptState& st = stateOf(L);
  const bool holds = lua_toboolean(L, 1) != 0;
  const char* reason = luaL_checkstring(L, 2);
  if (st.loader == nullptr) return luaL_error(L, "require(condition, reason) is checked while the scenario loads");
  st.loader->def.conditioned = true;
  if (holds) return 0;
  st.rejected = true;
  st.reject_reason = reason;
  st.reject_where = whereNow(L);
  return luaL_error(L, "sample rejected: %s", reason);
}

// __adit_module(name): require("name") of a Lua module next to the scenario or in assets/.
int lModule(lua_State* L) {
  ScriptState& st = stateOf(L);
  return guardedCall(L, [&st](lua_State* s) {
    const std::string name = luaL_checkstring(s, 1);
    if (st.loader == nullptr)
      throw InputError("require(\"" + name + "\"): modules are loaded while the scenario loads");
    bool ok = !name.empty() && name.front() != '.' && name.back() != '.';
    for (char c : name) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-');
    if (!ok || name.find("..") != std::string::npos)
      throw InputError("require(\"" + name +
                       "\"): a module name has letters, digits, '_', '-' and dots between "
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
    st.loader->def.inputs.push_back(file.string());
    lua_pushboolean(s, 1);  // a module that requires itself sees true, not a loop
    lua_setfield(s, -2, name.c_str());
    if (luaL_loadfilex(s, file.string().c_str(), "t") != LUA_OK) throw InputError(withSyntaxHint(lua_tostring(s, -1)));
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

}  // namespace adit::load
