#include "scripting/distributions.hpp"

#include <lua.hpp>

#include <algorithm>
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

std::uint64_t samplerSeed(std::uint64_t run_seed, int draw) {
  return childSeed(streamSeed(run_seed, Stream::Sampler), static_cast<std::uint64_t>(draw));
}

Rng valueStream(std::uint64_t sampler_seed, const std::string& path) {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a of the key path
  for (unsigned char c : path) h = (h ^ c) * 0x100000001b3ull;
  return Rng::stream(sampler_seed, h);
}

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
  Rng r = valueStream(s->seed, name);
  // The proposal steers only what the load draws (the parameters), never a draw of the run.
  const ProposalDist* q = nullptr;
  if (s->proposal != nullptr && s->record != nullptr) {
    const auto it = s->proposal->draws.find(name);
    if (it != s->proposal->draws.end()) {
      if (distKindName(it->second.kind) != kind)
        throw InputError(name + ": the proposal is for a " + distKindName(it->second.kind) +
                         " distribution, the scenario draws " + kind + " here");
      q = &it->second;
    }
  }
  const std::optional<DistKind> k = distKindFrom(kind);
  if (!k) throw InputError(name + ": unknown distribution '" + kind + "'");
  DeclaredDist d;
  d.kind = *k;
  if (d.kind == DistKind::Uniform || d.kind == DistKind::Integer) {
    d.a = field(L, index, "a");
    d.b = field(L, index, "b");
  } else if (d.kind == DistKind::Normal || d.kind == DistKind::TruncNormal) {
    d.mean = field(L, index, "mean");
    d.sd = field(L, index, "sd");
    if (d.kind == DistKind::TruncNormal) d.lo = field(L, index, "lo"), d.hi = field(L, index, "hi");
  } else {
    lua_getfield(L, index, "values");
    lua_getfield(L, index, "weights");
    const lua_Integer n = luaL_len(L, -2);
    for (lua_Integer i = 1; i <= n; ++i) {
      lua_rawgeti(L, -1, i);
      d.weights.push_back(lua_tonumber(L, -1));
      lua_pop(L, 1);
      lua_rawgeti(L, -2, i);
      d.values.push_back(lua_tonumber(L, -1));
      lua_pop(L, 1);
    }
    lua_pop(L, 2);
  }
  const DrawRecord rec = drawValue(r, d, q, name, v);
  if (s->record != nullptr && s->draws != nullptr) s->draws->push_back(rec);
  if (s->record != nullptr) s->record->emplace_back(name, formatNumber(v));
  return true;
}

}  // namespace adit
