#include "scripting/lua_state.hpp"

#include <chrono>
#include <cstdlib>
#include <string>
#include <vector>

#include "scripting/table_reader.hpp"

namespace adit {
namespace {

// The allocator of the state: counts bytes and refuses to pass the memory budget.
struct Memory {
  std::size_t limit = 0, used = 0;
  bool exceeded = false;
};

constexpr int kHookEvery = 1000;
const char kBudgetKey = 0;

struct Budget {
  std::uint64_t max_instructions;
  double max_wall_s;
  const Memory* memory;
  std::uint64_t used = 0;
  double spent_s = 0.0;  // inside Lua, before the current entry
  std::chrono::steady_clock::time_point entered = std::chrono::steady_clock::now();
  double inside() const {
    return spent_s + std::chrono::duration<double>(std::chrono::steady_clock::now() - entered).count();
  }
};

Budget& budgetOf(lua_State* L) {
  lua_rawgetp(L, LUA_REGISTRYINDEX, &kBudgetKey);
  auto* b = static_cast<Budget*>(lua_touserdata(L, -1));
  lua_pop(L, 1);
  return *b;
}

void* budgetAlloc(void* ud, void* ptr, std::size_t old_size, std::size_t new_size) {
  auto* m = static_cast<Memory*>(ud);
  if (ptr == nullptr) old_size = 0;
  if (new_size == 0) {
    std::free(ptr);
    m->used -= old_size;
    return nullptr;
  }
  if (new_size > old_size && m->used + (new_size - old_size) > m->limit) {
    m->exceeded = true;
    return nullptr;  // Lua raises "not enough memory"
  }
  void* p = std::realloc(ptr, new_size);
  if (p != nullptr) m->used = m->used - old_size + new_size;
  return p;
}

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
  // The hook can name the line; the allocator's hard stop (10 % further) cannot.
  if (b->memory->used > b->memory->limit / 10 * 9) {
    luaL_where(L, 0);
    lua_pushfstring(L, "memory budget exceeded (%d MiB)", static_cast<int>(b->memory->limit >> 20));
    lua_concat(L, 2);
    lua_error(L);
  }
  if (b->inside() > b->max_wall_s) {
    luaL_where(L, 0);
    lua_pushfstring(L, "wall-clock budget exceeded (%f s)", b->max_wall_s);
    lua_concat(L, 2);
    lua_error(L);
  }
}

int unknownGlobal(lua_State* L) {
  const char* name = lua_tostring(L, 2);
  if (name == nullptr) return 0;
  std::vector<std::string> known;
  lua_pushnil(L);
  while (lua_next(L, 1) != 0) {
    lua_pop(L, 1);
    if (lua_type(L, -1) == LUA_TSTRING) known.emplace_back(lua_tostring(L, -1));
  }
  for (const char* lib : {"io", "os", "package", "debug", "dofile", "loadfile", "load", "rawset", "rawget"})
    if (std::string(name) == lib)
      return luaL_error(L,
                        "unknown name '%s': scenarios run sandboxed, without io, os, package, debug, load, dofile, "
                        "loadfile, rawset and rawget (modules: require \"name\" from the scenario's folder)",
                        name);
  const std::string hint = didYouMean(name, known);
  return luaL_error(L, "unknown name '%s'%s", name, hint.c_str());
}

int newGlobal(lua_State* L) {
  const char* name = lua_tostring(L, 2);
  return luaL_error(L,
                    "assignment to unknown global '%s' while the mission runs (globals are fixed once the "
                    "scenario has loaded; use a local, or give the global a value at the top of the file)",
                    name != nullptr ? name : "?");
}

}  // namespace

void LuaStateDeleter::operator()(lua_State* L) const {
  if (L == nullptr) return;
  void* ud = nullptr;
  lua_getallocf(L, &ud);
  lua_close(L);
  delete static_cast<Memory*>(ud);
}

LuaPtr newSandboxedState(const LuaBudget& budget) {
  auto* mem = new Memory{budget.max_memory_bytes};
  LuaPtr L(lua_newstate(budgetAlloc, mem));
  if (!L) {
    delete mem;
    throw std::runtime_error("cannot create a Lua state (out of memory)");
  }
  lua_State* s = L.get();
  lua_atpanic(s, [](lua_State* p) -> int { throw std::runtime_error(lua_tostring(p, -1)); });
  static const luaL_Reg libs[] = {{LUA_GNAME, luaopen_base},
                                  {LUA_TABLIBNAME, luaopen_table},
                                  {LUA_STRLIBNAME, luaopen_string},
                                  {LUA_MATHLIBNAME, luaopen_math},
                                  {LUA_UTF8LIBNAME, luaopen_utf8},
                                  {LUA_COLIBNAME, luaopen_coroutine},
                                  {nullptr, nullptr}};
  for (const luaL_Reg* lib = libs; lib->func != nullptr; ++lib) {
    luaL_requiref(s, lib->name, lib->func, 1);
    lua_pop(s, 1);
  }
  for (const char* name : {"dofile", "loadfile", "load", "require", "collectgarbage", "rawset", "rawget"}) {
    lua_pushnil(s);
    lua_setglobal(s, name);
  }
  lua_getglobal(s, "string");
  lua_pushnil(s);
  lua_setfield(s, -2, "dump");
  lua_pop(s, 1);
  auto* b = static_cast<Budget*>(lua_newuserdatauv(s, sizeof(Budget), 0));
  *b = Budget{budget.max_instructions, budget.max_wall_s, mem};
  lua_rawsetp(s, LUA_REGISTRYINDEX, &kBudgetKey);
  lua_sethook(s, countHook, LUA_MASKCOUNT, kHookEvery);
  return L;
}

void lockGlobalReads(lua_State* L) {
  lua_pushglobaltable(L);
  lua_newtable(L);
  lua_pushcfunction(L, unknownGlobal);
  lua_setfield(L, -2, "__index");
  lua_pushstring(L, "the global table is locked");  // getmetatable/setmetatable cannot undo the lock
  lua_setfield(L, -2, "__metatable");
  lua_setmetatable(L, -2);
  lua_pop(L, 1);
}

void lockGlobalWrites(lua_State* L) {
  lua_pushglobaltable(L);
  if (lua_getmetatable(L, -1) == 0) lua_newtable(L);
  lua_pushcfunction(L, newGlobal);
  lua_setfield(L, -2, "__newindex");
  lua_setmetatable(L, -2);
  lua_pop(L, 1);
}

void luaWhereUser(lua_State* L) {
  lua_Debug ar;
  for (int level = 1; lua_getstack(L, level, &ar) != 0; ++level) {
    if (lua_getinfo(L, "Sl", &ar) == 0 || ar.currentline <= 0) continue;
    if (std::string(ar.source) == "=adit") continue;  // the prelude: the user's line is further out
    lua_pushfstring(L, "%s:%d: ", ar.short_src, ar.currentline);
    return;
  }
  luaL_where(L, 1);
}

void budgetEnter(lua_State* L) { budgetOf(L).entered = std::chrono::steady_clock::now(); }

void budgetLeave(lua_State* L) {
  Budget& b = budgetOf(L);
  b.spent_s = b.inside();
}

void resetBudget(lua_State* L, const LuaBudget& budget) {
  Budget& b = budgetOf(L);
  b.max_instructions = budget.max_instructions;
  b.max_wall_s = budget.max_wall_s;
  b.used = 0;
  b.spent_s = 0.0;
}

std::string luaFailure(lua_State* L, int index) {
  if (memoryBudgetExceeded(L)) {
    void* ud = nullptr;
    lua_getallocf(L, &ud);
    return "memory budget exceeded (" + std::to_string(static_cast<Memory*>(ud)->limit >> 20) + " MiB)";
  }
  const char* msg = lua_tostring(L, index);
  return msg != nullptr ? msg : "error object is not a string";
}

bool memoryBudgetExceeded(lua_State* L) {
  void* ud = nullptr;
  lua_getallocf(L, &ud);
  return static_cast<Memory*>(ud)->exceeded;
}

}  // namespace adit
