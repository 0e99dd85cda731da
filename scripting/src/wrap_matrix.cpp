// matrix { }: the axes of a CI matrix, its exclusions and the table of metrics.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "loader.hpp"

namespace adit::load {

// Each combination is a process: more than this is a sweep, not a matrix.
constexpr int kMaxCombinations = 10000;
namespace {

std::string matrixValue(lua_State* L, int index, const std::string& key) {
  if (lua_type(L, index) == LUA_TNUMBER) return formatNumber(lua_tonumber(L, index));
  if (lua_type(L, index) == LUA_TSTRING) return lua_tostring(L, index);
  if (lua_type(L, index) == LUA_TBOOLEAN) return lua_toboolean(L, index) ? "true" : "false";
  throw InputError(key + ": expected a number, string or boolean, got " + luaTypeAndValue(L, index));
}

}  // namespace

int lMatrix(lua_State* L, Loader& ld) {
  if (!ld.def.matrix.empty()) throw InputError("matrix { } given twice");
  ld.def.where_of["matrix"] = whereNow(L);
  TableReader t(L, 1, "matrix");
  lua_pushnil(L);
  while (lua_next(L, 1) != 0) {
    if (lua_type(L, -2) != LUA_TSTRING) throw InputError("matrix: axes are named, e.g. matrix { wind = {0, 2.3} }");
    const std::string axis = lua_tostring(L, -2);
    if (axis == "exclude" || axis == "table") {
      lua_pop(L, 1);
      continue;
    }
    if (!lua_istable(L, -1)) throw InputError("matrix." + axis + ": expected a list of values");
    std::vector<std::string> values;
    const lua_Integer n = luaL_len(L, -1);
    for (lua_Integer i = 1; i <= n; ++i) {
      lua_rawgeti(L, -1, i);
      const std::string v = matrixValue(L, -1, "matrix." + axis + "[" + std::to_string(i) + "]");
      if (std::find(values.begin(), values.end(), v) != values.end())
        throw InputError("matrix." + axis + "[" + std::to_string(i) + "]: " + v + " is listed twice");
      values.push_back(v);
      lua_pop(L, 1);
    }
    if (values.empty()) throw InputError("matrix." + axis + ": needs at least one value");
    ld.def.matrix[axis] = values;
    lua_pop(L, 1);
  }
  if (ld.def.matrix.empty()) throw InputError("matrix { }: needs at least one axis, e.g. matrix { wind = {0, 2.3} }");
  double combinations = 1;
  for (const auto& [axis, values] : ld.def.matrix) combinations *= static_cast<double>(values.size());
  if (combinations > kMaxCombinations)
    throw InputError("matrix { }: " + std::to_string(static_cast<long long>(std::min(combinations, 1e18))) +
                     " combinations, beyond the limit of " + std::to_string(kMaxCombinations) +
                     " (one process each); split the axes over several scenarios, or sweep with adit sweep");
  if (lua_getfield(L, 1, "table") != LUA_TNIL) {
    if (!lua_istable(L, -1))
      throw InputError("matrix.table: expected a list of metric names, e.g. { \"max_drift_m.x\", \"max_drift_m.y\" }");
    const lua_Integer n = luaL_len(L, -1);
    for (lua_Integer i = 1; i <= n; ++i) {
      lua_rawgeti(L, -1, i);
      const std::string key = "matrix.table[" + std::to_string(i) + "]";
      if (lua_type(L, -1) != LUA_TSTRING) throw InputError(key + ": expected a metric name such as \"max_drift_m.x\"");
      ld.def.matrix_table.push_back(lua_tostring(L, -1));  // checked against the report: checkTableMetrics
      lua_pop(L, 1);
    }
  }
  lua_pop(L, 1);
  if (lua_getfield(L, 1, "exclude") != LUA_TNIL) {
    if (!lua_istable(L, -1))
      throw InputError("matrix.exclude: expected a list of combinations, e.g. {{wind = 0, fan = \"off\"}}");
    const lua_Integer n = luaL_len(L, -1);
    for (lua_Integer i = 1; i <= n; ++i) {
      const std::string key = "matrix.exclude[" + std::to_string(i) + "]";
      lua_rawgeti(L, -1, i);
      if (!lua_istable(L, -1)) throw InputError(key + ": expected a table of axis = value");
      std::map<std::string, std::string> combo;
      lua_pushnil(L);
      while (lua_next(L, -2) != 0) {
        if (lua_type(L, -2) != LUA_TSTRING) throw InputError(key + ": expected axis = value pairs");
        const std::string axis = lua_tostring(L, -2);
        std::vector<std::string> axes;
        for (const auto& kv : ld.def.matrix) axes.push_back(kv.first);
        const auto it = ld.def.matrix.find(axis);
        if (it == ld.def.matrix.end()) throw InputError(key + ": no axis '" + axis + "'" + didYouMean(axis, axes));
        const std::string v = matrixValue(L, -1, key + "." + axis);
        if (std::find(it->second.begin(), it->second.end(), v) == it->second.end())
          throw InputError(key + "." + axis + ": " + v + " is not one of the axis' values");
        combo[axis] = v;
        lua_pop(L, 1);
      }
      if (combo.empty()) throw InputError(key + ": an empty combination would exclude everything");
      ld.def.matrix_exclude.push_back(combo);
      lua_pop(L, 1);
    }
  }
  lua_pop(L, 1);
  return 0;
}

}  // namespace adit::load
