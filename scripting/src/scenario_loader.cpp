// Loads a scenario file into a ScenarioDef: a fresh sandboxed Lua state with the prelude
// (prelude.lua, embedded at build time) and the topic files' entry points, the file run
// once per draw of its sampled values until every require() holds, then the checks that
// need the whole scenario.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "autonomy/seed_tree.hpp"
#include "engine/errors.hpp"
#include "loader.hpp"
#include "scripting/distributions.hpp"
#include "scripting/script.hpp"

namespace adit {
namespace fs = std::filesystem;
using namespace load;

namespace {

const char* const kPrelude =
#include "prelude.lua.inc"
    ;

template <int (*F)(lua_State*, Loader&)>
int bound(lua_State* L) {
  ScriptState& st = stateOf(L);
  return guardedCall(L, [&st](lua_State* s) {
    if (st.loader == nullptr)
      throw InputError("this function builds the scenario while it loads; it cannot be called from a mission function");
    return F(s, *st.loader);
  });
}

void setNameSet(lua_State* L, const char* field, const std::vector<std::string>& names) {
  lua_newtable(L);
  for (const auto& n : names) {
    lua_pushboolean(L, 1);
    lua_setfield(L, -2, n.c_str());
  }
  lua_setfield(L, -2, field);
}

struct Draw {
  std::unique_ptr<ScriptState> st;
  ScenarioDef def;
};

// A fresh sandboxed state with the prelude, the entry points bound to `st`, and the
// sampler of draw `draw`; overrides go to ld.keys.
void prepareState(ScriptState& st, Loader& ld, std::uint64_t seed, int draw, const Proposal* proposal) {
  lua_State* L = st.L.get();
  if (luaL_loadbufferx(L, kPrelude, std::strlen(kPrelude), "=adit", "t") != LUA_OK || lua_pcall(L, 0, 0, 0) != LUA_OK)
    throw std::logic_error(std::string("scenario prelude: ") + lua_tostring(L, -1));
  static const luaL_Reg api[] = {{"scenario", bound<lScenario>},
                                 {"param", bound<lParam>},
                                 {"vehicle", bound<lVehicle>},
                                 {"tunnel", bound<lTunnel>},
                                 {"prop", bound<lProp>},
                                 {"mesh", bound<lMesh>},
                                 {"person", bound<lPerson>},
                                 {"forklift", bound<lForklift>},
                                 {"fan", bound<lFan>},
                                 {"drone", bound<lDrone>},
                                 {"mission", bound<lMission>},
                                 {"expect", bound<lExpect>},
                                 {"matrix", bound<lMatrix>},
                                 {"sensors", bound<lSensors>},
                                 {"mapping", bound<lMapping>},
                                 {"planner", bound<lPlanner>},
                                 {"mocap", bound<lMocap>},
                                 {"plot", bound<lPlot>},
                                 {"__adit_step", lStep},
                                 {"__adit_require", lRequire},
                                 {"__adit_module", lModule},
                                 {"__adit_did_you_mean", lDidYouMean},
                                 {nullptr, nullptr}};
  lua_pushglobaltable(L);
  lua_pushlightuserdata(L, &st);
  luaL_setfuncs(L, api, 1);
  lua_pop(L, 1);
  lua_newtable(L);
  lua_setfield(L, LUA_REGISTRYINDEX, "adit.modules");
  lua_newtable(L);  // filled in once the world is known
  lua_setglobal(L, "__adit_names");
  // math.random draws from a fixed seed so a scenario file always builds the same world;
  // distributions draw from the run's seed (and the draw), apart from the world's streams.
  luaL_dostring(L, "math.randomseed(0)");
  st.sampler = Sampler{samplerSeed(seed, draw),
                       &ld.def.parameters, &ld.def.draw_records, proposal};
  installSampler(L, &st.sampler);
  ld.keys.values = &ld.overrides;
  installOverrides(L, &ld.keys);
  lockGlobalReads(L);  // a misspelt function or variable is an error with a suggestion
}

// Every --set and matrix axis names a param() or a key the scenario read.
void checkOverridesUsed(const Loader& ld, const std::string& path) {
  for (const auto& [k, v] : ld.overrides) {
    if (ld.declared_params.count(k) || ld.keys.used(k)) continue;
    std::vector<std::string> names(ld.declared_params.begin(), ld.declared_params.end());
    const std::string list = joinNames(names);
    for (const auto& n : ld.keys.paths) names.push_back(n);
    throw InputError(path + ": --set " + k + "=" + v + ": the scenario has no parameter or key '" + k + "'" +
                     didYouMean(k, names) + (list.empty() ? "; it declares no param()" : "; its parameters: " + list) +
                     " (any key it sets can be overridden by its path, e.g. tunnel.profile.width)");
  }
  for (const auto& [axis, values] : ld.def.matrix) {
    if (ld.declared_params.count(axis) || ld.keys.paths.count(axis)) continue;
    std::vector<std::string> names(ld.declared_params.begin(), ld.declared_params.end());
    throw InputError(ld.def.where_of.at("matrix") + ": matrix." + axis + ": the scenario has no parameter or key '" +
                     axis + "' for this axis" + didYouMean(axis, names) + " (declare it with param(\"" + axis +
                     "\", default))");
  }
}

// The props mapped_fraction judges: named, boxes, seen by a mapping depth camera, and in
// all no larger than the witnesses can keep (sim/mapped_fraction.hpp judges a prop's
// mid-plane every 0.1 m, each sample with where the frames put it): 2,500 m2 of faces,
// 250,000 samples, is a 50 x 50 m wall.
void checkMappedFractions(const ScenarioDef& def) {
  constexpr double kMaxFaces_m2 = 2500.0;
  std::vector<std::string> names, judged;
  for (const PropDef& p : def.world.props) names.push_back(p.name);
  double faces_m2 = 0.0;
  for (const ExpectDef& e : def.expects) {
    if (e.signal != Signal::MappedFraction || e.kind != ExpectDef::Kind::Predicate) continue;
    const auto it = std::find(names.begin(), names.end(), e.target);
    if (it == names.end())
      throw InputError(e.where + ": " + e.name + ": no prop named '" + e.target + "'" + didYouMean(e.target, names));
    const PropDef& p = def.world.props[static_cast<std::size_t>(it - names.begin())];
    if (p.shape != PropShape::Box) throw InputError(e.where + ": " + e.name + ": only box props can be judged");
    if (std::find(judged.begin(), judged.end(), p.name) == judged.end()) {
      judged.push_back(p.name);
      Eigen::Vector3d ext = p.size_m;
      std::sort(ext.data(), ext.data() + 3);
      faces_m2 += ext[1] * ext[2];
    }
    if (!(faces_m2 <= kMaxFaces_m2)) {
      char area[64];
      std::snprintf(area, sizeof area, "%.0f", faces_m2);
      throw InputError(e.where + ": " + e.name + ": the judged props' largest faces come to " + area +
                       " m2, and mapped_fraction judges at most 2500 m2 in all (a 50 x 50 m wall): judge smaller props");
    }
    if (!def.sensors.depth.enabled || !def.mapping.enabled)
      throw InputError(e.where + ": " + e.name + ": needs the depth camera and mapping on");
  }
}

// The checks and settings that need the whole scenario, once its file has run.
void completeDef(Loader& ld, const ScriptState& st, const std::string& path) {
  for (const auto& [k, v] : ld.keys.applied) ld.def.parameters.emplace_back(k, v);
  if (!ld.have_drone) throw InputError(path + ": no drone { vehicle = ..., start = {...} } in the scenario");
  const std::string meshes = assetsDir() + "/meshes/";
  ld.def.world.appearance = {meshes + "person.obj", meshes + "forklift.obj", meshes + "drone.obj", meshes + "fan.obj"};
  if (!ld.have_mission) throw InputError(path + ": no mission { ... } in the scenario");
  ld.def.mission = st.steps;
  bool has_client = false;
  for (const MissionStepDef& m : ld.def.mission) has_client = has_client || !m.companion.command.empty();
  // State names are adit's own unless a client names its states.
  if (!has_client && !ld.unknown_state.empty()) throw InputError(ld.unknown_state);
  for (const MissionStepDef& m : ld.def.mission)
    if (m.kind == StepKind::Autonomy && m.companion.command.empty() && !ld.def.sensors.depth.enabled)
      throw InputError(m.where + ": autonomy \"" + m.behaviour +
                       "\" maps with the depth camera, which sensors { depth = { enabled = false } } turns off");
  checkMappedFractions(ld.def);
  // The planner's zigzag spacing follows the depth camera's field of view.
  ld.def.planner.camera_hfov_deg = ld.def.sensors.depth.camera.hfov_deg;
  ld.def.planner.camera_vfov_deg = ld.def.sensors.depth.camera.vfov_deg;
  ExpectDef done;
  done.kind = ExpectDef::Kind::MissionCompleted;
  done.name = "mission_completed";
  done.where = path;
  ld.def.expects.push_back(done);
}

// The state as the run sees it: the world's names for start(), stop(), fan_on(), globals
// locked, no more parameters recorded or overrides taken.
void sealForRun(ScriptState& st, const ScenarioDef& def) {
  lua_State* L = st.L.get();
  std::vector<std::string> actors, fans;
  for (const PersonDef& p : def.world.persons) actors.push_back(p.name);
  for (const ForkliftDef& f : def.world.forklifts) actors.push_back(f.name);
  for (const FanDef& f : def.world.fans) fans.push_back(f.name);
  lua_getglobal(L, "__adit_names");
  setNameSet(L, "actors", actors);
  setNameSet(L, "fans", fans);
  lua_pop(L, 1);
  lockGlobalWrites(L);
  st.loader = nullptr;
  st.sampler.record = nullptr;  // steps made during the run sample but are not parameters
  st.sampler.draws = nullptr;
  installOverrides(L, nullptr);
}

// One load of the scenario file with the samples of draw `draw`. A failed require() leaves
// st->rejected set and def empty.
Draw loadOnce(const std::string& path, const Overrides& overrides, std::uint64_t seed, int draw,
              const LuaBudget& budget, int* max_draws, const std::shared_ptr<const Proposal>& proposal) {
  Loader ld;
  ld.def.file = path;
  ld.def.name = fs::path(path).stem().string();
  ld.overrides = overrides;
  ld.dir = fs::path(path).parent_path();
  ld.def.inputs.push_back(path);
  auto st = std::make_unique<ScriptState>();
  st->file = path;
  st->budget = budget;
  st->loader = &ld;
  ld.st = st.get();
  st->L = newSandboxedState(budget);
  setBudgetLabel(st->L.get(), path);
  ld.def.proposal = proposal;
  prepareState(*st, ld, seed, draw, proposal.get());
  lua_State* L = st->L.get();
  if (luaL_loadfilex(L, path.c_str(), "t") != LUA_OK) throw InputError(withSyntaxHint(lua_tostring(L, -1)));
  budgetEnter(L);
  const int rc = lua_pcall(L, 0, 0, 0);
  budgetLeave(L);
  *max_draws = ld.max_draws;
  if (st->rejected) return Draw{std::move(st), {}};   // even if the scenario caught the error
  if (std::string spent; budgetExhausted(L, &spent))  // even if the scenario caught the error
    throw InputError(spent.rfind(path, 0) == 0 ? spent : path + ": " + spent + " while loading the scenario");
  if (rc != LUA_OK) {
    const std::string msg = luaFailure(L, -1);
    throw InputError(memoryBudgetExceeded(L) ? path + ": " + msg + " while loading the scenario" : msg);
  }
  checkOverridesUsed(ld, path);
  completeDef(ld, *st, path);
  sealForRun(*st, ld.def);
  return Draw{std::move(st), std::move(ld.def)};
}

}  // namespace

std::string withLocation(const ScenarioDef& def, const std::string& msg) {
  std::string best;
  for (const auto& [key, where] : def.where_of)
    if (msg.rfind(key, 0) == 0 && key.size() > best.size()) best = key;
  return (best.empty() ? def.file : def.where_of.at(best)) + ": " + msg;
}

std::string assetsDir() {
  if (const char* env = std::getenv("ADIT_ASSETS"); env != nullptr && *env != '\0') return env;
  return ADIT_SOURCE_DIR "/assets";
}

ScenarioDef loadScenario(const std::string& path, const Overrides& overrides, std::uint64_t seed) {
  return loadScenario(path, overrides, seed, LuaBudget{});
}

ScenarioDef loadScenario(const std::string& path, const Overrides& overrides, std::uint64_t seed,
                         const LuaBudget& budget, std::shared_ptr<const Proposal> proposal) {
  if (!fs::is_regular_file(path)) throw InputError(path + ": no such scenario file");
  // require(condition, reason) rejects a draw of the sampled values; redraw within the budget.
  std::map<std::string, int> rejected;  // "where: reason" -> draws it rejected
  int max_draws = 1000;
  for (int draw = 0;; ++draw) {
    Draw d = loadOnce(path, overrides, seed, draw, budget, &max_draws, proposal);
    if (!d.st->rejected) {
      d.def.draws = draw + 1;
      auto reload = [path, overrides, seed, draw, budget, proposal]() {
        int unused = 0;
        return loadOnce(path, overrides, seed, draw, budget, &unused, proposal).st;
      };
      d.def.script = std::make_shared<ScenarioScript>(std::move(d.st), reload);
      return std::move(d.def);
    }
    ++rejected[d.st->reject_where + ": require(..., \"" + d.st->reject_reason + "\")"];
    if (draw + 1 >= max_draws) {
      auto worst = std::max_element(rejected.begin(), rejected.end(),
                                    [](const auto& a, const auto& b) { return a.second < b.second; });
      std::string msg = worst->first + " rejected " + std::to_string(worst->second) + " of " +
                        std::to_string(draw + 1) + " draws of the sampled values";
      if (rejected.size() > 1) msg += " (other requirements rejected the rest)";
      msg +=
          "; no draw satisfied every require() within the budget (scenario { max_draws = " + std::to_string(max_draws) +
          " }): widen the distributions or relax the requirement";
      throw InputError(msg);
    }
  }
}

}  // namespace adit
