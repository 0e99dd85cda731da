#include "scripting/table_reader.hpp"

#include <lua.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "engine/errors.hpp"
#include "scripting/distributions.hpp"

namespace adit {

namespace {
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}
}  // namespace

std::string joinNames(const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = editDistance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

std::string luaTypeAndValue(lua_State* L, int index) {
  const int t = lua_type(L, index);
  // A string shows as itself in quotes ("fast"); other values with their type (number 3).
  if (t == LUA_TSTRING) return "\"" + std::string(lua_tostring(L, index)) + "\"";
  std::string s = lua_typename(L, t);
  if (t == LUA_TNUMBER || t == LUA_TBOOLEAN) s += " " + std::string(luaL_tolstring(L, index, nullptr)), lua_pop(L, 1);
  return s;
}

std::string kindOf(lua_State* L, int index) {
  if (!lua_istable(L, index)) return "";
  lua_getfield(L, index, "__kind");
  std::string k = lua_isstring(L, -1) ? lua_tostring(L, -1) : "";
  lua_pop(L, 1);
  return k;
}

std::string formatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

namespace {
const char kOverridesKey = 0;

double parseNumber(const std::string& path, const std::string& v) {
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(d))
    throw InputError("--set " + path + "=" + v + ": expected a number");
  return d;
}
}  // namespace

void installOverrides(lua_State* L, KeyOverrides* k) {
  lua_pushlightuserdata(L, k);
  lua_rawsetp(L, LUA_REGISTRYINDEX, &kOverridesKey);
}

const std::string* TableReader::override(const char* key) {
  lua_rawgetp(L_, LUA_REGISTRYINDEX, &kOverridesKey);
  auto* k = static_cast<KeyOverrides*>(lua_touserdata(L_, -1));
  lua_pop(L_, 1);
  if (k == nullptr || k->values == nullptr) return nullptr;
  const std::string path = keyPath(key);
  k->paths.insert(path);
  for (const auto& [name, value] : *k->values) {
    if (name != path) continue;
    known_.insert(key);
    if (!k->used(path)) k->applied.emplace_back(path, value);
    return &value;
  }
  return nullptr;
}

TableReader::TableReader(lua_State* L, int index, std::string path)
    : L_(L), index_(lua_absindex(L, index)), path_(std::move(path)) {
  if (!lua_istable(L_, index_)) throw InputError(path_ + ": expected a table, got " + luaTypeAndValue(L_, index_));
}

void TableReader::typeError(const char* key, const char* expected) {
  const std::string got = luaTypeAndValue(L_, -1);
  lua_pop(L_, 1);
  throw InputError(keyPath(key) + ": expected " + expected + ", got " + got);
}

void TableReader::missing(const char* key, const char* expected) {
  // A required key is absent: if a misspelling of it is there, say so.
  std::vector<std::string> present;
  lua_pushnil(L_);
  while (lua_next(L_, index_) != 0) {
    lua_pop(L_, 1);
    if (lua_type(L_, -1) == LUA_TSTRING) present.emplace_back(lua_tostring(L_, -1));
  }
  std::string hint;
  for (const auto& p : present)
    if (!known_.count(p) && !didYouMean(p, {key}).empty())
      hint = "; found unknown key '" + p + "' (did you mean '" + key + "'?)";
  throw InputError(keyPath(key) + ": missing (" + expected + " is required)" + hint);
}

int TableReader::push(const char* key) {
  known_.insert(key);
  return lua_getfield(L_, index_, key);
}

bool TableReader::has(const char* key) {
  const int t = push(key);
  lua_pop(L_, 1);
  return t != LUA_TNIL;
}

double TableReader::number(const char* key, double fallback) {
  if (const std::string* o = override(key)) return parseNumber(keyPath(key), *o);
  const int t = push(key);
  if (t == LUA_TNIL) {
    lua_pop(L_, 1);
    return fallback;
  }
  double v = 0.0;
  if (t == LUA_TNUMBER)
    v = lua_tonumber(L_, -1);
  else if (!sampleIfDistribution(L_, -1, keyPath(key), v))
    typeError(key, "a number or a distribution");
  lua_pop(L_, 1);
  if (!std::isfinite(v))
    throw InputError(keyPath(key) + ": expected a finite number, got " +
                     (std::isnan(v) ? "NaN"
                      : v > 0       ? "inf"
                                    : "-inf"));
  return v;
}

double TableReader::number(const char* key) {
  if (const std::string* o = override(key)) return parseNumber(keyPath(key), *o);
  if (!has(key)) missing(key, "a number");
  return number(key, 0.0);
}

double TableReader::positive(const char* key, double fallback) {
  const double v = number(key, fallback);
  if (!(v > 0.0)) throw InputError(keyPath(key) + ": expected a positive number, got " + std::to_string(v));
  return v;
}

int TableReader::integer(const char* key, int fallback) {
  const double v = number(key, fallback);
  if (v != std::floor(v) || std::abs(v) > 1e9) throw InputError(keyPath(key) + ": expected an integer");
  return static_cast<int>(v);
}

bool TableReader::boolean(const char* key, bool fallback) {
  if (const std::string* o = override(key)) {
    if (*o != "true" && *o != "false")
      throw InputError("--set " + keyPath(key) + "=" + *o + ": expected true or false");
    return *o == "true";
  }
  const int t = push(key);
  if (t == LUA_TNIL) {
    lua_pop(L_, 1);
    return fallback;
  }
  if (t != LUA_TBOOLEAN) typeError(key, "true or false");
  const bool v = lua_toboolean(L_, -1);
  lua_pop(L_, 1);
  return v;
}

std::string TableReader::string(const char* key, const std::string& fallback) {
  if (const std::string* o = override(key)) return *o;
  const int t = push(key);
  if (t == LUA_TNIL) {
    lua_pop(L_, 1);
    return fallback;
  }
  if (t != LUA_TSTRING) typeError(key, "a string");
  std::string v = lua_tostring(L_, -1);
  lua_pop(L_, 1);
  return v;
}

Eigen::Vector3d readVec3(lua_State* L, int index, const std::string& path, bool allow_2d) {
  index = lua_absindex(L, index);
  const char* expected = allow_2d ? "a vector {x, y} or {x, y, z}" : "a vector {x, y, z}";
  if (!lua_istable(L, index))
    throw InputError(path + ": expected " + std::string(expected) + ", got " + luaTypeAndValue(L, index));
  const lua_Integer n = luaL_len(L, index);
  if (n != 3 && !(allow_2d && n == 2))
    throw InputError(path + ": expected " + std::string(expected) + ", got a table of " + std::to_string(n) +
                     " values");
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (int i = 1; i <= n; ++i) {
    const std::string item = path + "[" + std::to_string(i) + "]";
    if (lua_rawgeti(L, index, i) == LUA_TNUMBER) {
      v[i - 1] = lua_tonumber(L, -1);
    } else if (!sampleIfDistribution(L, -1, item, v[i - 1])) {
      const std::string got = luaTypeAndValue(L, -1);
      lua_pop(L, 1);
      throw InputError(item + ": expected a number or a distribution, got " + got);
    }
    lua_pop(L, 1);
    if (!std::isfinite(v[i - 1])) throw InputError(path + "[" + std::to_string(i) + "]: expected a finite number");
  }
  return v;
}

Eigen::Vector3d TableReader::vec3(const char* key, const Eigen::Vector3d& fallback, bool allow_2d) {
  if (const std::string* o = override(key)) {  // "x,y,z" (or "x,y")
    std::vector<double> xs;
    std::size_t at = 0;
    while (at <= o->size()) {
      const std::size_t comma = std::min(o->find(',', at), o->size());
      xs.push_back(parseNumber(keyPath(key), o->substr(at, comma - at)));
      at = comma + 1;
    }
    if (xs.size() != 3 && !(allow_2d && xs.size() == 2))
      throw InputError("--set " + keyPath(key) + "=" + *o + ": expected x,y,z");
    return Eigen::Vector3d(xs[0], xs[1], xs.size() == 3 ? xs[2] : 0.0);
  }
  if (push(key) == LUA_TNIL) {
    lua_pop(L_, 1);
    return fallback;
  }
  const Eigen::Vector3d v = readVec3(L_, -1, keyPath(key), allow_2d);
  lua_pop(L_, 1);
  return v;
}

Eigen::Vector3d TableReader::vec3(const char* key, bool allow_2d) {
  if (override(key) != nullptr) return vec3(key, Eigen::Vector3d::Zero(), allow_2d);
  if (!has(key)) missing(key, "a vector");
  return vec3(key, Eigen::Vector3d::Zero(), allow_2d);
}

void TableReader::finish(const std::vector<std::string>& extra) {
  std::vector<std::string> known(known_.begin(), known_.end());
  known.insert(known.end(), extra.begin(), extra.end());
  lua_pushnil(L_);
  while (lua_next(L_, index_) != 0) {
    lua_pop(L_, 1);
    if (lua_type(L_, -1) == LUA_TSTRING) {
      const std::string k = lua_tostring(L_, -1);
      if (k.rfind("__", 0) != 0 && std::find(known.begin(), known.end(), k) == known.end()) {
        lua_pop(L_, 1);
        throw InputError(path_ + ": unknown key '" + k + "'" + didYouMean(k, known));
      }
    } else {
      lua_pop(L_, 1);
      throw InputError(path_ + ": unexpected positional value (use key = value)");
    }
  }
}

}  // namespace adit
