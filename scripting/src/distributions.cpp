#include "scripting/distributions.hpp"

#include <lua.hpp>

#include <cmath>

#include "engine/errors.hpp"
#include "scripting/table_reader.hpp"

namespace adit {
namespace {

const char kSamplerKey = 0;

// The index whose cumulative probability first exceeds u (the last one for rounding).
std::size_t pickIndex(const std::vector<double>& p, double u) {
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    if (u < p[i]) return i;
    u -= p[i];
  }
  return p.size() - 1;
}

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
  // The proposal steers only what the load draws (the parameters), never a draw of the run.
  const ProposalDist* q = nullptr;
  if (s->proposal != nullptr && s->record != nullptr) {
    const auto it = s->proposal->draws.find(name);
    if (it != s->proposal->draws.end()) {
      if (distKindName(it->second.kind) != kind)
        throw InputError(name + ": the proposal is for a " + distKindName(it->second.kind) + " distribution, the scenario draws " +
                         kind + " here");
      q = &it->second;
    }
  }
  DrawRecord rec;
  rec.path = name;
  if (kind == "uniform") {
    const double a = field(L, index, "a"), b = field(L, index, "b");
    rec.kind = DistKind::Uniform;
    if (q != nullptr && b > a) {
      rec.coord = sampleBeta(r, q->alpha, q->beta);
      rec.log_q = logBetaPdf(rec.coord, q->alpha, q->beta);
      v = a + (b - a) * rec.coord;
    } else {
      v = r.uniform(a, b);
      rec.coord = b > a ? (v - a) / (b - a) : 0.0;
    }
  } else if (kind == "integer") {
    const double a = field(L, index, "a"), b = field(L, index, "b");
    const double n = b - a + 1.0;
    rec.kind = DistKind::Integer;
    rec.log_p = -std::log(n);
    if (q != nullptr && static_cast<double>(q->p.size()) == n) {
      for (std::size_t i = 0; i < q->p.size(); ++i)
        if (!(q->p[i] > 0.0))
          throw InputError(name + ": the proposal gives " + formatNumber(a + static_cast<double>(i)) +
                           " no probability: a proposal must keep every value integer(a, b) can take");
      const std::size_t i = pickIndex(q->p, r.uniform());
      rec.log_q = std::log(q->p[i]);
      v = a + static_cast<double>(i);
    } else {
      v = std::floor(a + n * r.uniform());
      rec.log_q = rec.log_p;
    }
    rec.coord = v - a;
  } else if (kind == "normal") {
    const double m = field(L, index, "mean"), sd = field(L, index, "sd");
    rec.kind = DistKind::Normal;
    if (q != nullptr && sd > 0.0) {
      rec.coord = q->mean + q->sd * r.normal();
      rec.log_q = logNormalPdf((rec.coord - q->mean) / q->sd) - std::log(q->sd);
      v = m + sd * rec.coord;
    } else {
      v = m + sd * r.normal();
      rec.coord = sd > 0.0 ? (v - m) / sd : 0.0;
      rec.log_q = logNormalPdf(rec.coord);
    }
    rec.log_p = logNormalPdf(rec.coord);
  } else if (kind == "truncnormal") {
    const double m = field(L, index, "mean"), sd = field(L, index, "sd"), lo = field(L, index, "lo"),
                 hi = field(L, index, "hi");
    rec.kind = DistKind::TruncNormal;
    const bool steered = q != nullptr && sd > 0.0;
    const double mu = steered ? q->mean : 0.0, sigma = steered ? q->sd : 1.0;
    int tries = 0;
    do {
      v = steered ? m + sd * (mu + sigma * r.normal()) : m + sd * r.normal();
    } while ((v < lo || v > hi) && ++tries < 10000);
    if (v < lo || v > hi)
      throw InputError(name + (steered ? ": the proposal's truncnormal" : ": truncnormal") +
                       " rejected 10000 samples; is [lo, hi] far from the mean?");
    if (sd > 0.0) {
      const double zlo = (lo - m) / sd, zhi = (hi - m) / sd;
      rec.coord = (v - m) / sd;
      rec.log_p = logNormalPdf(rec.coord) - logNormalMass(zlo, zhi);
      rec.log_q = logNormalPdf((rec.coord - mu) / sigma) - std::log(sigma) -
                  logNormalMass((zlo - mu) / sigma, (zhi - mu) / sigma);
    }
  } else if (kind == "choice") {
    lua_getfield(L, index, "values");
    lua_getfield(L, index, "weights");
    const lua_Integer n = luaL_len(L, -2);
    std::vector<double> w;
    double total = 0.0;
    for (lua_Integer i = 1; i <= n; ++i) {
      lua_rawgeti(L, -1, i);
      w.push_back(lua_tonumber(L, -1));
      total += w.back();
      lua_pop(L, 1);
    }
    rec.kind = DistKind::Choice;
    std::size_t pick = 0;
    if (q != nullptr && static_cast<lua_Integer>(q->p.size()) == n) {
      for (std::size_t i = 0; i < w.size(); ++i)
        if ((w[i] > 0.0) != (q->p[i] > 0.0))
          throw InputError(name + ": the proposal gives choice " + std::to_string(i + 1) + " probability " +
                           formatNumber(q->p[i]) + " where the scenario gives it weight " + formatNumber(w[i]) +
                           ": a proposal must keep exactly the choices the scenario can make");
      pick = pickIndex(q->p, r.uniform());
      rec.log_q = std::log(q->p[pick]);
    } else {
      double u = r.uniform() * total;
      for (std::size_t i = 0; i < w.size(); ++i) {
        pick = i;
        if (u < w[i]) break;
        u -= w[i];
      }
      rec.log_q = std::log(w[pick] / total);
    }
    rec.log_p = std::log(w[pick] / total);
    rec.coord = static_cast<double>(pick);
    lua_rawgeti(L, -2, static_cast<lua_Integer>(pick) + 1);
    v = lua_tonumber(L, -1);
    lua_pop(L, 3);
  } else {
    throw InputError(name + ": unknown distribution '" + kind + "'");
  }
  if (s->record != nullptr && s->draws != nullptr) s->draws->push_back(rec);
  if (s->record != nullptr) s->record->emplace_back(name, formatNumber(v));
  return true;
}

}  // namespace adit
