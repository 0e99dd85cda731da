// `adit sweep` and `adit merge`: the commands. What is kept on disk is sweep_record's, the
// summary sweep_summary's.
#include "cli/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include <unistd.h>  // environ

#include "cli/flags.hpp"
#include "cli/plot.hpp"
#include "cli/stats.hpp"
#include "cli/sweep_record.hpp"
#include "cli/sweep_summary.hpp"
#include "sweep_stage.hpp"
#include "cli/workers.hpp"
#include "engine/errors.hpp"
#include "engine/state_hash.hpp"
#include "scripting/scenario_def.hpp"
#include "scripting/table_reader.hpp"
#include "sim/durable.hpp"
#include "sim/report.hpp"

namespace adit {
namespace fs = std::filesystem;

namespace {

std::string fmt(double v, int digits = 3) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

using Options = SweepOptions;

// --ros with the ADIT_ROS_* settings every run inherits, sorted: part of the experiment.
std::string rosFlownBy() {
  std::vector<std::string> vars;
  for (char** e = environ; *e != nullptr; ++e)
    if (std::strncmp(*e, "ADIT_ROS_", 9) == 0) vars.emplace_back(*e);
  std::sort(vars.begin(), vars.end());
  std::string s = "ros";
  for (std::size_t i = 0; i < vars.size(); ++i) s += (i == 0 ? " " : "; ") + vars[i];
  return s;
}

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

// --shard I/N, or a Slurm job array's variables (an array shards by itself).
void shardOf(const Flags& f, Options& o) {
  o.shard_given = f.has("--shard");
  if (o.shard_given) {
    parseShard(f.text("--shard"), o.shard, o.shards);
    return;
  }
  const char* task = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  if (task == nullptr || count == nullptr || *task == '\0' || *count == '\0') return;
  const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
  const int base =
      min != nullptr && *min != '\0' ? static_cast<int>(parseWhole("SLURM_ARRAY_TASK_MIN", min, 100000)) : 0;
  o.shards = static_cast<int>(parseWhole("SLURM_ARRAY_TASK_COUNT", count, 100000));
  o.shard = static_cast<int>(parseWhole("SLURM_ARRAY_TASK_ID", task, 100000)) - base;
  if (o.shards < 1 || o.shard < 0 || o.shard >= o.shards)
    throw InputError("SLURM_ARRAY_TASK_ID/COUNT: task " + std::string(task) + " of " + count + " is not a shard");
}

// --rho: the elite share of a stage.
double parseRho(const Flags& f, double fallback) {
  if (!f.has("--rho")) return fallback;
  const std::string v = f.text("--rho");
  char* end = nullptr;
  const double rho = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !(rho > 0.0) || !(rho < 1.0))
    throw InputError("--rho " + v + ": expected the elite share of a stage, 0 < rho < 1 (e.g. " + fmt(fallback, 1) +
                     ")");
  return rho;
}

Options parseOptions(const std::vector<std::string>& a) {
  const Flags f(a,
                {"--runs", "--seed", "--jobs", "--out", "--timeout", "--shard", "--sprt", "--set", "--method",
                 "--event", "--stages", "--final-runs", "--rho"},
                {"--no-plots", "--ros"});
  if (f.positional().size() > 1)
    throw InputError("unexpected argument '" + f.positional()[1] + "' (one scenario per sweep)");
  Options o;
  o.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (!f.positional().empty()) o.scenario = f.positional().front();
  o.runs = static_cast<int>(f.count("--runs", 100, 1, 10'000'000));
  o.seed = f.seed();
  o.jobs = static_cast<int>(f.count("--jobs", static_cast<std::uint64_t>(o.jobs), 1, 4096));
  o.out = f.text("--out");
  o.timeout_s = f.seconds("--timeout", o.timeout_s);
  shardOf(f, o);
  o.sprt = f.has("--sprt");
  if (o.sprt) o.test = parseSprt(f.text("--sprt"));
  o.sets = f.sets();
  o.plots = !f.has("--no-plots");
  o.ros = f.has("--ros");
  if (o.scenario.empty()) throw InputError("sweep: no scenario file given");
  o.method = f.has("--method") ? f.text("--method") : "plain";
  if (o.method != "plain" && o.method != "ce")
    throw InputError("--method " + o.method +
                     ": expected plain (Monte Carlo) or ce (cross-entropy importance sampling)");
  for (const char* k : {"--event", "--stages", "--final-runs", "--rho"})
    if (f.has(k) && o.method != "ce") throw InputError(std::string(k) + " is for --method ce");
  if (o.method == "ce") {
    if (!f.has("--event"))
      throw InputError("--method ce needs the rare event: --event \"separation < 0.5\" (or clearance < X, expect[N])");
    o.event = f.text("--event");
    o.stages = static_cast<int>(f.count("--stages", 8, 2, 100));
    o.final_runs = static_cast<int>(f.count("--final-runs", static_cast<std::uint64_t>(o.runs), 1, 10'000'000));
    o.rho = parseRho(f, o.rho);
    if (o.sprt) throw InputError("--sprt tests a plain sweep's near-miss rate; it does not combine with --method ce");
  }
  return o;
}

// The last non-empty line of a run's log: what it said before it ended.
std::string lastLogLine(const std::string& path) {
  std::string last;
  try {
    const std::optional<std::string> log = readWholeFile(path);
    if (!log) return last;
    std::size_t at = 0;
    while (at < log->size()) {
      const std::size_t nl = std::min(log->find('\n', at), log->size());
      if (nl > at) last = log->substr(at, nl - at);
      at = nl + 1;
    }
  } catch (const IoError&) {}
  return last;
}

// A finished job as a line of runs.jsonl; nullopt when the environment, not the run, made it
// fail (it could not start, it was stopped by the sweep, it could not write its files): such
// a run is redone on resume and never counted. why says what happened.
std::optional<SweepLine> runLine(int index, std::uint64_t seed, const std::string& dir, const JobResult& r,
                                 const std::string& replay, const std::string& sweep_id, std::string& why) {
  if (!r.started) {
    why = r.spawn_error.empty() ? "not started" : r.spawn_error;
    return std::nullopt;
  }
  if (r.interrupted) {
    why = "stopped by the sweep";
    return std::nullopt;
  }
  if (r.exit_code == kExitIo) {
    why = "could not write its files: " + lastLogLine(dir + "/adit.log");
    return std::nullopt;
  }
  SweepLine line;
  line.index = index;
  line.seed = seed;
  line.sweep = sweep_id;
  line.wall_s = r.wall_s;
  line.exit_code = r.exit_code;
  line.replay = replay;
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
  line.status = ran ? (r.exit_code == 0 ? "pass" : "fail") : r.timed_out ? "timeout" : r.signal ? "crash" : "error";
  line.success = line.status == "pass";
  if (rep) {
    for (const auto& [k, v] : rep->parameters) line.parameters[k] = v;
    line.log_weight = rep->sampling.log_weight;
    line.draws = rep->sampling.draws;
  }
  if (ran) {
    const RunMetrics& m = rep->metrics;
    line.collision = m.collisions > 0;
    line.min_separation_m = m.min_separation_to_people_m;
    line.min_clearance_m = m.min_clearance_m;
    for (const ExpectationResult& e : rep->expectations) line.expectations.push_back({e.name, e.passed, e.robustness});
    line.near_miss_m = rep->near_miss_m;
    line.near_miss = line.min_separation_m && *line.min_separation_m < rep->near_miss_m;
    line.state_hash = hashHex(rep->state_hash);
    const std::string failed = failedExpectations(*rep);
    line.reason = line.success || failed.empty() ? rep->end_reason : failed;
    return line;
  }
  line.reason = r.timed_out ? "exceeded the time limit"
                : r.signal  ? "killed by signal " + std::to_string(r.signal) + " (" + strsignal(r.signal) + ")"
                            : "exit " + std::to_string(r.exit_code);
  const std::string last = unreadable.empty() ? lastLogLine(dir + "/adit.log") : unreadable;
  if (!last.empty() && !r.timed_out) line.reason += ": " + last;
  return line;
}

// The proposal file run `index` draws from: "" for the scenario's own distributions.
const std::string& runProposal(const Options& o, int index) {
  static const std::string none;
  return o.proposals.empty() ? none : o.proposals[static_cast<std::size_t>(index) % o.proposals.size()];
}

std::string replayCommand(const SweepIdentity& id, const Options& o, int index) {
  std::string replay = "adit run " + shellQuote(id.file) + " --seed " + std::to_string(sweepRunSeed(o.seed, index));
  for (const auto& [k, v] : o.sets) replay += " --set " + shellQuote(k + "=" + v);
  if (o.ros) replay += " --ros";  // with the ADIT_ROS_* settings of sweep.json's flown_by
  if (const std::string& q = runProposal(o, index); !q.empty()) replay += " --proposal " + shellQuote(q);
  return replay;
}

// The folder of a sweep, locked, with its sweep.json: written when new, checked when
// resuming (the same scenario files, build, seeds and sharding).
SweepIdentity openSweepFolder(const std::string& out, const SweepIdentity& now) {
  if (const std::optional<SweepIdentity> old = readIdentity(out)) {
    now.requireSame(*old, out);
    return *old;
  }
  writeFileAtomic(out + "/sweep.json", nlohmann::json(now).dump(2) + "\n");
  return now;
}

// What is on record, checked; garbage (a line cut short by a kill) is reported and the file
// rewritten without it before anything is appended. The rewrite keeps the old file whole
// when it cannot be done (a full disk).
std::vector<SweepLine> recordedRuns(const std::string& path, const SweepIdentity& id) {
  RunsFile f = readRuns(path, id);
  for (const std::string& d : f.dropped) std::printf("adit sweep: left out %s\n", d.c_str());
  if (f.needs_rewrite) writeFileAtomic(path, runsText(f.lines));
  return f.lines;
}

// The runs this shard has still to do, as jobs (their folders cleared of any earlier run).
void plan(const Options& o, const SweepIdentity& id, const std::string& out, const std::set<int>& done,
          std::vector<Job>& jobs, std::vector<int>& index_of) {
  const std::string self = selfExecutable();
  for (int i = o.shard; i < o.runs; i += o.shards) {
    if (done.count(i)) continue;
    const std::string dir = out + "/runs/" + std::to_string(i);
    makeFolder(dir, "--out");
    clearRunFiles(dir);
    Job j;
    j.argv = {self, "run", id.file, "--seed", std::to_string(sweepRunSeed(o.seed, i)), "--quiet", "--out", dir};
    if (o.ros) j.argv.push_back("--ros");
    if (const std::string& q = runProposal(o, i); !q.empty()) j.argv.insert(j.argv.end(), {"--proposal", q});
    for (const auto& [k, v] : o.sets) j.argv.insert(j.argv.end(), {"--set", k + "=" + v});
    j.log_path = dir + "/adit.log";
    j.timeout_s = o.timeout_s;
    jobs.push_back(j);
    index_of.push_back(i);
  }
}

}  // namespace

StageResult runSweepStage(const Options& o, const ScenarioDef& def, const std::string& out,
                          const std::function<bool(const std::vector<SweepLine>&)>& stop) {
  SweepIdentity now = SweepIdentity::of(def, o.scenario, o.seed, o.runs, o.shard, o.shards, o.sets);
  if (o.ros) now.flown_by = rosFlownBy();
  for (const std::string& q : o.proposals)
    if (!q.empty()) now.addInput(q);
  StageResult st;
  st.id = openSweepFolder(out, now);
  const SweepIdentity& id = st.id;
  const std::string sweep_id = id.id(), lines_path = out + "/runs.jsonl";
  std::vector<SweepLine>& lines = st.lines;
  lines = recordedRuns(lines_path, id);
  std::set<int> done;
  for (const SweepLine& l : lines) done.insert(l.index);
  std::vector<Job> jobs;
  std::vector<int> index_of;
  plan(o, id, out, done, jobs, index_of);
  const int mine = id.planned();
  std::printf("adit sweep: %s, runs %d of %d%s, %zu to do (%zu recorded), %d at a time -> %s\n", def.name.c_str(), mine,
              o.runs,
              o.shards > 1 ? (" (shard " + std::to_string(o.shard) + "/" + std::to_string(o.shards) + ")").c_str() : "",
              jobs.size(), done.size(), o.jobs, out.c_str());
  std::fflush(stdout);
  int recorded = 0;
  st.complete = runJobs(
      jobs, o.jobs,
      [&](std::size_t j, const JobResult& r) {
        const int i = index_of[j];
        std::string why;
        const std::optional<SweepLine> line = runLine(i, sweepRunSeed(o.seed, i), out + "/runs/" + std::to_string(i), r,
                                                      replayCommand(id, o, i), sweep_id, why);
        if (!line) {
          if (r.started || !r.spawn_error.empty()) {
            ++st.not_recorded;
            std::printf("run %-5d not recorded (%s): a resumed sweep redoes it\n", i, why.c_str());
          }
          return;
        }
        appendDurable(lines_path, nlohmann::json(*line).dump() + "\n");  // an IoError ends the sweep
        lines.push_back(*line);
        ++recorded;
        std::printf("[%zu/%d] run %-5d %-7s sep %-8s %s\n", done.size() + recorded, mine, i, line->status.c_str(),
                    line->min_separation_m ? fmt(*line->min_separation_m).c_str() : "-",
                    line->success ? "" : line->reason.c_str());
        std::fflush(stdout);
      },
      [&]() { return stop && stop(lines); });
  std::sort(lines.begin(), lines.end(), [](const SweepLine& a, const SweepLine& b) { return a.index < b.index; });
  return st;
}

int stageExit(const StageResult& st) {
  if (!st.complete) {
    std::printf("adit sweep: interrupted with %zu runs recorded; run the same command again to resume\n",
                st.lines.size());
    return 130;
  }
  if (st.not_recorded > 0) {
    std::fprintf(stderr,
                 "adit: I/O error: %d runs could not be recorded (see above); free the cause and run the same command "
                 "again to redo them\n",
                 st.not_recorded);
    return kExitIo;
  }
  return 0;
}

int sweepCommand(const std::vector<std::string>& args) {
  const Options o = parseOptions(args);
  const ScenarioDef def = loadScenario(o.scenario, o.sets, o.seed);  // bad input stops here
  checkTableMetrics(def);
  if (o.method == "ce") return crossEntropySweep(o, def);
  const std::string out = !o.out.empty() ? o.out
                          : o.shards > 1 ? "runs/sweep-" + def.name + "/shard-" + std::to_string(o.shard)
                                         : "runs/sweep-" + def.name;
  makeFolder(out + "/runs", "--out");
  const FolderLock lock(out, "adit sweep");
  auto sprtNow = [&](const std::vector<SweepLine>& lines) {
    int k = 0, n = 0;
    for (const SweepLine& l : lines)
      if (l.near_miss) ++n, k += *l.near_miss;
    return o.test.decide(k, n);
  };
  const StageResult st = runSweepStage(
      o, def, out, [&](const std::vector<SweepLine>& lines) { return o.sprt && sprtNow(lines) != "continue"; });
  std::string sprt_decision;
  if (o.sprt) sprt_decision = sprtNow(st.lines) + " (p0 " + fmt(o.test.p0, 4) + ", p1 " + fmt(o.test.p1, 4) + ")";
  writeSweepOutputs(out, st.id, st.lines, sprt_decision, o.plots);
  return stageExit(st);
}

int falsifyCommand(const std::vector<std::string>& a) {
  const Flags f(a,
                {"--event", "--budget", "--runs", "--seed", "--jobs", "--out", "--timeout", "--set", "--shard"},
                {"--random"});
  if (f.positional().empty()) throw InputError("falsify: no scenario file given");
  if (f.positional().size() > 1)
    throw InputError("unexpected argument '" + f.positional()[1] + "' (one scenario per falsification)");
  Options o;
  o.scenario = f.positional().front();
  o.method = "falsify";
  if (!f.has("--event"))
    throw InputError("falsify needs what to look for: --event \"separation < 0.5\" (or clearance < X, expect[N])");
  o.event = f.text("--event");
  o.budget = static_cast<int>(f.count("--budget", 200, 1, 10'000'000));
  o.runs = static_cast<int>(f.count("--runs", 20, 2, 10'000'000));
  o.seed = f.seed();
  o.jobs = static_cast<int>(f.count("--jobs", std::max(1u, std::thread::hardware_concurrency()), 1, 4096));
  o.out = f.text("--out");
  o.timeout_s = f.seconds("--timeout", o.timeout_s);
  o.sets = f.sets();
  o.random = f.has("--random");
  shardOf(f, o);
  const ScenarioDef def = loadScenario(o.scenario, o.sets, o.seed);
  checkTableMetrics(def);
  return falsify(o, def);
}

namespace {

// Refuses a merge --out that is one of the shards, or holds a sweep other than this merge.
void checkMergeOut(const std::string& out, const std::vector<std::string>& dirs, const SweepIdentity& merged) {
  std::error_code ec;
  for (const std::string& d : dirs)
    if (fs::equivalent(out, d, ec))
      throw InputError("--out " + out + " is one of the shards given (" + d + "); merge into a folder of its own");
  if (const std::optional<SweepIdentity> old = readIdentity(out)) {
    if (old->shards != 1)
      throw InputError("--out " + out + " holds a shard of a sweep; merge into a folder of its own");
    merged.requireSame(*old, "--out " + out);
  } else if (fs::exists(out + "/runs.jsonl")) {
    throw InputError("--out " + out + " holds a runs.jsonl but no sweep.json; merge into a folder of its own");
  }
}

// The indices of a shard that no line records, as "1, 3, 5" (at most ten shown).
std::string missingIndices(const SweepIdentity& id, const std::set<int>& have, int& count) {
  std::string s;
  count = 0;
  for (int i = id.shard; i < id.runs; i += id.shards)
    if (!have.count(i) && ++count <= 10) s += (s.empty() ? "" : ", ") + std::to_string(i);
  if (count > 10) s += ", ...";
  return s;
}

}  // namespace

int mergeCommand(const std::vector<std::string>& a) {
  const Flags f(a, {"--out"}, {"--no-plots"});
  const std::vector<std::string>& dirs = f.positional();
  const std::string out = f.text("--out");
  const bool plots = !f.has("--no-plots");
  if (dirs.empty() || out.empty()) throw InputError("merge: usage: adit merge SHARD_DIR... --out DIR");
  std::optional<SweepIdentity> first;
  std::map<int, SweepLine> by_index;
  std::map<int, std::string> shard_dir;
  int missing_total = 0;
  for (const std::string& d : dirs) {
    const std::optional<SweepIdentity> id = readIdentity(d);
    if (!id) throw InputError(d + ": no sweep here (no sweep.json)");
    if (!first)
      first = *id;
    else
      id->requireSame(*first, d, false);
    if (!shard_dir.emplace(id->shard, d).second)
      throw InputError(d + ": shard " + std::to_string(id->shard) + " given twice (also " + shard_dir[id->shard] + ")");
    const RunsFile runs = readRuns(d + "/runs.jsonl", *id);
    for (const std::string& dropped : runs.dropped) std::printf("adit merge: left out %s\n", dropped.c_str());
    std::set<int> have;
    for (const SweepLine& l : runs.lines) have.insert(l.index), by_index.emplace(l.index, l);
    int missing = 0;
    const std::string which = missingIndices(*id, have, missing);
    if (missing > 0)
      std::printf("adit merge: warning: %s (shard %d/%d) lacks %d of its %d runs: %s\n", d.c_str(), id->shard,
                  id->shards, missing, id->planned(), which.c_str());
    missing_total += missing;
  }
  SweepIdentity merged = *first;
  merged.shard = 0;
  merged.shards = 1;
  makeFolder(out, "--out");
  const FolderLock lock(out, "adit merge");
  checkMergeOut(out, dirs, merged);
  std::vector<SweepLine> lines;
  for (auto& [i, l] : by_index) lines.push_back(l);
  writeFileAtomic(out + "/runs.jsonl", runsText(lines));
  writeFileAtomic(out + "/sweep.json", nlohmann::json(merged).dump(2) + "\n");
  std::printf("adit merge: %zu shards of %d, %zu runs of %d\n", shard_dir.size(), first->shards, lines.size(),
              first->runs);
  if (static_cast<int>(shard_dir.size()) < first->shards)
    std::printf("adit merge: warning: only %zu of %d shards given\n", shard_dir.size(), first->shards);
  else if (missing_total > 0)
    std::printf("adit merge: warning: %d runs not recorded in any shard\n", missing_total);
  writeSweepOutputs(out, merged, lines, "", plots);
  return 0;
}

}  // namespace adit
