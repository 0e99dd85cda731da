#include "scripting/proposal.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "engine/errors.hpp"
#include "scripting/table_reader.hpp"

namespace adit {
namespace {

const std::pair<DistKind, const char*> kKinds[] = {{DistKind::Uniform, "uniform"},
                                                   {DistKind::Integer, "integer"},
                                                   {DistKind::Normal, "normal"},
                                                   {DistKind::TruncNormal, "truncnormal"},
                                                   {DistKind::Choice, "choice"}};

// Gamma(k, 1) by Marsaglia and Tsang (2000), k < 1 boosted by U^(1/k).
double sampleGamma(Rng& r, double k) {
  if (k < 1.0) {
    double u = r.uniform();
    while (u <= 0.0) u = r.uniform();
    return sampleGamma(r, k + 1.0) * std::pow(u, 1.0 / k);
  }
  const double d = k - 1.0 / 3.0, c = 1.0 / std::sqrt(9.0 * d);
  for (;;) {
    const double x = r.normal();
    double v = 1.0 + c * x;
    if (v <= 0.0) continue;
    v = v * v * v;
    const double u = r.uniform();
    if (u < 1.0 - 0.0331 * x * x * x * x) return d * v;
    if (u > 0.0 && std::log(u) < 0.5 * x * x + d * (1.0 - v + std::log(v))) return d * v;
  }
}

// The index whose cumulative probability first exceeds u (the last one for rounding).
std::size_t pickIndex(const std::vector<double>& p, double u) {
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    if (u < p[i]) return i;
    u -= p[i];
  }
  return p.size() - 1;
}

// A proposal parameter in [lo, hi]: beyond those a density underflows or its normaliser
// overflows, and the weights would not be numbers.
double bounded(const nlohmann::json& j, const char* key, const std::string& where, double lo, double hi) {
  if (!j.contains(key) || !j.at(key).is_number()) throw InputError(where + "." + key + ": expected a number");
  const double v = j.at(key).get<double>();
  if (!(v >= lo && v <= hi))
    throw InputError(where + "." + key + ": " + j.at(key).dump() + " is outside [" + formatNumber(lo) + ", " +
                     formatNumber(hi) + "]");
  return v;
}

// log(exp(a) + exp(b)) without overflow.
double logAdd(double a, double b) {
  if (a < b) std::swap(a, b);
  if (b == -std::numeric_limits<double>::infinity()) return a;
  return a + std::log1p(std::exp(b - a));
}

// The scenario's own draw, as always: the same calls on r in the same order.
double drawOwn(Rng& r, const DeclaredDist& d, const std::string& path, std::size_t& pick) {
  switch (d.kind) {
    case DistKind::Uniform: return r.uniform(d.a, d.b);
    case DistKind::Integer: return std::floor(d.a + (d.b - d.a + 1.0) * r.uniform());
    case DistKind::Normal: return d.mean + d.sd * r.normal();
    case DistKind::TruncNormal: {
      double v = 0.0;
      int tries = 0;
      do {
        v = d.mean + d.sd * r.normal();
      } while ((v < d.lo || v > d.hi) && ++tries < 10000);
      if (v < d.lo || v > d.hi)
        throw InputError(path + ": truncnormal rejected 10000 samples; is [lo, hi] far from the mean?");
      return v;
    }
    case DistKind::Choice: {
      double total = 0.0;
      for (double w : d.weights) total += w;
      double u = r.uniform() * total;
      for (std::size_t i = 0; i < d.weights.size(); ++i) {
        pick = i;
        if (u < d.weights[i]) break;
        u -= d.weights[i];
      }
      return d.values[pick];
    }
  }
  return 0.0;
}

// The proposal's draw in the standard coordinate (the index for choice and integer).
double drawProposed(Rng& r, const DeclaredDist& d, const ProposalDist& q, const std::string& path) {
  switch (d.kind) {
    case DistKind::Uniform:  // never exactly 0 or 1, where a Beta's density may be 0 or infinite
      return std::clamp(sampleBeta(r, q.alpha, q.beta), std::numeric_limits<double>::min(),
                        1.0 - std::numeric_limits<double>::epsilon() / 2);
    case DistKind::Integer:
    case DistKind::Choice: return static_cast<double>(pickIndex(q.p, r.uniform()));
    case DistKind::Normal: return q.mean + q.sd * r.normal();
    case DistKind::TruncNormal: {
      const double zlo = (d.lo - d.mean) / d.sd, zhi = (d.hi - d.mean) / d.sd;
      double z = 0.0;
      int tries = 0;
      do {
        z = q.mean + q.sd * r.normal();
      } while ((z < zlo || z > zhi) && ++tries < 10000);
      if (z < zlo || z > zhi)
        throw InputError(path +
                         ": the proposal's truncnormal rejected 10000 samples; is its mean far outside [lo, hi]?");
      return z;
    }
  }
  return 0.0;
}

// The log densities at coordinate c: of the scenario's distribution, and of the proposal alone.
std::pair<double, double> logDensities(const DeclaredDist& d, const ProposalDist* q, double c) {
  switch (d.kind) {
    case DistKind::Uniform: return {0.0, q ? logBetaPdf(c, q->alpha, q->beta) : 0.0};
    case DistKind::Integer: {
      const double lp = -std::log(d.b - d.a + 1.0);
      return {lp, q ? std::log(q->p[static_cast<std::size_t>(c)]) : lp};
    }
    case DistKind::Normal:
      return {logNormalPdf(c), q ? logNormalPdf((c - q->mean) / q->sd) - std::log(q->sd) : logNormalPdf(c)};
    case DistKind::TruncNormal: {
      const double zlo = (d.lo - d.mean) / d.sd, zhi = (d.hi - d.mean) / d.sd;
      const double lp = logNormalPdf(c) - logNormalMass(zlo, zhi);
      if (!q) return {lp, lp};
      return {lp, logNormalPdf((c - q->mean) / q->sd) - std::log(q->sd) -
                      logNormalMass((zlo - q->mean) / q->sd, (zhi - q->mean) / q->sd)};
    }
    case DistKind::Choice: {
      double total = 0.0;
      for (double w : d.weights) total += w;
      const double lp = std::log(d.weights[static_cast<std::size_t>(c)] / total);
      return {lp, q ? std::log(q->p[static_cast<std::size_t>(c)]) : lp};
    }
  }
  return {0.0, 0.0};
}

// Whether q can stand for d: a proposal that cannot is an InputError; one that does not apply
// (a degenerate distribution, another number of choices) is not used.
bool applies(const DeclaredDist& d, const ProposalDist& q, const std::string& path) {
  switch (d.kind) {
    case DistKind::Uniform: return d.b > d.a;
    case DistKind::Normal:
    case DistKind::TruncNormal: return d.sd > 0.0;
    case DistKind::Integer:
      if (static_cast<double>(q.p.size()) != d.b - d.a + 1.0) return false;
      for (std::size_t i = 0; i < q.p.size(); ++i)
        if (!(q.p[i] > 0.0))
          throw InputError(path + ": the proposal gives " + formatNumber(d.a + static_cast<double>(i)) +
                           " no probability: a proposal must keep every value integer(a, b) can take");
      return true;
    case DistKind::Choice:
      if (q.p.size() != d.weights.size()) return false;
      for (std::size_t i = 0; i < d.weights.size(); ++i)
        if ((d.weights[i] > 0.0) != (q.p[i] > 0.0))
          throw InputError(path + ": the proposal gives choice " + std::to_string(i + 1) + " probability " +
                           formatNumber(q.p[i]) + " where the scenario gives it weight " + formatNumber(d.weights[i]) +
                           ": a proposal must keep exactly the choices the scenario can make");
      return true;
  }
  return false;
}

}  // namespace

const char* distKindName(DistKind k) {
  for (const auto& [kind, name] : kKinds)
    if (kind == k) return name;
  return "?";
}

std::optional<DistKind> distKindFrom(const std::string& name) {
  for (const auto& [kind, n] : kKinds)
    if (name == n) return kind;
  return std::nullopt;
}

double normalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

double logNormalPdf(double z) { return -0.5 * z * z - 0.5 * std::log(2.0 * M_PI); }

double logNormalMass(double lo, double hi) {
  // In the upper tail by symmetry, where 1 - cdf would cancel.
  const double m = lo > 0.0 ? normalCdf(-lo) - normalCdf(-hi) : normalCdf(hi) - normalCdf(lo);
  return std::log(m);
}

double logBetaPdf(double u, double alpha, double beta) {
  return (alpha - 1.0) * std::log(u) + (beta - 1.0) * std::log1p(-u) -
         (std::lgamma(alpha) + std::lgamma(beta) - std::lgamma(alpha + beta));
}

double sampleBeta(Rng& r, double alpha, double beta) {
  const double x = sampleGamma(r, alpha), y = sampleGamma(r, beta);
  return x / (x + y);
}

Proposal proposalFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object() || !j.contains("draws") || !j.at("draws").is_object())
    throw InputError(where + ": expected an object with \"draws\": {\"key path\": {\"dist\": ...}, ...}");
  Proposal out;
  for (auto it = j.at("draws").begin(); it != j.at("draws").end(); ++it) {
    const std::string w = where + ".draws[\"" + it.key() + "\"]";
    const nlohmann::json& d = it.value();
    if (!d.is_object() || !d.contains("dist") || !d.at("dist").is_string())
      throw InputError(w + ": expected an object with \"dist\"");
    const std::optional<DistKind> kind = distKindFrom(d.at("dist").get<std::string>());
    if (!kind)
      throw InputError(w + ".dist: \"" + d.at("dist").get<std::string>() +
                       "\" is none of uniform, integer, normal, truncnormal, choice");
    ProposalDist p;
    p.kind = *kind;
    if (d.contains("defensive")) {
      const nlohmann::json& x = d.at("defensive");
      if (!x.is_number() || !(x.get<double>() >= 0.0) || !(x.get<double>() < 1.0))
        throw InputError(w + ".defensive: expected the share of the scenario's own distribution, 0 <= x < 1");
      p.defensive = x.get<double>();
    }
    if (p.kind == DistKind::Uniform) {
      p.alpha = bounded(d, "alpha", w, 1e-3, 1e6);
      p.beta = bounded(d, "beta", w, 1e-3, 1e6);
    } else if (p.kind == DistKind::Normal || p.kind == DistKind::TruncNormal) {
      p.mean = bounded(d, "mean", w, -1e3, 1e3);  // in sd of the scenario's distribution
      p.sd = bounded(d, "sd", w, 1e-6, 1e3);
    } else {
      if (!d.contains("p") || !d.at("p").is_array() || d.at("p").empty())
        throw InputError(w + ".p: expected a list of probabilities, one per choice");
      double total = 0.0;
      for (std::size_t i = 0; i < d.at("p").size(); ++i) {
        const nlohmann::json& x = d.at("p")[i];
        if (!x.is_number() || !(x.get<double>() >= 0.0) || !std::isfinite(x.get<double>()))
          throw InputError(w + ".p[" + std::to_string(i) + "]: " + x.dump() + " must be a probability >= 0");
        p.p.push_back(x.get<double>());
        total += p.p.back();
      }
      if (!(total > 0.0) || !std::isfinite(total))
        throw InputError(w + ".p: the probabilities add up to " + formatNumber(total) +
                         "; give shares that add up to 1");
      for (double& x : p.p) x /= total;
    }
    out.draws[it.key()] = p;
  }
  return out;
}

nlohmann::json proposalToJson(const Proposal& p) {
  nlohmann::json draws = nlohmann::json::object();
  for (const auto& [path, d] : p.draws) {
    nlohmann::json x = {{"dist", distKindName(d.kind)}};
    if (d.defensive > 0.0) x["defensive"] = d.defensive;
    if (d.kind == DistKind::Uniform) {
      x["alpha"] = d.alpha;
      x["beta"] = d.beta;
    } else if (d.kind == DistKind::Normal || d.kind == DistKind::TruncNormal) {
      x["mean"] = d.mean;
      x["sd"] = d.sd;
    } else {
      x["p"] = d.p;
    }
    draws[path] = x;
  }
  return {{"draws", draws}};
}

DrawRecord drawValue(Rng& r, const DeclaredDist& d, const ProposalDist* q, const std::string& path, double& v) {
  DrawRecord rec;
  rec.path = path;
  rec.kind = d.kind;
  if (d.kind == DistKind::Integer) rec.n = static_cast<int>(std::min(d.b - d.a + 1.0, 2e9));
  if (d.kind == DistKind::Choice) {
    double total = 0.0;
    for (double w : d.weights) total += w;
    rec.n = static_cast<int>(d.weights.size());
    for (double w : d.weights) rec.nominal.push_back(w / total);
  }
  if (q != nullptr && !applies(d, *q, path)) q = nullptr;
  // With a defensive share, one uniform picks the mixture's component first.
  const bool own = q == nullptr || (q->defensive > 0.0 && r.uniform() < q->defensive);
  std::size_t pick = 0;
  if (own) {
    v = drawOwn(r, d, path, pick);
    switch (d.kind) {
      case DistKind::Uniform: rec.coord = d.b > d.a ? (v - d.a) / (d.b - d.a) : 0.0; break;
      case DistKind::Integer: rec.coord = v - d.a; break;
      case DistKind::Normal:
      case DistKind::TruncNormal: rec.coord = d.sd > 0.0 ? (v - d.mean) / d.sd : 0.0; break;
      case DistKind::Choice: rec.coord = static_cast<double>(pick); break;
    }
  } else {
    rec.coord = drawProposed(r, d, *q, path);
    switch (d.kind) {
      case DistKind::Uniform: v = d.a + (d.b - d.a) * rec.coord; break;
      case DistKind::Integer: v = d.a + rec.coord; break;
      case DistKind::Normal:
      case DistKind::TruncNormal: v = d.mean + d.sd * rec.coord; break;
      case DistKind::Choice: v = d.values[static_cast<std::size_t>(rec.coord)]; break;
    }
  }
  const bool degenerate = (d.kind == DistKind::Uniform && !(d.b > d.a)) ||
                          ((d.kind == DistKind::Normal || d.kind == DistKind::TruncNormal) && !(d.sd > 0.0));
  if (!degenerate) {
    const auto [lp, lq] = logDensities(d, q, rec.coord);
    rec.log_p = lp;
    rec.log_q = q == nullptr         ? lp
                : q->defensive > 0.0 ? logAdd(std::log1p(-q->defensive) + lq, std::log(q->defensive) + lp)
                                     : lq;
  }
  return rec;
}

nlohmann::json drawRecordToJson(const DrawRecord& d) {
  nlohmann::json j = {
      {"path", d.path}, {"dist", distKindName(d.kind)}, {"coord", d.coord}, {"log_p", d.log_p}, {"log_q", d.log_q}};
  if (d.kind == DistKind::Choice || d.kind == DistKind::Integer) j["n"] = d.n;
  if (d.kind == DistKind::Choice) j["nominal"] = d.nominal;
  return j;
}

DrawRecord drawRecordFromJson(const nlohmann::json& j, const std::string& where) {
  auto number = [&](const char* key) {
    if (!j.contains(key) || !j.at(key).is_number()) throw InputError(where + "." + key + ": expected a number");
    return j.at(key).get<double>();
  };
  DrawRecord d;
  if (!j.is_object() || !j.contains("path") || !j.at("path").is_string())
    throw InputError(where + ".path: expected a key path");
  d.path = j.at("path").get<std::string>();
  const std::optional<DistKind> kind =
      j.contains("dist") && j.at("dist").is_string() ? distKindFrom(j.at("dist").get<std::string>()) : std::nullopt;
  if (!kind) throw InputError(where + ".dist: expected one of uniform, integer, normal, truncnormal, choice");
  d.kind = *kind;
  d.coord = number("coord");
  d.log_p = number("log_p");
  d.log_q = number("log_q");
  if (d.kind == DistKind::Choice || d.kind == DistKind::Integer) d.n = static_cast<int>(number("n"));
  if (d.kind == DistKind::Choice) {
    if (!j.contains("nominal") || !j.at("nominal").is_array())
      throw InputError(where + ".nominal: expected the choice's probabilities");
    for (const nlohmann::json& x : j.at("nominal")) {
      if (!x.is_number()) throw InputError(where + ".nominal: expected numbers");
      d.nominal.push_back(x.get<double>());
    }
  }
  return d;
}

Proposal readProposal(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the proposal");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not JSON (" + std::string(e.what()) + ")");
  }
  return proposalFromJson(j, path + ": proposal");
}

}  // namespace adit
