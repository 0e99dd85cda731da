#include "scripting/distributions.hpp"

#include <lua.hpp>

#include <cmath>

#include "engine/errors.hpp"
#include "scripting/table_reader.hpp"

namespace adit {
namespace {

const char kSamplerKey = 0;

double field(lua_State* L, int index, const char* key) {
  lua_getfield(L, index, key);
  const double v = lua_tonumber(L, -1);
  lua_pop(L, 1);
  return v;
}

}  // namespace

void installSampler(lua_State* L, Sampler* s) {
  lua_pushlightuserdata(L, s);
  lua_rawsetp(L, LUA_REGISTRYINDEX, &kSamplerKey);
}

bool sampleIfDistribution(lua_State* L, int index, const std::string& name, double& v) {
  index = lua_absindex(L, index);
  if (kindOf(L, index) != "distribution") return false;
  lua_rawgetp(L, LUA_REGISTRYINDEX, &kSamplerKey);
  auto* s = static_cast<Sampler*>(lua_touserdata(L, -1));
  lua_pop(L, 1);
  if (s == nullptr) throw InputError(name + ": a distribution is not allowed here");
  lua_getfield(L, index, "dist");
  const std::string kind = lua_tostring(L, -1);
  lua_pop(L, 1);
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a of the key path
  for (unsigned char c : name) h = (h ^ c) * 0x100000001b3ull;
  Rng r = Rng::stream(s->seed, h);
  if (kind == "uniform") {
    v = r.uniform(field(L, index, "a"), field(L, index, "b"));
  } else if (kind == "integer") {
    const double a = field(L, index, "a"), b = field(L, index, "b");
    v = std::floor(a + (b - a + 1.0) * r.uniform());
  } else if (kind == "normal") {
    v = field(L, index, "mean") + field(L, index, "sd") * r.normal();
  } else if (kind == "truncnormal") {
    const double m = field(L, index, "mean"), sd = field(L, index, "sd"), lo = field(L, index, "lo"),
                 hi = field(L, index, "hi");
    int tries = 0;
    do {
      v = m + sd * r.normal();
    } while ((v < lo || v > hi) && ++tries < 10000);
    if (v < lo || v > hi)
      throw InputError(name + ": truncnormal rejected 10000 samples; is [lo, hi] far from the mean?");
  } else if (kind == "choice") {
    lua_getfield(L, index, "values");
    lua_getfield(L, index, "weights");
    const lua_Integer n = luaL_len(L, -2);
    double total = 0.0;
    for (lua_Integer i = 1; i <= n; ++i) {
      lua_rawgeti(L, -1, i);
      total += lua_tonumber(L, -1);
      lua_pop(L, 1);
    }
    double u = r.uniform() * total;
    for (lua_Integer i = 1; i <= n; ++i) {
      lua_rawgeti(L, -1, i);
      const double w = lua_tonumber(L, -1);
      lua_pop(L, 1);
      lua_rawgeti(L, -2, i);
      v = lua_tonumber(L, -1);
      lua_pop(L, 1);
      if (u < w) break;
      u -= w;
    }
    lua_pop(L, 2);
  } else {
    throw InputError(name + ": unknown distribution '" + kind + "'");
  }
  if (s->record != nullptr) s->record->emplace_back(name, formatNumber(v));
  return true;
}

}  // namespace adit
