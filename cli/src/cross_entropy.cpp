#include "cli/cross_entropy.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>

#include "engine/errors.hpp"

namespace adit {
namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

// The expectations an event may name, for the error message.
std::string offered(const ScenarioDef& def) {
  std::string s = "separation < X (to people, m), clearance < X (m)";
  for (std::size_t i = 0; i < def.expects.size(); ++i)
    s += ", expect[" + std::to_string(i + 1) + "] (" + def.expects[i].name + ")";
  return s;
}

bool hasRobustness(const ExpectDef& e) {
  if (e.kind == ExpectDef::Kind::StatesInOrder || e.kind == ExpectDef::Kind::MissionCompleted) return false;
  return !(e.kind == ExpectDef::Kind::Predicate && e.signal == Signal::State);
}

// Weights of the runs (their likelihood ratios), scaled by the largest so none overflows.
std::vector<double> relativeWeights(const std::vector<const SweepLine*>& runs) {
  double top = -std::numeric_limits<double>::infinity();
  for (const SweepLine* l : runs) top = std::max(top, l->log_weight);
  std::vector<double> w;
  for (const SweepLine* l : runs) w.push_back(std::exp(l->log_weight - top));
  return w;
}

ProposalDist nominalOf(const DrawRecord& d) {
  ProposalDist p;
  p.kind = d.kind;
  if (d.kind == DistKind::Choice) p.p = d.nominal;
  if (d.kind == DistKind::Integer) p.p.assign(static_cast<std::size_t>(d.n), 1.0 / d.n);
  return p;
}

// One path's weighted fit; `at` holds each elite run's coordinate and weight (summing to 1).
ProposalDist fitOne(const DrawRecord& first, const std::vector<std::pair<double, double>>& at, const ProposalDist& old,
                    const CeSettings& s) {
  const double lambda = s.smoothing, mu = s.spread_smoothing;
  ProposalDist p = old;
  p.defensive = s.defensive;
  double mean = 0.0, var = 0.0;
  for (const auto& [x, w] : at) mean += w * x;
  for (const auto& [x, w] : at) var += w * (x - mean) * (x - mean);
  if (first.kind == DistKind::Uniform) {
    // Beta by its moments: mean m, variance m (1 - m) / (alpha + beta + 1).
    const double m = std::clamp(mean, 0.01, 0.99);
    const double v = std::clamp(var, 1e-5, m * (1 - m) * 0.9);
    const double c = m * (1 - m) / v - 1.0;
    // The mean moves by lambda, the concentration alpha + beta by mu, and it grows at most as
    // much as an sd shrinking by max_shrink would (the spread goes as 1 / sqrt(alpha + beta)).
    const double old_c = old.alpha + old.beta, old_m = old.alpha / old_c;
    const double new_m = lambda * m + (1 - lambda) * old_m;
    const double new_c = std::clamp(mu * std::max(c, 0.6) + (1 - mu) * old_c, 0.6,
                                    std::min(500.0, old_c / (s.max_shrink * s.max_shrink)));
    p.alpha = std::max(new_m * new_c, 0.3);
    p.beta = std::max((1 - new_m) * new_c, 0.3);
  } else if (first.kind == DistKind::Normal || first.kind == DistKind::TruncNormal) {
    p.mean = lambda * mean + (1 - lambda) * old.mean;
    p.sd = std::max({mu * std::sqrt(var) + (1 - mu) * old.sd, s.max_shrink * old.sd, s.min_sd});
  } else {
    std::vector<double> f(old.p.size(), 0.0);
    for (const auto& [x, w] : at)
      if (x >= 0 && static_cast<std::size_t>(x) < f.size()) f[static_cast<std::size_t>(x)] += w;
    const std::vector<double> support = first.kind == DistKind::Choice ? first.nominal : old.p;
    double total = 0.0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      // Every value the scenario can draw keeps some probability, the others none.
      p.p[i] = support[i] > 0 ? std::max(mu * f[i] + (1 - mu) * old.p[i], 1e-3 / f.size()) : 0.0;
      total += p.p[i];
    }
    for (double& x : p.p) x /= total;
  }
  return p;
}

// P(S <= span) for the span S (largest rank - smallest + 1) of n of N ranks drawn at random:
// subsets spanning exactly j ranks number (N - j + 1) C(j - 2, n - 2) of C(N, n).
double spanCdf(int span, int n, int N) {
  auto logChoose = [](int a, int b) { return std::lgamma(a + 1.0) - std::lgamma(b + 1.0) - std::lgamma(a - b + 1.0); };
  double p = 0.0;
  for (int j = n; j <= std::min(span, N); ++j) p += (N - j + 1) * std::exp(logChoose(j - 2, n - 2) - logChoose(N, n));
  return p;
}

}  // namespace

bool eliteDiffers(const std::vector<double>& all, const std::vector<double>& elite, bool indices) {
  const int N = static_cast<int>(all.size()), n = static_cast<int>(elite.size());
  if (n == 0 || n >= N) return false;  // every run is elite: nothing to compare with
  constexpr double kZ = 3.0, kSpanP = 1e-3;
  const double fpc = static_cast<double>(N - n) / (N - 1);  // drawing without replacement
  if (indices) {
    std::map<double, int> runs, elites;
    for (double x : all) ++runs[x];
    for (double x : elite) ++elites[x];
    for (const auto& [value, a] : runs) {
      const double f = static_cast<double>(a) / N, var = n * f * (1 - f) * fpc;
      const auto it = elites.find(value);
      const double c = it == elites.end() ? 0.0 : it->second;
      if (var > 0 && std::abs(c - n * f) > kZ * std::sqrt(var)) return true;
    }
    return false;
  }
  std::vector<double> sorted = all;
  std::sort(sorted.begin(), sorted.end());
  auto rank = [&](double x) {  // 1-based; ties share their mean rank
    const auto lo = std::lower_bound(sorted.begin(), sorted.end(), x) - sorted.begin();
    const auto hi = std::upper_bound(sorted.begin(), sorted.end(), x) - sorted.begin();
    return 0.5 * static_cast<double>(lo + 1 + hi);
  };
  double sum = 0.0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double x : elite) sum += rank(x), lo = std::min(lo, rank(x)), hi = std::max(hi, rank(x));
  const double z = (sum / n - 0.5 * (N + 1)) / std::sqrt((N + 1.0) * (N - n) / (12.0 * n));
  if (std::abs(z) > kZ) return true;
  return n >= 3 && spanCdf(static_cast<int>(std::lround(hi - lo)) + 1, n, N) < kSpanP;
}

std::string threeFigures(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

RareEvent parseEvent(const std::string& text, const ScenarioDef& def) {
  RareEvent e;
  e.text = text;
  const std::string t = trim(text);
  const auto op = t.find('<');
  const std::string lhs = trim(t.substr(0, op));
  if (lhs == "separation") {
    e.score = RareEvent::Score::Separation;
  } else if (lhs == "clearance") {
    e.score = RareEvent::Score::Clearance;
    bool watched = false;
    for (const ExpectDef& x : def.expects) watched = watched || x.kind == ExpectDef::Kind::NoCollision;
    if (!watched)
      throw InputError("--event " + text + ": the clearance is measured only with no_collision() among the " +
                       "scenario's expectations");
  } else if (lhs.rfind("expect[", 0) == 0 && lhs.back() == ']') {
    char* end = nullptr;
    const long i = std::strtol(lhs.c_str() + 7, &end, 10);
    if (end != lhs.c_str() + lhs.size() - 1 || i < 1 || i > static_cast<long>(def.expects.size()))
      throw InputError("--event " + text + ": " + def.file + " has expect[1] to expect[" +
                       std::to_string(def.expects.size()) + "]");
    e.score = RareEvent::Score::Expectation;
    e.expectation = static_cast<int>(i - 1);
    if (!hasRobustness(def.expects[static_cast<std::size_t>(e.expectation)]))
      throw InputError("--event " + text + ": " + def.expects[static_cast<std::size_t>(e.expectation)].name +
                       " has no robustness to steer on; choose a comparison, no_collision(), no_crash() or "
                       "returned_to_start()");
    e.fails = op == std::string::npos;
  } else {
    throw InputError("--event " + text + ": expected one of " + offered(def));
  }
  if (op == std::string::npos) {
    if (!e.fails) throw InputError("--event " + text + ": expected " + lhs + " < X, e.g. " + lhs + " < 0.5");
    return e;
  }
  std::string rhs = t.substr(op + 1);
  if (!rhs.empty() && rhs[0] == '=') e.or_equal = true, rhs = rhs.substr(1);
  rhs = trim(rhs);
  char* end = nullptr;
  e.threshold = std::strtod(rhs.c_str(), &end);
  if (rhs.empty() || *end != '\0' || !std::isfinite(e.threshold))
    throw InputError("--event " + text + ": '" + rhs + "' is not a number");
  return e;
}

std::optional<double> eventScore(const RareEvent& e, const SweepLine& l) {
  if (!l.hasOutcome()) return std::nullopt;
  switch (e.score) {
    case RareEvent::Score::Separation: return l.min_separation_m;
    case RareEvent::Score::Clearance: return l.min_clearance_m;
    case RareEvent::Score::Expectation:
      if (static_cast<std::size_t>(e.expectation) >= l.expectations.size()) return std::nullopt;
      return l.expectations[static_cast<std::size_t>(e.expectation)].robustness;
  }
  return std::nullopt;
}

bool inEvent(const RareEvent& e, const SweepLine& l) {
  if (e.fails) {
    if (!l.hasOutcome() || static_cast<std::size_t>(e.expectation) >= l.expectations.size()) return false;
    return !l.expectations[static_cast<std::size_t>(e.expectation)].passed;
  }
  const std::optional<double> s = eventScore(e, l);
  return s && (e.or_equal ? *s <= e.threshold : *s < e.threshold);
}

double stageLevel(const std::vector<SweepLine>& lines, const RareEvent& e, double rho) {
  std::vector<double> s;
  for (const SweepLine& l : lines)
    if (const auto x = eventScore(e, l)) s.push_back(*x);
  if (s.empty()) return std::numeric_limits<double>::infinity();
  std::sort(s.begin(), s.end());
  const std::size_t k = static_cast<std::size_t>(std::max(1.0, std::ceil(rho * static_cast<double>(s.size())))) - 1;
  return std::max(s[std::min(k, s.size() - 1)], e.threshold);
}

Proposal fitProposal(const std::vector<SweepLine>& lines, const RareEvent& e, double level, const Proposal& previous,
                     const CeSettings& s) {
  std::vector<const SweepLine*> elite;
  for (const SweepLine& l : lines)
    if (const auto x = eventScore(e, l); x && *x <= level) elite.push_back(&l);
  if (elite.empty()) return previous;
  const std::vector<double> w = relativeWeights(elite);
  double total = 0.0;
  for (double x : w) total += x;
  std::map<std::string, std::vector<std::pair<double, double>>> at;  // path -> (coord, weight)
  std::map<std::string, DrawRecord> first;
  std::map<std::string, std::pair<std::vector<double>, std::vector<double>>> values;  // path -> (all, elite)
  if (s.screen)
    for (const SweepLine& l : lines)
      if (const auto x = eventScore(e, l))
        for (const DrawRecord& d : l.draws) {
          auto& v = values[d.path];
          v.first.push_back(d.coord);
          if (*x <= level) v.second.push_back(d.coord);
        }
  for (std::size_t i = 0; i < elite.size(); ++i)
    for (const DrawRecord& d : elite[i]->draws) {
      // An integer of more than 1,000 values keeps its own distribution.
      if (d.kind == DistKind::Integer && d.n > 1000) continue;
      at[d.path].emplace_back(d.coord, w[i] / total);
      first.emplace(d.path, d);
    }
  Proposal out = previous;
  for (auto& [path, xs] : at) {
    double sum = 0.0;
    for (const auto& x : xs) sum += x.second;
    for (auto& x : xs) x.second /= sum;  // runs that did not draw this path do not count
    const DrawRecord& d = first.at(path);
    if (s.screen) {
      const auto& [all, elite_values] = values.at(path);
      const bool indices = d.kind == DistKind::Choice || d.kind == DistKind::Integer;
      if (!eliteDiffers(all, elite_values, indices)) continue;  // keeps what it was drawn from
    }
    const auto old = previous.draws.find(path);
    const bool same = old != previous.draws.end() && old->second.kind == d.kind &&
                      ((d.kind != DistKind::Choice && d.kind != DistKind::Integer) ||
                       old->second.p.size() == static_cast<std::size_t>(d.n));
    out.draws[path] = fitOne(d, xs, same ? old->second : nominalOf(d), s);
  }
  return out;
}

double CrossEntropy::record(const std::vector<SweepLine>& lines) {
  const double level = stageLevel(lines, event_, settings_.rho);
  if (finalStage()) return level;
  proposal_ = fitProposal(lines, event_, level, proposal_, settings_);
  if (level <= event_.threshold && !reached_) {
    reached_ = true;
    final_ = std::min(final_, stage_ + 1);
  }
  ++stage_;
  return level;
}

IsEstimate estimate(const std::vector<SweepLine>& lines, const RareEvent& e) {
  IsEstimate r;
  r.runs = static_cast<int>(lines.size());
  if (lines.empty()) {
    r.warning = "no runs";
    return r;
  }
  std::vector<double> v;  // w * 1[event] per run
  double sum_w = 0.0, sum_w2 = 0.0, top = 0.0;
  for (const SweepLine& l : lines) {
    const bool hit = inEvent(e, l);
    const double w = hit ? std::exp(l.log_weight) : 0.0;
    v.push_back(w);
    if (hit) ++r.hits, sum_w += w, sum_w2 += w * w, top = std::max(top, w);
  }
  const double n = static_cast<double>(lines.size());
  r.p = sum_w / n;
  double ss = 0.0;
  for (double x : v) ss += (x - r.p) * (x - r.p);
  r.se = lines.size() > 1 ? std::sqrt(ss / (n - 1) / n) : 0.0;
  r.lo = std::max(0.0, r.p - 1.96 * r.se);
  r.hi = r.p + 1.96 * r.se;
  r.ess = sum_w2 > 0 ? sum_w * sum_w / sum_w2 : 0.0;
  r.max_share = sum_w > 0 ? top / sum_w : 0.0;
  if (r.se > 0) r.plain_runs_for_same_error = r.p * (1 - r.p) / (r.se * r.se);
  if (r.hits == 0)
    r.warning = "no run of the final stage was in the event: the estimate 0 bounds nothing; add stages or runs";
  else if (r.ess < 10 || r.max_share > 0.5)
    r.warning = "the weights degenerate: an effective sample size of " + threeFigures(r.ess) + " of " +
                std::to_string(r.hits) + " runs in the event, the largest weight " + threeFigures(100 * r.max_share) +
                " % of the estimate; do not trust the interval (more runs per stage, or a smaller --rho)";
  return r;
}

}  // namespace adit
