#include "scripting/lua_state.hpp"

namespace adit {
namespace {

struct Budget {
  std::uint64_t max_instructions;
  std::uint64_t used = 0;
};
constexpr int kHookEvery = 1000;
const char kBudgetKey = 0;

void countHook(lua_State* L, lua_Debug*) {
  lua_rawgetp(L, LUA_REGISTRYINDEX, &kBudgetKey);
  auto* b = static_cast<Budget*>(lua_touserdata(L, -1));
  lua_pop(L, 1);
  b->used += kHookEvery;
  if (b->used > b->max_instructions) {
    luaL_where(L, 0);  // in a hook, level 0 is the running Lua function
    lua_pushfstring(L, "instruction budget exceeded (%I instructions; an endless loop?)",
                    static_cast<lua_Integer>(b->max_instructions));
    lua_concat(L, 2);
    lua_error(L);
  }
}

}  // namespace

void LuaStateDeleter::operator()(lua_State* L) const {
  if (L != nullptr) lua_close(L);
}

LuaPtr newSandboxedState(const LuaBudget& budget) {
  LuaPtr L(luaL_newstate());
  if (!L) throw std::runtime_error("cannot create a Lua state (out of memory)");
  lua_State* s = L.get();
  static const luaL_Reg libs[] = {{LUA_GNAME, luaopen_base},       {LUA_TABLIBNAME, luaopen_table},
                                  {LUA_STRLIBNAME, luaopen_string}, {LUA_MATHLIBNAME, luaopen_math},
                                  {LUA_UTF8LIBNAME, luaopen_utf8},  {nullptr, nullptr}};
  for (const luaL_Reg* lib = libs; lib->func != nullptr; ++lib) {
    luaL_requiref(s, lib->name, lib->func, 1);
    lua_pop(s, 1);
  }
  for (const char* name : {"dofile", "loadfile", "load", "require", "collectgarbage"}) {
    lua_pushnil(s);
    lua_setglobal(s, name);
  }
  lua_getglobal(s, "string");
  lua_pushnil(s);
  lua_setfield(s, -2, "dump");
  lua_pop(s, 1);
  auto* b = static_cast<Budget*>(lua_newuserdatauv(s, sizeof(Budget), 0));
  *b = Budget{budget.max_instructions};
  lua_rawsetp(s, LUA_REGISTRYINDEX, &kBudgetKey);
  lua_sethook(s, countHook, LUA_MASKCOUNT, kHookEvery);
  return L;
}

}  // namespace adit
