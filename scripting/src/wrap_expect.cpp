// What must hold: expect { } and the predicates and temporal operators of the prelude.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "loader.hpp"

namespace adit::load {
namespace {

Signal signalFromId(const std::string& id, const std::string& key) {
  static const std::vector<std::pair<std::string, Signal>> kSignals = {
      {"max_drift_x", Signal::MaxDriftX},
      {"max_drift_y", Signal::MaxDriftY},
      {"max_drift_z", Signal::MaxDriftZ},
      {"max_drift_xy", Signal::MaxDriftXY},
      {"collisions", Signal::Collisions},
      {"separation_to_people", Signal::SeparationToPeople},
      {"distance_from_start", Signal::DistanceFromStart},
      {"battery_used_pct", Signal::BatteryUsedPct},
      {"altitude", Signal::Altitude},
      {"speed", Signal::Speed},
      {"sim_time", Signal::SimTime},
      {"face_coverage", Signal::FaceCoverage},
      {"intrinsic_drift", Signal::IntrinsicDrift},
      {"mapped_fraction", Signal::MappedFraction},
      {"battery_left_pct", Signal::BatteryLeftPct},
      {"state", Signal::State}};
  for (const auto& [name, s] : kSignals)
    if (name == id) return s;
  throw InputError(key + ": unknown signal '" + id + "'");
}

const std::vector<std::string>& stateNames() {
  static const std::vector<std::string> kStates = {"Init",
                                                   "Forward",
                                                   "AfterInfoGatherForward",
                                                   "PreInspection",
                                                   "Inspection",
                                                   "Backward",
                                                   "AfterInfoGatherBackward",
                                                   "Stop",
                                                   "Takeoff",
                                                   "GoTo",
                                                   "Hold",
                                                   "Land",
                                                   "Landed",
                                                   "Autonomy",
                                                   "Yaw",
                                                   "LookAround",
                                                   "Wait"};
  return kStates;
}

void readPredicate(lua_State* L, int index, const std::string& key, ExpectDef& e, Loader& ld) {
  TableReader p(L, index, key);
  if (p.has("check")) {  // a user function
    e.kind = ExpectDef::Kind::UserCheck;
    e.check = p.integer("check", -1);
    if (e.name.empty()) e.name = p.string("name", "");
    p.finish({"name"});
    return;
  }
  e.signal = signalFromId(p.string("signal", ""), key);
  const std::string op = p.string("op", "<");
  e.op = op == "<"    ? CompareOp::Less
         : op == "<=" ? CompareOp::LessEq
         : op == ">"  ? CompareOp::Greater
                      : CompareOp::GreaterEq;
  e.threshold = p.number("value");
  e.target = p.string("arg", "");
  if (e.name.empty()) e.name = p.string("name", "");
  p.finish({"name"});
  if (e.signal == Signal::State &&
      std::find(stateNames().begin(), stateNames().end(), e.target) == stateNames().end() && ld.unknown_state.empty())
    ld.unknown_state = (whereNow(L) + ": " + key + ": state \"" + e.target + "\": no such state" +
                        didYouMean(e.target, stateNames()) + "; the states are " + joinNames(stateNames()));
}

// One entry of expect { ... }, as the prelude's constructors made it, read through
// TableReader so a hand-made table is a clear error, never a crash.
ExpectDef readExpectation(lua_State* L, int index, const std::string& key, const std::string& where, Loader& ld) {
  const std::string kind = kindOf(L, index);
  ExpectDef e;
  e.where = where;
  if (kind == "predicate") {
    e.temporal = Temporal::AtEnd;
    readPredicate(L, index, key, e, ld);
    return e;
  }
  const bool temporal = kind == "always" || kind == "eventually" || kind == "never" || kind == "within";
  if (kind != "no_collision" && kind != "no_crash" && kind != "returned_to_start" && kind != "states_in_order" &&
      !temporal)
    throw InputError(key +
                     ": expected an expectation such as no_collision(), max_drift(\"x\"):below(0.05), "
                     "always(separation_to_people():above(1.0)) or check(name, function), got " +
                     luaTypeAndValue(L, index));
  TableReader t(L, index, key);
  e.name = t.string("name", kind + "()");
  if (kind == "no_collision") {
    e.kind = ExpectDef::Kind::NoCollision;
  } else if (kind == "no_crash") {
    e.kind = ExpectDef::Kind::NoCrash;
  } else if (kind == "returned_to_start") {
    e.kind = ExpectDef::Kind::ReturnedToStart;
    e.tolerance_m = t.number("tolerance");
  } else if (kind == "states_in_order") {
    e.kind = ExpectDef::Kind::StatesInOrder;
    if (t.push("states") != LUA_TTABLE) throw InputError(t.keyPath("states") + ": expected a list of state names");
    const std::vector<std::string>& kStates = stateNames();
    for (lua_Integer j = 1; j <= luaL_len(L, -1); ++j) {
      const std::string sk = t.keyPath("states") + "[" + std::to_string(j) + "]";
      lua_rawgeti(L, -1, j);
      if (lua_type(L, -1) != LUA_TSTRING)
        throw InputError(sk + ": expected a state name, got " + luaTypeAndValue(L, -1));
      const std::string st = lua_tostring(L, -1);
      lua_pop(L, 1);
      if (std::find(kStates.begin(), kStates.end(), st) == kStates.end() && ld.unknown_state.empty())
        ld.unknown_state = whereNow(L) + ": " + sk + ": unknown state '" + st + "'" + didYouMean(st, kStates);
      e.states.push_back(st);
    }
    lua_pop(L, 1);
  } else {
    e.temporal = kind == "always"       ? Temporal::Always
                 : kind == "eventually" ? Temporal::Eventually
                 : kind == "never"      ? Temporal::Never
                                        : Temporal::Within;
    e.within_s = kind == "within" ? t.number("seconds") : t.number("seconds", 0.0);
    if (t.push("pred") != LUA_TTABLE || kindOf(L, -1) != "predicate")
      throw InputError(t.keyPath("pred") + ": expected a comparison such as separation_to_people():above(1.0)");
    readPredicate(L, lua_gettop(L), key + ".pred", e, ld);
    lua_pop(L, 1);
    if (e.signal == Signal::MappedFraction)
      throw InputError(where + ": " + key + ": " + e.name + ": the map is judged at the end of the run; write " +
                       "the comparison without " + kind + "()");
  }
  t.finish();
  return e;
}

}  // namespace

int lExpect(lua_State* L, Loader& ld) {
  luaL_checktype(L, 1, LUA_TTABLE);
  const std::string where = whereNow(L);
  const lua_Integer n = luaL_len(L, 1);
  for (lua_Integer i = 1; i <= n; ++i) {
    lua_rawgeti(L, 1, i);
    ld.def.expects.push_back(readExpectation(L, lua_gettop(L), "expect[" + std::to_string(i) + "]", where, ld));
    lua_pop(L, 1);
  }
  return 0;
}

}  // namespace adit::load
