#include "cli/matrix.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "cli/flags.hpp"
#include "cli/plot.hpp"
#include "cli/workers.hpp"
#include "sim/durable.hpp"
#include "engine/errors.hpp"
#include "sim/report.hpp"
#include "scripting/table_reader.hpp"

namespace adit {
namespace fs = std::filesystem;
namespace {

std::string xmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t')
          o += ' ';
        else
          o += c;
    }
  }
  return o;
}

// A folder name for a combination: only [A-Za-z0-9._=-], the rest as '_'.
std::string folderName(const std::string& label) {
  std::string o = label.empty() ? "default" : label;
  for (char& c : o)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '=' || c == '-')) c = '_';
  return o;
}

struct Case {
  std::string scenario_file, scenario_name, label, out_dir;
  Combination combo;
  std::uint64_t seed = 1;
  // filled when it finishes
  std::string status = "not run";  // pass, fail, error, timeout, crash, interrupted
  std::string message, details;
  double wall_s = 0.0;
};

void readOutcome(Case& c, const JobResult& r) {
  c.wall_s = r.wall_s;
  if (r.interrupted || !r.started) {
    c.status = "interrupted";
    c.message = "stopped by Ctrl-C";
    return;
  }
  if (r.timed_out) {
    c.status = "timeout";
    c.message = "exceeded the time limit";
    return;
  }
  if (r.signal != 0) {
    c.status = "crash";
    c.message = std::string("killed by signal ") + std::to_string(r.signal) + " (" + strsignal(r.signal) + ")";
    return;
  }
  std::optional<RunReport> rep;
  std::string unreadable;
  if (fs::exists(fs::path(c.out_dir) / "report.json")) {
    try {
      rep = readReport((fs::path(c.out_dir) / "report.json").string());
    } catch (const ReportError& e) {
      unreadable = e.what();
    }
  }
  if ((r.exit_code == 0 || r.exit_code == 1) && unreadable.empty()) {
    c.status = r.exit_code == 0 ? "pass" : "fail";
    if (rep) {
      for (const ExpectationResult& e : rep->expectations)
        if (!e.passed) c.details += e.name + ": expected " + e.expected + "; got " + e.actual + "\n";
      c.message = failedExpectations(*rep);
      if (c.status == "fail" && c.message.empty()) c.message = rep->end_reason;
    }
    return;
  }
  if (!unreadable.empty()) {
    c.status = "error";
    c.message = unreadable;
    return;
  }
  c.status = "error";
  c.message = "exit " + std::to_string(r.exit_code);
  std::ifstream log(fs::path(c.out_dir) / "adit.log");
  std::string line, last;
  while (std::getline(log, line))
    if (!line.empty()) last = line;
  if (!last.empty()) c.message += ": " + last;
}

void writeJUnit(const std::string& path, const std::vector<Case>& cases) {
  std::map<std::string, std::vector<const Case*>> by_scenario;
  for (const Case& c : cases) by_scenario[c.scenario_name].push_back(&c);
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"adit matrix\">\n";
  for (const auto& [name, list] : by_scenario) {
    int failures = 0, errors = 0, skipped = 0;
    double time = 0;
    for (const Case* c : list) {
      failures += c->status == "fail";
      errors += c->status == "error" || c->status == "timeout" || c->status == "crash";
      skipped += c->status == "interrupted" || c->status == "not run";
      time += c->wall_s;
    }
    x << "  <testsuite name=\"" << xmlEscape(name) << "\" tests=\"" << list.size() << "\" failures=\"" << failures
      << "\" errors=\"" << errors << "\" skipped=\"" << skipped << "\" time=\"" << time << "\">\n";
    for (const Case* c : list) {
      x << "    <testcase classname=\"adit." << xmlEscape(name) << "\" name=\"" << xmlEscape(name)
        << (c->label.empty() ? "" : "[" + xmlEscape(c->label) + "]") << "\" time=\"" << c->wall_s << "\">\n";
      const std::string report = "report: " + c->out_dir + "/report.json";
      if (c->status == "fail")
        x << "      <failure message=\"" << xmlEscape(c->message) << "\">" << xmlEscape(c->details + report)
          << "</failure>\n";
      else if (c->status == "error" || c->status == "timeout" || c->status == "crash")
        x << "      <error message=\"" << xmlEscape(c->status + ": " + c->message) << "\">"
          << xmlEscape("log: " + c->out_dir + "/adit.log\n" + report) << "</error>\n";
      else if (c->status != "pass")
        x << "      <skipped message=\"" << xmlEscape(c->message) << "\"/>\n";
      x << "      <system-out>" << xmlEscape(report) << "</system-out>\n    </testcase>\n";
    }
    x << "  </testsuite>\n";
  }
  x << "</testsuites>\n";
  writeFileAtomic(path, x.str());
}

struct ScenarioInfo {              // what the summary of one scenario's combinations needs
  std::vector<std::string> table;  // metric paths to tabulate
  std::string view;                // plot view
};

// The table of matrix { table = {...} }: printed, and written as table.csv and table.md
// beside the combinations' folders.
void writeTable(const std::string& dir, const std::string& name, const ScenarioInfo& info,
                const std::vector<const Case*>& list, bool seed_column) {
  std::vector<std::string> axes;
  for (const auto& [k, v] : list.front()->combo) axes.push_back(k);
  std::vector<std::string> head = axes;
  if (seed_column) head.push_back("seed");
  head.push_back("verdict");
  for (const std::string& m : info.table) head.push_back(m);
  std::vector<std::vector<std::string>> rows;
  for (const Case* c : list) {
    std::optional<RunReport> rep;
    try {
      rep = readReport((fs::path(c->out_dir) / "report.json").string());
    } catch (const ReportError&) {  // the combination's status says why
    }
    std::vector<std::string> row;
    for (const std::string& a : axes) row.push_back(c->combo.at(a));
    if (seed_column) row.push_back(std::to_string(c->seed));
    row.push_back(c->status);
    for (const std::string& m : info.table) row.push_back(rep ? tableMetricText(*rep, m) : "-");
    rows.push_back(row);
  }
  std::vector<std::size_t> w(head.size());
  for (std::size_t i = 0; i < head.size(); ++i) {
    w[i] = head[i].size();
    for (const auto& r : rows) w[i] = std::max(w[i], r[i].size());
  }
  std::ostringstream csv, md;
  std::printf("\n%s:\n", name.c_str());
  auto line = [&](const std::vector<std::string>& r) {
    std::string p = "  ", m = "|";
    for (std::size_t i = 0; i < r.size(); ++i) {
      p += r[i] + std::string(w[i] - r[i].size() + 2, ' ');
      m += " " + r[i] + " |";
      csv << (i ? "," : "") << r[i];
    }
    std::printf("%s\n", p.c_str());
    md << m << "\n";
    csv << "\n";
  };
  line(head);
  md << "|";
  for (std::size_t i = 0; i < head.size(); ++i) md << " --- |";
  md << "\n";
  for (const auto& r : rows) line(r);
  writeFileAtomic(dir + "/table.csv", csv.str());
  writeFileAtomic(dir + "/table.md", md.str());
  std::printf("  (table: %s/table.csv, table.md)\n", dir.c_str());
}

// Every combination of every scenario at every seed, each checked to load; infos gets what
// each scenario's summary needs. With more than one seed, each label ends in seed=N.
std::vector<Case> expandCases(const std::vector<std::string>& files, const Overrides& sets,
                              const std::vector<std::uint64_t>& seeds, const std::string& out,
                              std::map<std::string, ScenarioInfo>& infos) {
  std::vector<Case> cases;
  for (const std::string& file : files) {
    const ScenarioDef def = loadScenario(file, sets, seeds.front());
    checkTableMetrics(def);
    for (const auto& [k, v] : sets)
      if (def.matrix.count(k))
        throw InputError("--set " + k + "=" + v + ": '" + k + "' is an axis of " + file +
                         "'s matrix, which sets it in every combination; leave the --set out, or run the scenario "
                         "with adit run");
    infos[def.name] = ScenarioInfo{def.matrix_table, def.plot.view};
    for (const Combination& c : expandMatrix(def)) {
      Overrides o = sets;
      for (const auto& [k, v] : c) o.emplace_back(k, v);
      for (const std::uint64_t seed : seeds) {
        loadScenario(file, o, seed);  // every combination must load
        Case k;
        k.scenario_file = file;
        k.scenario_name = def.name;
        k.combo = c;
        k.seed = seed;
        k.label = combinationLabel(c);
        if (seeds.size() > 1) k.label += (k.label.empty() ? "" : ",") + std::string("seed=") + std::to_string(seed);
        k.out_dir = (fs::path(out) / def.name / folderName(k.label)).string();
        cases.push_back(k);
      }
    }
  }
  return cases;
}

// Per scenario, the table of its metrics and, with the seeds to name (--plot), the figure;
// over several seeds, how many passed.
void writeSummaries(const std::vector<Case>& cases, const std::map<std::string, ScenarioInfo>& infos,
                    const std::string& out, const std::string& plot_seed, bool several_seeds) {
  std::map<std::string, std::vector<const Case*>> by_scenario;
  for (const Case& c : cases) by_scenario[c.scenario_name].push_back(&c);
  for (const auto& [name, list] : by_scenario) {
    const std::string dir = (fs::path(out) / name).string();
    const ScenarioInfo& info = infos.at(name);
    if (!info.table.empty()) writeTable(dir, name, info, list, several_seeds);
    if (several_seeds) {
      int pass = 0;
      for (const Case* c : list) pass += c->status == "pass";
      std::printf("%s: %d of %zu runs passed\n", name.c_str(), pass, list.size());
    }
    if (!plot_seed.empty()) {
      std::vector<PlotPanel> panels;
      for (const Case* c : list)
        panels.push_back({c->label.empty() ? name : c->label, readTrajectoryCsv(c->out_dir + "/trajectory.csv")});
      if (plotTrajectories(dir + "/trajectories.png",
                           name + (several_seeds ? ", seeds " : ", seed ") + plot_seed + ", " +
                               (info.view == "side" ? "side view" : "top view"),
                           info.view, panels, dir, "adit matrix"))
        std::printf("plot: %s/trajectories.png\n", dir.c_str());
    }
  }
}

}  // namespace

std::vector<Combination> expandMatrix(const ScenarioDef& def) {
  std::vector<Combination> out{Combination{}};
  for (const auto& [axis, values] : def.matrix) {
    std::vector<Combination> next;
    for (const Combination& c : out)
      for (const std::string& v : values) {
        Combination d = c;
        d[axis] = v;
        next.push_back(d);
      }
    out = std::move(next);
  }
  std::vector<Combination> kept;
  for (const Combination& c : out) {
    bool excluded = false;
    for (const auto& ex : def.matrix_exclude) {
      bool all = true;
      for (const auto& [k, v] : ex) all = all && c.count(k) && c.at(k) == v;
      excluded = excluded || all;
    }
    if (!excluded) kept.push_back(c);
  }
  return kept;
}

std::string combinationLabel(const Combination& c) {
  std::string s;
  for (const auto& [k, v] : c) s += (s.empty() ? "" : ",") + k + "=" + v;
  return s;
}

int matrixCommand(const std::vector<std::string>& a) {
  const Flags flags(a, {"--jobs", "--out", "--junit", "--seed", "--seeds", "--timeout", "--set"},
                    {"--plot", "--onboard-process", "--ros"});
  const std::vector<std::string>& files = flags.positional();
  const std::string out = flags.text("--out", "runs/matrix");
  std::string junit = flags.text("--junit");
  const int jobs = static_cast<int>(flags.count("--jobs", std::max(1u, std::thread::hardware_concurrency()), 1, 4096));
  if (flags.has("--seed") && flags.has("--seeds"))
    throw InputError("--seed and --seeds both say which seeds to run: give one (--seeds 1..10 runs ten)");
  const std::vector<std::uint64_t> seeds =
      flags.has("--seeds") ? flags.seedRange("--seeds", 1, 1000) : std::vector<std::uint64_t>{flags.seed()};
  const std::string seed_text = seeds.size() == 1 ? std::to_string(seeds.front())
                                                  : std::to_string(seeds.front()) + ".." + std::to_string(seeds.back());
  const double timeout_s = flags.seconds("--timeout", 3600.0);
  const Overrides& sets = flags.sets();
  const bool plot = flags.has("--plot");
  const bool onboard_process = flags.has("--onboard-process");  // every run's onboard stack in adit-onboard
  const bool ros = flags.has("--ros");  // every run's autonomy steps flown by a ROS stack (ADIT_ROS_LAUNCH)
  if (onboard_process && ros)
    throw InputError("--onboard-process and --ros each say who flies the autonomy steps: give one");
  if (files.empty()) throw InputError("matrix: no scenario file given");
  if (junit.empty()) junit = out + "/junit.xml";
  const fs::path junit_dir = fs::path(junit).parent_path();
  if (!junit_dir.empty() && !fs::is_directory(junit_dir) && fs::path(junit).parent_path() != fs::path(out))
    throw InputError("--junit " + junit + ": no folder " + junit_dir.string() + " (create it, or name one that is)");

  // Expand every scenario first: a bad scenario or combination stops before anything runs.
  std::map<std::string, ScenarioInfo> infos;
  std::vector<Case> cases = expandCases(files, sets, seeds, out, infos);
  makeFolder(out, "--out");
  const FolderLock lock(out, "adit matrix");
  const std::string self = selfExecutable();
  std::vector<Job> job_list;
  for (const Case& c : cases) {
    makeFolder(c.out_dir, "--out");
    clearRunFiles(c.out_dir);  // a table never shows an earlier matrix's metrics
    Job j;
    j.argv = {self, "run", c.scenario_file, "--seed", std::to_string(c.seed), "--quiet", "--out", c.out_dir};
    if (onboard_process) j.argv.push_back("--onboard-process");
    if (ros) j.argv.push_back("--ros");
    for (const auto& [k, v] : sets) j.argv.insert(j.argv.end(), {"--set", k + "=" + v});
    for (const auto& [k, v] : c.combo) j.argv.insert(j.argv.end(), {"--set", k + "=" + v});
    j.log_path = c.out_dir + "/adit.log";
    j.timeout_s = timeout_s;
    job_list.push_back(j);
  }
  std::printf("adit matrix: %zu combinations of %zu scenario%s, %d at a time\n", cases.size(), files.size(),
              files.size() == 1 ? "" : "s", jobs);
  std::fflush(stdout);
  int finished = 0;
  const bool complete = runJobs(job_list, jobs, [&](std::size_t i, const JobResult& r) {
    Case& c = cases[i];
    readOutcome(c, r);
    ++finished;
    if (c.status == "interrupted") return;
    std::printf("[%*d/%zu] %-5s %s%s%s  %.1f s%s%s\n", static_cast<int>(std::to_string(cases.size()).size()), finished,
                cases.size(),
                c.status == "pass"   ? "PASS"
                : c.status == "fail" ? "FAIL"
                                     : "ERROR",
                c.scenario_name.c_str(), c.label.empty() ? "" : " ", c.label.c_str(), c.wall_s,
                c.message.empty() ? "" : "  ", c.message.c_str());
    std::fflush(stdout);
    writeJUnit(junit, cases);  // up to date after every run: nothing is lost if it stops
  });
  writeJUnit(junit, cases);
  int pass = 0, fail = 0, error = 0, skipped = 0;
  for (const Case& c : cases) {
    pass += c.status == "pass";
    fail += c.status == "fail";
    error += c.status == "error" || c.status == "timeout" || c.status == "crash";
    skipped += c.status == "interrupted" || c.status == "not run";
  }
  std::printf("adit matrix: %d passed, %d failed, %d errors%s; JUnit: %s\n", pass, fail, error,
              skipped ? (", " + std::to_string(skipped) + " not run (interrupted)").c_str() : "", junit.c_str());
  writeSummaries(cases, infos, out, plot ? seed_text : "", seeds.size() > 1);
  if (!complete) return 130;
  return pass == static_cast<int>(cases.size()) ? 0 : 1;
}

}  // namespace adit
