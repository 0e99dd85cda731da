#pragma once
// What a loaded scenario leaves behind for its run: the Lua state, the steps it made and the
// mission to run. Private to the scripting library.
#include <string>
#include <vector>

#include "scripting/distributions.hpp"
#include "scripting/lua_state.hpp"
#include "scripting/scenario_def.hpp"

namespace adit {

struct Loader;

struct ScriptState {
  std::vector<MissionStepDef> steps;  // every step made, by index (the Lua tables carry it)
  Sampler sampler;
  std::string file;
  LuaBudget budget;
  Loader* loader = nullptr;  // set only while the scenario file runs
  bool rejected = false;     // a require(condition, reason) failed in this draw
  std::string reject_reason, reject_where;
  int mission_ref = -2;           // LUA_NOREF
  bool autonomy_planned = false;  // an autonomy step was made while loading (the planner is set up)
  LuaPtr L;                       // last, so the state closes before the rest goes
};

}  // namespace adit
