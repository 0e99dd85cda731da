#pragma once
// A sandboxed Lua state and the one helper that turns C++ exceptions into Lua errors.
#include <lua.hpp>

#include <cstdint>
#include <memory>
#include <string>

#include "engine/errors.hpp"

namespace adit {

struct LuaBudget {
  std::uint64_t max_instructions = 200'000'000;
  std::size_t max_memory_bytes = 256u << 20;  // 256 MiB
  double max_wall_s = 10.0;                   // loading a scenario never takes longer
};

// Only the safe standard library: base (without dofile, loadfile, load, require),
// string (without dump), table, math, utf8. Instruction, memory and wall-clock budgets end
// runaway scripts with an error naming the limit and the line.
struct LuaStateDeleter {
  void operator()(lua_State* L) const;
};
using LuaPtr = std::unique_ptr<lua_State, LuaStateDeleter>;
LuaPtr newSandboxedState(const LuaBudget& budget = {});

// From now on, reading a global that does not exist is an error naming it (with "did you
// mean" among the globals that do). Call after the API and prelude are installed.
void lockGlobalReads(lua_State* L);

// True once an allocation was refused for the memory budget.
bool memoryBudgetExceeded(lua_State* L);

// Runs body(L); an exception it throws becomes a Lua error prefixed with the caller's
// file:line. Lua's own errors pass through untouched (this Lua is built as C++).
template <class F>
int guardedCall(lua_State* L, F&& body) {
  std::string msg;
  try {
    return body(L);
  } catch (const InputError& e) {
    msg = e.what();
  } catch (const std::exception& e) {
    msg = std::string("internal error: ") + e.what();
  }
  luaL_where(L, 1);
  lua_pushstring(L, msg.c_str());
  lua_concat(L, 2);
  return lua_error(L);
}

}  // namespace adit
