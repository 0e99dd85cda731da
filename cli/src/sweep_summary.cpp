// The sweep's summary, printed and as files (see sweep_summary.hpp).
#include "cli/sweep_summary.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "cli/plot.hpp"
#include "cli/stats.hpp"
#include "sim/durable.hpp"

namespace adit {
using nlohmann::json;

namespace {

std::string fmt(double v, int digits = 3) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

json rate(int k, int n) {
  if (n == 0) return {{"k", 0}, {"n", 0}, {"estimate", nullptr}, {"ci95", nullptr}};
  const Interval ci = clopperPearson(k, n);
  return {{"k", k}, {"n", n}, {"estimate", static_cast<double>(k) / n}, {"ci95", {ci.lo, ci.hi}}};
}

std::string describeRate(const std::string& what, const json& r) {
  if (r["n"].get<int>() == 0) return what + ": no runs with a known outcome";
  return what + ": " + std::to_string(r["k"].get<int>()) + " of " + std::to_string(r["n"].get<int>()) + " = " +
         fmt(100.0 * r["estimate"].get<double>(), 1) + " % (95 % CI " + fmt(100.0 * r["ci95"][0].get<double>(), 1) +
         " .. " + fmt(100.0 * r["ci95"][1].get<double>(), 1) + " %)";
}

// Counts over a set of lines: all, those with an outcome, and the events among them.
struct Tally {
  int n = 0, known = 0, collisions = 0, near = 0, success = 0;
  void add(const SweepLine& l) {
    ++n;
    success += l.success;
    if (l.hasOutcome()) {
      ++known;
      collisions += *l.collision;
      near += l.near_miss.value_or(false);
    }
  }
};

// The five runs closest to a person, with the commands that replay them.
json worstBySeparation(const std::vector<SweepLine>& lines) {
  std::vector<const SweepLine*> by_sep;
  for (const SweepLine& l : lines)
    if (l.min_separation_m) by_sep.push_back(&l);
  std::sort(by_sep.begin(), by_sep.end(), [](const SweepLine* a, const SweepLine* b) {
    return *a->min_separation_m != *b->min_separation_m ? *a->min_separation_m < *b->min_separation_m
                                                        : a->index < b->index;
  });
  json out = json::array();
  for (std::size_t i = 0; i < std::min<std::size_t>(5, by_sep.size()); ++i)
    out.push_back({{"index", by_sep[i]->index},
                   {"min_separation_m", *by_sep[i]->min_separation_m},
                   {"status", by_sep[i]->status},
                   {"replay", by_sep[i]->replay}});
  return out;
}

// How each failure rate depends on each sampled (numeric) parameter: four bins of equal count.
json byParameter(const std::vector<SweepLine>& lines) {
  std::set<std::string> params;
  for (const SweepLine& l : lines)
    for (const auto& [k, v] : l.parameters)
      if (v.is_number()) params.insert(k);
  json out = json::object();
  for (const std::string& p : params) {
    std::vector<std::pair<double, const SweepLine*>> v;
    for (const SweepLine& l : lines) {
      const auto it = l.parameters.find(p);
      if (it != l.parameters.end() && it->second.is_number()) v.emplace_back(it->second.get<double>(), &l);
    }
    std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
      return a.first != b.first ? a.first < b.first : a.second->index < b.second->index;
    });
    if (v.size() < 2 || v.front().first == v.back().first) continue;  // not varied: nothing to show
    json bins = json::array();
    const int nb = static_cast<int>(std::min<std::size_t>(4, v.size()));
    for (int b = 0; b < nb; ++b) {
      const std::size_t i0 = v.size() * b / nb, i1 = v.size() * (b + 1) / nb;
      Tally t;
      for (std::size_t i = i0; i < i1; ++i) t.add(*v[i].second);
      bins.push_back({{"from", v[i0].first},
                      {"to", v[i1 - 1].first},
                      {"runs", t.n},
                      {"collision", rate(t.collisions, t.known)},
                      {"near_miss", rate(t.near, t.known)},
                      {"mission_failure", rate(t.n - t.success, t.n)}});
    }
    out[p] = bins;
  }
  return out;
}

void printSummary(const json& s) {
  std::printf("\n%s: %d runs (%d planned)", s["scenario"].get<std::string>().c_str(), s["runs"].get<int>(),
              s["runs_planned"].get<int>());
  for (auto it = s["statuses"].begin(); it != s["statuses"].end(); ++it)
    std::printf(", %d %s", it.value().get<int>(), it.key().c_str());
  std::printf(
      "\n  %s\n  %s\n  %s\n", describeRate("collision", s["collision"]).c_str(),
      describeRate("near miss (separation < " + fmt(s["near_miss_m"].get<double>(), 2) + " m)", s["near_miss"]).c_str(),
      describeRate("mission success", s["mission_success"]).c_str());
  if (s.contains("sprt")) std::printf("  SPRT on the near-miss rate: %s\n", s["sprt"].get<std::string>().c_str());
  if (!s["worst_by_separation"].empty()) {
    std::printf("  closest runs:\n");
    for (const auto& w : s["worst_by_separation"])
      std::printf("    #%-5d %.3f m  %-7s %s\n", w["index"].get<int>(), w["min_separation_m"].get<double>(),
                  w["status"].get<std::string>().c_str(), w["replay"].get<std::string>().c_str());
  }
  for (auto it = s["by_parameter"].begin(); it != s["by_parameter"].end(); ++it) {
    std::printf("  by %s:", it.key().c_str());
    for (const auto& b : it.value()) {
      const json& nm = b["near_miss"];
      std::printf("  [%.3g..%.3g] near miss %s/%s", b["from"].get<double>(), b["to"].get<double>(),
                  std::to_string(nm["k"].get<int>()).c_str(), std::to_string(nm["n"].get<int>()).c_str());
    }
    std::printf("\n");
  }
}

// Plots with gnuplot (Debian's gnuplot-nox). Returns the PNG files made (none when gnuplot
// is missing or fails).
std::vector<std::string> writePlots(const std::string& dir, const json& s, const std::vector<SweepLine>& lines) {
  std::vector<std::string> pngs;
  if (!haveGnuplot("adit sweep")) return pngs;
  {
    std::ostringstream d;
    for (const SweepLine& l : lines)
      if (l.min_separation_m) d << *l.min_separation_m << "\n";
    writeFileAtomic(dir + "/separation.dat", d.str());
  }
  std::ostringstream g;
  g << "set terminal png size 800,500 noenhanced\nset grid\n";
  g << "set output '" << dir << "/separation.png'\nset title 'Minimum separation to people per run'\n"
    << "set xlabel 'separation (m)'\nset ylabel 'runs'\nbinwidth = 0.1\nbin(x) = binwidth * floor(x / binwidth)\n"
    << "set style fill solid 0.6\nset arrow from " << s["near_miss_m"].get<double>() << ", graph 0 to "
    << s["near_miss_m"].get<double>() << ", graph 1 nohead lc rgb 'red' lw 2\n"
    << "plot '" << dir << "/separation.dat' using (bin($1) + binwidth / 2):(1.0) smooth frequency with boxes "
    << "title 'runs' lc rgb '#3070b0'\nunset arrow\n";
  pngs.push_back("separation.png");
  for (auto it = s["by_parameter"].begin(); it != s["by_parameter"].end(); ++it) {
    std::string safe = it.key();
    for (char& c : safe)
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    std::ostringstream d;
    for (const auto& b : it.value()) {
      const double mid = 0.5 * (b["from"].get<double>() + b["to"].get<double>());
      auto est = [&](const char* k) { return b[k]["estimate"].is_number() ? b[k]["estimate"].get<double>() : 0.0; };
      d << mid << " " << est("near_miss") << " " << est("collision") << " " << est("mission_failure") << "\n";
    }
    writeFileAtomic(dir + "/rate_" + safe + ".dat", d.str());
    g << "set output '" << dir << "/rate_" << safe << ".png'\nset title 'Failure rates against " << it.key()
      << "'\nset xlabel '" << it.key() << "'\nset ylabel 'rate'\nset yrange [0:1]\n"
      << "plot '" << dir << "/rate_" << safe << ".dat' using 1:2 with linespoints lw 2 title 'near miss', '' using 1:3 "
      << "with linespoints lw 2 title 'collision', '' using 1:4 with linespoints lw 2 title 'mission failure'\n"
      << "set autoscale y\n";
    pngs.push_back("rate_" + safe + ".png");
  }
  writeFileAtomic(dir + "/plots.gp", g.str());
  if (!runGnuplot(dir + "/plots.gp", dir + "/plots.log", "adit sweep")) return {};
  return pngs;
}

void writeHtml(const std::string& dir, const json& s, const std::vector<std::string>& pngs) {
  std::ostringstream h;
  const auto esc = htmlEscape;
  h << "<!doctype html><html><head><meta charset='utf-8'><title>adit sweep: " << esc(s["scenario"].get<std::string>())
    << "</title><style>body{font-family:sans-serif;margin:2em;max-width:70em}td,th{padding:.2em .8em;text-align:left}"
       "code{background:#eee}</style></head><body>";
  h << "<h1>Sweep of " << esc(s["scenario"].get<std::string>()) << "</h1><p>" << s["runs"].get<int>()
    << " runs (base seed " << s["base_seed"]
    << ")</p><table><tr><th>outcome</th><th>k / n</th><th>estimate</th><th>95 % CI (Clopper-Pearson)</th></tr>";
  for (const char* k : {"collision", "near_miss", "mission_success"}) {
    const json& r = s[k];
    h << "<tr><td>" << k << "</td><td>" << r["k"] << " / " << r["n"] << "</td><td>"
      << (r["estimate"].is_number() ? fmt(r["estimate"].get<double>()) : "-") << "</td><td>"
      << (r["ci95"].is_array() ? fmt(r["ci95"][0].get<double>()) + " .. " + fmt(r["ci95"][1].get<double>()) : "-")
      << "</td></tr>";
  }
  h << "</table>";
  if (s.contains("sprt")) h << "<p>SPRT on the near-miss rate: " << esc(s["sprt"].get<std::string>()) << "</p>";
  h << "<h2>Closest runs</h2><table><tr><th>run</th><th>separation (m)</th><th>status</th><th>replay</th></tr>";
  for (const auto& w : s["worst_by_separation"])
    h << "<tr><td>" << w["index"] << "</td><td>" << fmt(w["min_separation_m"].get<double>()) << "</td><td>"
      << esc(w["status"].get<std::string>()) << "</td><td><code>" << esc(w["replay"].get<std::string>())
      << "</code></td></tr>";
  h << "</table>";
  for (const std::string& p : pngs) h << "<h2>" << esc(p) << "</h2>" << embeddedPng(dir + "/" + p, p);
  h << "</body></html>\n";
  writeFileAtomic(dir + "/report.html", h.str());
}

}  // namespace

json sweepSummary(const SweepIdentity& id, const std::vector<SweepLine>& lines, const std::string& sprt_decision) {
  Tally t;
  std::map<std::string, int> statuses;
  for (const SweepLine& l : lines) {
    t.add(l);
    ++statuses[l.status];
  }
  json s;
  s["scenario"] = id.scenario;
  s["base_seed"] = id.base_seed;
  s["runs_planned"] = id.planned();
  s["runs"] = t.n;
  s["runs_with_outcome"] = t.known;
  s["statuses"] = statuses;
  s["near_miss_m"] = lines.empty() ? 1.0 : lines.front().near_miss_m;
  s["collision"] = rate(t.collisions, t.known);
  s["near_miss"] = rate(t.near, t.known);
  s["mission_success"] = rate(t.success, t.n);
  if (!sprt_decision.empty()) s["sprt"] = sprt_decision;
  s["worst_by_separation"] = worstBySeparation(lines);
  s["failed_runs"] = json::array();
  for (const SweepLine& l : lines)
    if (!l.success)
      s["failed_runs"].push_back(
          {{"index", l.index}, {"status", l.status}, {"reason", l.reason}, {"replay", l.replay}});
  s["by_parameter"] = byParameter(lines);
  return s;
}

void writeSweepOutputs(const std::string& dir, const SweepIdentity& id, const std::vector<SweepLine>& lines,
                       const std::string& sprt_decision, bool plots) {
  const json s = sweepSummary(id, lines, sprt_decision);
  writeFileAtomic(dir + "/summary.json", s.dump(2) + "\n");
  std::vector<std::string> pngs;
  if (plots) pngs = writePlots(dir, s, lines);
  writeHtml(dir, s, pngs);
  printSummary(s);
  std::printf("  summary: %s/summary.json, report: %s/report.html\n", dir.c_str(), dir.c_str());
}

}  // namespace adit
