#pragma once
// A sandboxed Lua state and the one helper that turns C++ exceptions into Lua errors.
#include <lua.hpp>

#include <cstdint>
#include <memory>
#include <string>

#include "engine/errors.hpp"
#include "scripting/budget.hpp"

namespace adit {

// Only the safe standard library: base (without dofile, loadfile, load, require),
// string (without dump), table, math, utf8, coroutine; no finalisers (__gc). Instruction,
// memory and time budgets end runaway scripts with an error naming the limit and the line;
// pcall, xpcall, coroutine.resume and coroutine.close pass that error on, so it is final.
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

// The time budget counts only time inside Lua: call enter before handing control to
// Lua and leave after. resetBudget starts a new phase (the run after the load); a budget
// already exceeded stays so.
void budgetEnter(lua_State* L);
void budgetLeave(lua_State* L);
// The scenario file, named when a library call runs past the budget where Lua cannot stop
// it (the process then ends with exit 2).
void setBudgetLabel(lua_State* L, const std::string& label);
void resetBudget(lua_State* L, const LuaBudget& budget);
// True once a budget is exceeded; message gets its text (with the scenario's file:line).
// The script must not be run again.
bool budgetExhausted(lua_State* L, std::string* message = nullptr);
// From now on assigning a global that does not exist is an error naming it.
void lockGlobalWrites(lua_State* L);
// The message for a failed pcall/resume: the memory budget's own words when it was that.
std::string luaFailure(lua_State* L, int index);

// Pushes "file:line: " of the innermost frame in the user's files (the prelude skipped).
void luaWhereUser(lua_State* L);

// Runs body(L); an exception it throws becomes a Lua error prefixed with the user's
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
  luaWhereUser(L);
  lua_pushstring(L, msg.c_str());
  lua_concat(L, 2);
  return lua_error(L);
}

}  // namespace adit
