#include "cli/sweep.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "cli/flags.hpp"
#include "cli/plot.hpp"
#include "cli/stats.hpp"
#include "cli/workers.hpp"
#include "autonomy/seed_tree.hpp"
#include "engine/state_hash.hpp"
#include "sim/report.hpp"
#include "engine/errors.hpp"
#include "scripting/scenario_def.hpp"
#include "scripting/table_reader.hpp"

namespace adit {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string fmt(double v, int digits = 3) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

struct Options {
  std::string scenario;
  int runs = 100;
  std::uint64_t seed = 1;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string out;
  double timeout_s = 3600.0;
  int shard = 0, shards = 1;
  bool sprt = false;
  Sprt test;
  bool plots = true;
  Overrides sets;
};

void parseShard(const std::string& v, int& i, int& n) {
  const auto slash = v.find('/');
  if (slash == std::string::npos) throw InputError("--shard " + v + ": expected I/N, e.g. 0/4");
  i = static_cast<int>(parseWhole("--shard", v.substr(0, slash), 100000));
  n = static_cast<int>(parseWhole("--shard", v.substr(slash + 1), 100000));
  if (n < 1 || i >= n) throw InputError("--shard " + v + ": needs 0 <= I < N");
}

Sprt parseSprt(const std::string& v) {
  const auto comma = v.find(',');
  char *e1 = nullptr, *e2 = nullptr;
  const std::string a0 = comma == std::string::npos ? v : v.substr(0, comma);
  const std::string a1 = comma == std::string::npos ? "" : v.substr(comma + 1);
  Sprt t;
  t.p0 = std::strtod(a0.c_str(), &e1);
  t.p1 = std::strtod(a1.c_str(), &e2);
  if (comma == std::string::npos || *e1 != '\0' || *e2 != '\0' || !(t.p0 > 0) || !(t.p1 < 1) || !(t.p0 < t.p1))
    throw InputError("--sprt " + v + ": expected p0,p1 with 0 < p0 < p1 < 1 (near-miss rates)");
  return t;
}

Options parseOptions(const std::vector<std::string>& a) {
  const Flags f(a, {"--runs", "--seed", "--jobs", "--out", "--timeout", "--shard", "--sprt", "--set"}, {"--no-plots"});
  if (f.positional().size() > 1)
    throw InputError("unexpected argument '" + f.positional()[1] + "' (one scenario per sweep)");
  Options o;
  if (!f.positional().empty()) o.scenario = f.positional().front();
  o.runs = static_cast<int>(f.count("--runs", 100, 1, 10'000'000));
  o.seed = f.seed();
  o.jobs = static_cast<int>(f.count("--jobs", static_cast<std::uint64_t>(o.jobs), 1, 4096));
  o.out = f.text("--out");
  o.timeout_s = f.seconds("--timeout", o.timeout_s);
  const bool shard_given = f.has("--shard");
  if (shard_given) parseShard(f.text("--shard"), o.shard, o.shards);
  o.sprt = f.has("--sprt");
  if (o.sprt) o.test = parseSprt(f.text("--sprt"));
  o.sets = f.sets();
  o.plots = !f.has("--no-plots");
  if (o.scenario.empty()) throw InputError("sweep: no scenario file given");
  // A Slurm job array shards by itself.
  const char* task = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  if (!shard_given && task != nullptr && count != nullptr && *task != '\0' && *count != '\0') {
    const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
    const int base =
        min != nullptr && *min != '\0' ? static_cast<int>(parseWhole("SLURM_ARRAY_TASK_MIN", min, 100000)) : 0;
    o.shards = static_cast<int>(parseWhole("SLURM_ARRAY_TASK_COUNT", count, 100000));
    o.shard = static_cast<int>(parseWhole("SLURM_ARRAY_TASK_ID", task, 100000)) - base;
    if (o.shards < 1 || o.shard < 0 || o.shard >= o.shards)
      throw InputError("SLURM_ARRAY_TASK_ID/COUNT: task " + std::string(task) + " of " + count + " is not a shard");
  }
  return o;
}

// A run's line in runs.jsonl, from its exit and its report.
json runLine(int index, std::uint64_t seed, const std::string& dir, const JobResult& r, const std::string& replay) {
  json line = {{"index", index}, {"seed", seed}, {"wall_s", r.wall_s}, {"exit_code", r.exit_code}, {"replay", replay}};
  std::optional<RunReport> rep;
  std::string unreadable;  // why a report that is there cannot be read
  if (fs::exists(dir + "/report.json")) {
    try {
      rep = readReport(dir + "/report.json");
    } catch (const ReportError& e) {
      unreadable = e.what();
    }
  }
  const bool ran = (r.exit_code == 0 || r.exit_code == 1) && rep;
  std::string status = ran           ? (r.exit_code == 0 ? "pass" : "fail")
                       : r.timed_out ? "timeout"
                       : r.signal    ? "crash"
                                     : "error";
  line["status"] = status;
  line["success"] = status == "pass";
  line["parameters"] = json::object();
  if (rep)
    for (const auto& [k, v] : rep->parameters) line["parameters"][k] = v;
  if (ran) {
    const RunMetrics& m = rep->metrics;
    line["collision"] = m.collisions > 0;
    const std::optional<double>& sep = m.min_separation_to_people_m;
    line["min_separation_m"] = sep ? json(*sep) : json(nullptr);
    line["near_miss_m"] = rep->near_miss_m;
    line["near_miss"] = sep && *sep < rep->near_miss_m;
    line["state_hash"] = hashHex(rep->state_hash);
    const std::string failed = failedExpectations(*rep);
    line["reason"] = status == "pass" || failed.empty() ? rep->end_reason : failed;
  } else {
    line["collision"] = nullptr;
    line["near_miss"] = nullptr;
    line["min_separation_m"] = nullptr;
    std::string reason = r.timed_out ? "exceeded the time limit"
                         : r.signal  ? "killed by signal " + std::to_string(r.signal) + " (" + strsignal(r.signal) + ")"
                                     : "exit " + std::to_string(r.exit_code);
    std::ifstream log(dir + "/adit.log");
    std::string l, last;
    while (std::getline(log, l))
      if (!l.empty()) last = l;
    if (!unreadable.empty()) last = unreadable;
    if (!last.empty() && !r.timed_out) reason += ": " + last;
    line["reason"] = reason;
  }
  return line;
}

void appendLine(const std::string& path, const json& line) {
  const std::string text = line.dump() + "\n";
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd < 0) throw std::runtime_error("cannot append to " + path);
  const ssize_t n = ::write(fd, text.data(), text.size());  // one write: a line is whole or absent
  ::fsync(fd);
  ::close(fd);
  if (n != static_cast<ssize_t>(text.size())) throw std::runtime_error("short write to " + path);
}

// The valid lines of runs.jsonl, one per index (the first), sorted by index.
std::vector<json> readLines(const std::string& path) {
  std::map<int, json> by_index;
  std::ifstream in(path);
  std::string l;
  while (std::getline(in, l)) {
    if (l.empty()) continue;
    try {
      json j = json::parse(l);
      if (j.contains("index") && !by_index.count(j["index"].get<int>())) by_index[j["index"].get<int>()] = j;
    } catch (const std::exception&) {
      // a line cut short by a crash of the sweep itself: that run is redone
    }
  }
  std::vector<json> out;
  for (auto& [i, j] : by_index) out.push_back(std::move(j));
  return out;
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

bool numeric(const json& v) { return v.is_number(); }

}  // namespace

std::uint64_t sweepRunSeed(std::uint64_t base, int index) {
  // The base seed's children (the sweeps documented so far keep their seeds), cut short
  // enough to type in a replay command.
  return childSeed(base, static_cast<std::uint64_t>(index)) % 1'000'000'000'000ull;
}

json sweepSummary(const json& meta, const std::vector<json>& lines, const std::string& sprt_decision) {
  int n = 0, known = 0, collisions = 0, near = 0, success = 0;
  std::map<std::string, int> statuses;
  for (const json& l : lines) {
    ++n;
    ++statuses[l.value("status", "?")];
    success += l.value("success", false);
    if (l["collision"].is_boolean()) {
      ++known;
      collisions += l["collision"].get<bool>();
      near += l["near_miss"].get<bool>();
    }
  }
  json s;
  s["scenario"] = meta["scenario"];
  s["base_seed"] = meta["base_seed"];
  s["runs_planned"] = meta["runs"];
  s["runs"] = n;
  s["runs_with_outcome"] = known;
  s["statuses"] = statuses;
  s["near_miss_m"] = lines.empty() || !lines.front().contains("near_miss_m") ? json(1.0) : lines.front()["near_miss_m"];
  s["collision"] = rate(collisions, known);
  s["near_miss"] = rate(near, known);
  s["mission_success"] = rate(success, n);
  if (!sprt_decision.empty()) s["sprt"] = sprt_decision;
  // The worst runs by separation, with the command that replays each.
  std::vector<const json*> by_sep;
  for (const json& l : lines)
    if (l["min_separation_m"].is_number()) by_sep.push_back(&l);
  std::sort(by_sep.begin(), by_sep.end(), [](const json* a, const json* b) {
    const double x = (*a)["min_separation_m"].get<double>(), y = (*b)["min_separation_m"].get<double>();
    return x != y ? x < y : (*a)["index"].get<int>() < (*b)["index"].get<int>();
  });
  s["worst_by_separation"] = json::array();
  for (std::size_t i = 0; i < std::min<std::size_t>(5, by_sep.size()); ++i)
    s["worst_by_separation"].push_back({{"index", (*by_sep[i])["index"]},
                                        {"min_separation_m", (*by_sep[i])["min_separation_m"]},
                                        {"status", (*by_sep[i])["status"]},
                                        {"replay", (*by_sep[i])["replay"]}});
  s["failed_runs"] = json::array();
  for (const json& l : lines)
    if (!l.value("success", false))
      s["failed_runs"].push_back(
          {{"index", l["index"]}, {"status", l["status"]}, {"reason", l.value("reason", "")}, {"replay", l["replay"]}});
  // How each failure rate depends on each sampled (numeric) parameter: four bins of equal count.
  std::set<std::string> params;
  for (const json& l : lines)
    for (auto it = l["parameters"].begin(); it != l["parameters"].end(); ++it)
      if (numeric(it.value())) params.insert(it.key());
  s["by_parameter"] = json::object();
  for (const std::string& p : params) {
    std::vector<std::pair<double, const json*>> v;
    for (const json& l : lines)
      if (l["parameters"].contains(p) && numeric(l["parameters"][p]))
        v.emplace_back(l["parameters"][p].get<double>(), &l);
    std::sort(v.begin(), v.end(), [](const std::pair<double, const json*>& a, const std::pair<double, const json*>& b) {
      return a.first != b.first ? a.first < b.first : (*a.second)["index"].get<int>() < (*b.second)["index"].get<int>();
    });
    if (v.size() < 2 || v.front().first == v.back().first) continue;  // not varied: nothing to show
    json bins = json::array();
    const int nb = static_cast<int>(std::min<std::size_t>(4, v.size()));
    for (int b = 0; b < nb; ++b) {
      const std::size_t i0 = v.size() * b / nb, i1 = v.size() * (b + 1) / nb;
      int bn = 0, bk = 0, bc = 0, bnear = 0, bs = 0;
      for (std::size_t i = i0; i < i1; ++i) {
        const json& l = *v[i].second;
        ++bn;
        bs += l.value("success", false);
        if (l["collision"].is_boolean()) {
          ++bk;
          bc += l["collision"].get<bool>();
          bnear += l["near_miss"].get<bool>();
        }
      }
      bins.push_back({{"from", v[i0].first},
                      {"to", v[i1 - 1].first},
                      {"runs", bn},
                      {"collision", rate(bc, bk)},
                      {"near_miss", rate(bnear, bk)},
                      {"mission_failure", rate(bn - bs, bn)}});
    }
    s["by_parameter"][p] = bins;
  }
  return s;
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

// Plots with gnuplot (Debian's gnuplot-nox) and a self-contained HTML page. Returns the
// PNG files made ("" entries skipped when gnuplot is missing).
std::vector<std::string> writePlots(const std::string& dir, const json& s, const std::vector<json>& lines) {
  std::vector<std::string> pngs;
  if (!haveGnuplot("adit sweep")) return pngs;
  {
    std::ofstream d(dir + "/separation.dat");
    for (const json& l : lines)
      if (l["min_separation_m"].is_number()) d << l["min_separation_m"].get<double>() << "\n";
  }
  std::ofstream g(dir + "/plots.gp");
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
    std::ofstream d(dir + "/rate_" + safe + ".dat");
    for (const auto& b : it.value()) {
      const double mid = 0.5 * (b["from"].get<double>() + b["to"].get<double>());
      auto est = [&](const char* k) { return b[k]["estimate"].is_number() ? b[k]["estimate"].get<double>() : 0.0; };
      d << mid << " " << est("near_miss") << " " << est("collision") << " " << est("mission_failure") << "\n";
    }
    g << "set output '" << dir << "/rate_" << safe << ".png'\nset title 'Failure rates against " << it.key()
      << "'\nset xlabel '" << it.key() << "'\nset ylabel 'rate'\nset yrange [0:1]\n"
      << "plot '" << dir << "/rate_" << safe << ".dat' using 1:2 with linespoints lw 2 title 'near miss', '' using 1:3 "
      << "with linespoints lw 2 title 'collision', '' using 1:4 with linespoints lw 2 title 'mission failure'\n"
      << "set autoscale y\n";
    pngs.push_back("rate_" + safe + ".png");
  }
  g.close();
  runGnuplot(dir + "/plots.gp", dir + "/plots.log", "adit sweep");
  return pngs;
}

std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {  // three bytes -> four characters
    const std::uint32_t v = (static_cast<std::uint32_t>(static_cast<unsigned char>(in[i])) << 16) |
                            (static_cast<std::uint32_t>(static_cast<unsigned char>(in[i + 1])) << 8) |
                            static_cast<unsigned char>(in[i + 2]);
    for (int k = 18; k >= 0; k -= 6) out.push_back(t[(v >> k) & 0x3F]);
  }
  if (i < in.size()) {  // one or two bytes left: pad
    std::uint32_t v = static_cast<std::uint32_t>(static_cast<unsigned char>(in[i])) << 16;
    if (i + 1 < in.size()) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(in[i + 1])) << 8;
    out.push_back(t[(v >> 18) & 0x3F]);
    out.push_back(t[(v >> 12) & 0x3F]);
    out.push_back(i + 1 < in.size() ? t[(v >> 6) & 0x3F] : '=');
    out.push_back('=');
  }
  return out;
}

void writeHtml(const std::string& dir, const json& s, const std::vector<std::string>& pngs) {
  std::ostringstream h;
  auto esc = [](const std::string& x) {
    std::string o;
    for (char c : x) o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
    return o;
  };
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
  for (const std::string& p : pngs) {
    std::ifstream in(dir + "/" + p, std::ios::binary);
    if (!in) continue;
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    h << "<h2>" << esc(p) << "</h2><img alt='" << esc(p) << "' src='data:image/png;base64," << base64(bytes) << "'>";
  }
  h << "</body></html>\n";
  std::ofstream(dir + "/report.html") << h.str();
}

void writeOutputs(const std::string& dir, const json& meta, const std::vector<json>& lines, const std::string& sprt,
                  bool plots) {
  const json s = sweepSummary(meta, lines, sprt);
  std::ofstream(dir + "/summary.json") << s.dump(2) << "\n";
  std::vector<std::string> pngs;
  if (plots) pngs = writePlots(dir, s, lines);
  writeHtml(dir, s, pngs);
  printSummary(s);
  std::printf("  summary: %s/summary.json, report: %s/report.html\n", dir.c_str(), dir.c_str());
}

int sweepCommand(const std::vector<std::string>& args) {
  const Options o = parseOptions(args);
  const ScenarioDef def = loadScenario(o.scenario, o.sets, o.seed);  // bad input stops here
  checkTableMetrics(def);
  const std::string out = !o.out.empty() ? o.out
                          : o.shards > 1 ? "runs/sweep-" + def.name + "/shard-" + std::to_string(o.shard)
                                         : "runs/sweep-" + def.name;
  std::error_code ec;
  fs::create_directories(out + "/runs", ec);
  if (ec) throw InputError("--out " + out + ": cannot create the directory: " + ec.message());
  json meta = {{"scenario", def.name}, {"file", fs::absolute(o.scenario).string()},
               {"base_seed", o.seed},  {"runs", o.runs},
               {"shard", o.shard},     {"shards", o.shards},
               {"sets", json::array()}};
  for (const auto& [k, v] : o.sets) meta["sets"].push_back(k + "=" + v);
  const std::string meta_path = out + "/sweep.json";
  if (fs::exists(meta_path)) {  // resuming: it must be the same sweep
    json old;
    try {
      old = json::parse(std::ifstream(meta_path));
    } catch (const std::exception&) {
      throw InputError(meta_path + ": unreadable; remove the folder or choose another --out");
    }
    for (const char* k : {"file", "base_seed", "runs", "shard", "shards", "sets"})
      if (old[k] != meta[k])
        throw InputError(out + " holds another sweep (" + std::string(k) + " was " + old[k].dump() + ", now " +
                         meta[k].dump() + "); choose another --out to start afresh");
  } else {
    std::ofstream(meta_path) << meta.dump(2) << "\n";
  }
  const std::string lines_path = out + "/runs.jsonl";
  std::vector<json> lines = readLines(lines_path);
  if (fs::exists(lines_path)) {  // resuming: keep the whole lines only, so appends start clean
    const std::string tmp = lines_path + ".tmp";
    {
      std::ofstream t(tmp);
      for (const json& l : lines) t << l.dump() << "\n";
    }
    fs::rename(tmp, lines_path);
  }
  std::set<int> done;
  for (const json& l : lines) done.insert(l["index"].get<int>());
  const std::string self = selfExecutable();
  std::vector<Job> jobs;
  std::vector<int> index_of;
  for (int i = o.shard; i < o.runs; i += o.shards) {
    if (done.count(i)) continue;
    const std::uint64_t s = sweepRunSeed(o.seed, i);
    const std::string dir = out + "/runs/" + std::to_string(i);
    fs::create_directories(dir, ec);
    Job j;
    j.argv = {self, "run", o.scenario, "--seed", std::to_string(s), "--quiet", "--out", dir};
    for (const auto& [k, v] : o.sets) j.argv.insert(j.argv.end(), {"--set", k + "=" + v});
    j.log_path = dir + "/adit.log";
    j.timeout_s = o.timeout_s;
    jobs.push_back(j);
    index_of.push_back(i);
  }
  const int mine = (o.runs - o.shard + o.shards - 1) / o.shards;
  std::printf("adit sweep: %s, runs %d of %d%s, %zu to do (%zu recorded), %d at a time -> %s\n", def.name.c_str(), mine,
              o.runs,
              o.shards > 1 ? (" (shard " + std::to_string(o.shard) + "/" + std::to_string(o.shards) + ")").c_str() : "",
              jobs.size(), done.size(), o.jobs, out.c_str());
  std::fflush(stdout);
  std::string sprt_decision;
  auto sprtNow = [&]() {
    int k = 0, n = 0;
    for (const json& l : lines)
      if (l["near_miss"].is_boolean()) ++n, k += l["near_miss"].get<bool>();
    return o.test.decide(k, n);
  };
  int recorded = 0;
  const bool complete = runJobs(
      jobs, o.jobs,
      [&](std::size_t j, const JobResult& r) {
        if (r.interrupted || !r.started) return;  // not run: a resumed sweep does it
        const int i = index_of[j];
        const std::string dir = out + "/runs/" + std::to_string(i);
        std::string replay =
            "adit run " + shellQuote(o.scenario) + " --seed " + std::to_string(sweepRunSeed(o.seed, i));
        for (const auto& [k, v] : o.sets) replay += " --set " + shellQuote(k + "=" + v);
        const json line = runLine(i, sweepRunSeed(o.seed, i), dir, r, replay);
        appendLine(lines_path, line);
        lines.push_back(line);
        ++recorded;
        std::printf("[%zu/%d] run %-5d %-7s sep %-8s %s\n", done.size() + recorded, mine, i,
                    line["status"].get<std::string>().c_str(),
                    line["min_separation_m"].is_number() ? fmt(line["min_separation_m"].get<double>()).c_str() : "-",
                    line["success"].get<bool>() ? "" : line.value("reason", "").c_str());
        std::fflush(stdout);
      },
      [&]() { return o.sprt && sprtNow() != "continue"; });
  std::sort(lines.begin(), lines.end(), [](const json& a, const json& b) { return a["index"] < b["index"]; });
  if (o.sprt) sprt_decision = sprtNow() + " (p0 " + fmt(o.test.p0, 4) + ", p1 " + fmt(o.test.p1, 4) + ")";
  writeOutputs(out, meta, lines, sprt_decision, o.plots);
  if (!complete) {
    std::printf("adit sweep: interrupted with %zu runs recorded; run the same command again to resume\n", lines.size());
    return 130;
  }
  return 0;
}

int mergeCommand(const std::vector<std::string>& a) {
  const Flags f(a, {"--out"}, {"--no-plots"});
  const std::vector<std::string>& dirs = f.positional();
  const std::string out = f.text("--out");
  const bool plots = !f.has("--no-plots");
  if (dirs.empty() || out.empty()) throw InputError("merge: usage: adit merge SHARD_DIR... --out DIR");
  json meta;
  std::map<int, json> by_index;
  std::set<int> shards_seen;
  int shards = 0;
  for (const std::string& d : dirs) {
    json m;
    try {
      m = json::parse(std::ifstream(d + "/sweep.json"));
    } catch (const std::exception&) {
      throw InputError(d + ": no sweep here (no readable sweep.json)");
    }
    if (meta.is_null()) {
      meta = m;
      shards = m.value("shards", 1);
    } else {
      for (const char* k : {"file", "base_seed", "runs", "sets", "shards"})
        if (m[k] != meta[k])
          throw InputError(d + ": a different sweep (" + std::string(k) + " " + m[k].dump() + " vs " + meta[k].dump() +
                           ")");
    }
    if (!shards_seen.insert(m.value("shard", 0)).second)
      throw InputError(d + ": shard " + std::to_string(m.value("shard", 0)) + " given twice");
    for (json& l : readLines(d + "/runs.jsonl")) by_index.emplace(l["index"].get<int>(), std::move(l));
  }
  meta["shard"] = 0;
  meta["shards"] = 1;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw InputError("--out " + out + ": cannot create the directory: " + ec.message());
  std::vector<json> lines;
  std::ofstream jl(out + "/runs.jsonl");
  for (auto& [i, l] : by_index) {
    jl << l.dump() << "\n";
    lines.push_back(l);
  }
  jl.close();
  std::ofstream(out + "/sweep.json") << meta.dump(2) << "\n";
  std::printf("adit merge: %zu shards of %d, %zu runs\n", shards_seen.size(), shards, lines.size());
  if (static_cast<int>(shards_seen.size()) < shards)
    std::printf("adit merge: warning: only %zu of %d shards given\n", shards_seen.size(), shards);
  writeOutputs(out, meta, lines, "", plots);
  return 0;
}

}  // namespace adit
