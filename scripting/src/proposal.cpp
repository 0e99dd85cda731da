#include "scripting/proposal.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

#include "engine/errors.hpp"

namespace adit {
namespace {

const std::pair<DistKind, const char*> kKinds[] = {{DistKind::Uniform, "uniform"},
                                                   {DistKind::Integer, "integer"},
                                                   {DistKind::Normal, "normal"},
                                                   {DistKind::TruncNormal, "truncnormal"},
                                                   {DistKind::Choice, "choice"}};

double positive(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || !j.at(key).is_number())
    throw InputError(where + "." + key + ": expected a number");
  const double v = j.at(key).get<double>();
  if (!(v > 0.0) || !std::isfinite(v))
    throw InputError(where + "." + key + ": " + j.at(key).dump() + " must be positive and finite");
  return v;
}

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
    if (p.kind == DistKind::Uniform) {
      p.alpha = positive(d, "alpha", w);
      p.beta = positive(d, "beta", w);
    } else if (p.kind == DistKind::Normal || p.kind == DistKind::TruncNormal) {
      if (!d.contains("mean") || !d.at("mean").is_number() || !std::isfinite(d.at("mean").get<double>()))
        throw InputError(w + ".mean: expected a finite number");
      p.mean = d.at("mean").get<double>();
      p.sd = positive(d, "sd", w);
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
      if (!(total > 0.0)) throw InputError(w + ".p: the probabilities add up to 0");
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
