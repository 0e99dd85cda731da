#pragma once
// The scenario loader's private parts, shared by its topic files as LÖVE's wrap_* files
// share theirs: the Loader one load of a scenario file fills in, the helpers that read
// paths and materials, and the Lua entry points of each topic (wrap_scenario.cpp,
// wrap_world.cpp, wrap_onboard.cpp, wrap_mission.cpp, wrap_expect.cpp, wrap_matrix.cpp,
// wrap_modules.cpp), which scenario_loader.cpp registers.
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "script_state.hpp"
#include "scripting/lua_state.hpp"
#include "scripting/scenario_def.hpp"
#include "scripting/table_reader.hpp"

namespace adit {

struct Loader {
  ScenarioDef def;
  Overrides overrides;
  std::set<std::string> declared_params;
  std::vector<VehicleDef> vehicles;
  std::filesystem::path dir;
  ScriptState* st = nullptr;
  KeyOverrides keys;
  int max_draws = 1000;
  bool have_scenario = false, have_drone = false, have_mission = false, have_tunnel = false;
  // The first state an expectation names that adit does not have: an error unless the
  // mission has a client, whose states are its own.
  std::string unknown_state;
};

namespace load {

ScriptState& stateOf(lua_State* L);    // the state bound to the running C function
std::string trimWhere(std::string w);  // "file:line: " -> "file:line"
std::string whereNow(lua_State* L);    // "file:line" of the scenario code calling now
PathMode readMode(TableReader& t, PathMode fallback);
std::vector<Eigen::Vector3d> readPath(lua_State* L, TableReader& t, const char* key);
PathDef readPathDef(lua_State* L, TableReader& t, PathMode fallback);
std::string readMaterial(TableReader& t, const char* key, const std::string& fallback);

// The functions a scenario calls while it loads: each reads its table into ld.def.
// wrap_scenario.cpp
int lScenario(lua_State* L, Loader& ld);
int lParam(lua_State* L, Loader& ld);
int lVehicle(lua_State* L, Loader& ld);
// wrap_world.cpp
int lTunnel(lua_State* L, Loader& ld);
int lProp(lua_State* L, Loader& ld);
int lMesh(lua_State* L, Loader& ld);
int lPerson(lua_State* L, Loader& ld);
int lForklift(lua_State* L, Loader& ld);
int lFan(lua_State* L, Loader& ld);
int lDrone(lua_State* L, Loader& ld);
// wrap_onboard.cpp
int lSensors(lua_State* L, Loader& ld);
int lMocap(lua_State* L, Loader& ld);
int lPlot(lua_State* L, Loader& ld);
int lMapping(lua_State* L, Loader& ld);
int lPlanner(lua_State* L, Loader& ld);
// wrap_mission.cpp
int lMission(lua_State* L, Loader& ld);
// wrap_expect.cpp
int lExpect(lua_State* L, Loader& ld);
// wrap_matrix.cpp
int lMatrix(lua_State* L, Loader& ld);
// Called from the prelude: __adit_step, __adit_require, __adit_module, __adit_did_you_mean.
int lStep(lua_State* L);        // wrap_mission.cpp
int lRequire(lua_State* L);     // wrap_modules.cpp
int lModule(lua_State* L);      // wrap_modules.cpp
int lDidYouMean(lua_State* L);  // wrap_modules.cpp

// A Lua syntax error's message, with a hint where a common slip causes it.
std::string withSyntaxHint(const std::string& lua_message);

}  // namespace load
}  // namespace adit
