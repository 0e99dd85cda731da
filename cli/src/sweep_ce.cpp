// adit sweep --method ce: cross-entropy adaptive importance sampling, as a sequence of plain
// sweeps (stage-0, stage-1, ... in the output folder), each drawing from the proposal the
// stage before it fitted (its proposal.json). A stage is a synchronisation point; within one
// the runs are a plain sweep's (jobs, resume, replay). See docs/sweeps.md.
#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>
#include <thread>
#include <chrono>

#include <nlohmann/json.hpp>

#include "autonomy/seed_tree.hpp"
#include "cli/cross_entropy.hpp"
#include "cli/local_search.hpp"
#include "cli/plot.hpp"
#include "cli/workers.hpp"
#include "engine/errors.hpp"
#include "sim/durable.hpp"
#include "sweep_stage.hpp"

namespace adit {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A stage's proposal file: written when new; when resuming, what the earlier stages give now must
// be the same text, or they are not what this folder holds.
std::string writeProposal(const std::string& dir, const std::string& name, const Proposal& p) {
  const std::string path = fs::absolute(dir + "/" + name).lexically_normal().string();
  const std::string text = proposalToJson(p).dump(2) + "\n";
  if (const std::optional<std::string> old = readWholeFile(path)) {
    if (*old != text)
      throw InputError(path + " differs from the proposal made now from the earlier stages: their runs changed; " +
                       "remove the folder or choose another --out");
    return path;
  }
  writeFileAtomic(path, text);
  return path;
}

// OUT/NAME (ce.json, plan.json for falsify): the settings the stages were made with. A resume with
// others is refused, naming the first that differs (the stage folders check the rest:
// scenario files, build, seeds).
void checkPlan(const std::string& out, const char* name, const json& now) {
  const std::string path = out + "/" + name;
  if (const std::optional<std::string> text = readWholeFile(path)) {
    json old;
    try {
      old = json::parse(*text);
    } catch (const json::exception&) {
      throw InputError(path + ": not JSON; remove the folder or choose another --out");
    }
    for (auto it = now.begin(); it != now.end(); ++it)
      if (!old.contains(it.key()) || old.at(it.key()) != it.value())
        throw InputError(out + " holds stages made with " + it.key() + " " +
                         (old.contains(it.key()) ? old.at(it.key()).dump() : "unset") + ", now " + it.value().dump() +
                         ": run it with the same settings to resume, or choose another --out");
    return;
  }
  writeFileAtomic(path, now.dump(2) + "\n");
}

// The folder a shard's runs of a stage go to: the stage's own, or its shard-I when sharded.
std::string shardDir(const std::string& stage_dir, const SweepOptions& o) {
  return o.shards > 1 ? stage_dir + "/shard-" + std::to_string(o.shard) : stage_dir;
}

// Every shard's runs of the stage once each shard has recorded its share (a stage is a
// synchronisation point): polls the shard folders of the others, which other processes (a
// Slurm array's tasks) fill. nullopt when no shard recorded anything for `patience_s`: the
// caller stops, and the same command resumes once the others ran.
std::optional<std::vector<SweepLine>> gatherShards(const std::string& dir, const SweepIdentity& mine,
                                                   double patience_s) {
  std::size_t last_total = 0;
  double idle_s = 0.0, quiet_s = 0.0;
  const double poll_s = 1.0;
  for (;;) {
    std::vector<SweepLine> all;
    std::string waiting;
    for (int j = 0; j < mine.shards; ++j) {
      const std::string sd = dir + "/shard-" + std::to_string(j);
      SweepIdentity want = mine;
      want.shard = j;
      const std::optional<SweepIdentity> id = readIdentity(sd);
      if (!id) {
        waiting += " " + std::to_string(j) + " (not started)";
        continue;
      }
      want.requireSame(*id, sd);
      const RunsFile f = readRuns(sd + "/runs.jsonl", *id);  // read only: the shard owns its file
      if (static_cast<int>(f.lines.size()) < id->planned())
        waiting += " " + std::to_string(j) + " (" + std::to_string(f.lines.size()) + " of " +
                   std::to_string(id->planned()) + ")";
      all.insert(all.end(), f.lines.begin(), f.lines.end());
    }
    if (waiting.empty()) {
      std::sort(all.begin(), all.end(), [](const SweepLine& a, const SweepLine& b) { return a.index < b.index; });
      return all;
    }
    if (all.size() != last_total) last_total = all.size(), idle_s = 0.0;
    if (idle_s >= patience_s) {
      std::printf("adit sweep --method ce: shards%s recorded nothing for %.0f s; run them (they resume), then this "
                  "command again\n",
                  waiting.c_str(), patience_s);
      return std::nullopt;
    }
    if (quiet_s <= 0.0) {
      std::printf("%s: waiting for shards%s\n", dir.c_str(), waiting.c_str());
      std::fflush(stdout);
      quiet_s = 60.0;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(poll_s));
    idle_s += poll_s, quiet_s -= poll_s;
  }
}

// What a stage's runs draw from, as its line says.
std::string drawnFrom(const std::vector<std::string>& files) {
  if (files.empty()) return " from the scenario's distributions";
  if (files.size() == 1) return " from " + files[0];
  std::string s = " from " + std::to_string(files.size()) + " proposals in turn:";
  for (const std::string& f : files) s += " " + (f.empty() ? std::string("the scenario's distributions,") : f + ",");
  s.pop_back();
  return s;
}

// Stage k in OUT/stage-k: a plain sweep of `runs` runs with the stage's own seeds, run i drawn
// from slots[i % size] (written as the stage's proposal.json, or proposal-J.json for several;
// an empty proposal is the scenario's distributions, as stage 0's). Sharded, this process runs
// its share in OUT/stage-k/shard-I and then gathers the others'; result.complete is false when
// they did not come.
StageResult runStage(const SweepOptions& o, const ScenarioDef& def, const std::string& out, int k, int runs,
                     const std::vector<Proposal>& slots, bool last) {
  SweepOptions so = o;
  so.seed = stageSeed(o.seed, k);  // each stage its own draws
  so.runs = runs;
  const std::string dir = out + "/stage-" + std::to_string(k), mine = shardDir(dir, o);
  makeFolder(mine + "/runs", "--out");
  so.proposals.clear();
  for (std::size_t j = 0; j < slots.size(); ++j)
    so.proposals.push_back(slots[j].draws.empty() ? ""
                           : writeProposal(dir, slots.size() == 1 ? "proposal.json"
                                                                  : "proposal-" + std::to_string(j) + ".json",
                                           slots[j]));
  if (std::all_of(so.proposals.begin(), so.proposals.end(), [](const std::string& f) { return f.empty(); }))
    so.proposals.clear();  // nothing steered (stage 0, or a scenario that draws nothing)
  std::printf("stage %d%s: %d runs%s%s\n", k, last ? " (final)" : "", runs, drawnFrom(so.proposals).c_str(),
              o.shards > 1 ? (", shard " + std::to_string(o.shard) + "/" + std::to_string(o.shards)).c_str() : "");
  StageResult st;
  {
    const FolderLock stage_lock(mine, "adit: a stage");
    st = runSweepStage(so, def, mine, {});
  }
  if (o.shards == 1 || !st.complete || st.not_recorded > 0) return st;
  std::optional<std::vector<SweepLine>> all = gatherShards(dir, st.id, o.timeout_s);
  if (!all) {
    st.complete = false;
    return st;
  }
  st.lines = std::move(*all);
  return st;
}

// A stage's entry in summary.json: its number, runs and runs in the event.
json stageCounts(int k, const StageResult& st, const RareEvent& e) {
  int hits = 0;
  for (const SweepLine& l : st.lines) hits += inEvent(e, l);
  return {{"stage", k}, {"runs", st.lines.size()}, {"in_event", hits}};
}

json stageJson(int k, const StageResult& st, const RareEvent& e, double level, const Proposal& drawn_from) {
  json j = stageCounts(k, st, e);
  j["level"] = std::isfinite(level) ? json(level) : json(nullptr);
  j["proposal"] = proposalToJson(drawn_from);
  return j;
}

json estimateJson(const IsEstimate& r) {
  return {{"p", r.p},
          {"se", r.se},
          {"ci95", {r.lo, r.hi}},
          {"runs", r.runs},
          {"in_event", r.hits},
          {"ess", r.ess},
          {"max_weight_share", r.max_share},
          {"plain_runs_for_same_error", r.plain_runs_for_same_error},
          {"warning", r.warning.empty() ? json(nullptr) : json(r.warning)}};
}

// The final stage's runs in the event, nearest first, with their replay commands.
json failuresJson(const std::vector<SweepLine>& lines, const RareEvent& e) {
  std::vector<const SweepLine*> hits;
  for (const SweepLine& l : lines)
    if (inEvent(e, l)) hits.push_back(&l);
  std::sort(hits.begin(), hits.end(), [&](const SweepLine* a, const SweepLine* b) {
    return eventScore(e, *a).value_or(0) < eventScore(e, *b).value_or(0);
  });
  json out = json::array();
  for (const SweepLine* l : hits) {
    const std::optional<double> s = eventScore(e, *l);
    out.push_back({{"index", l->index},
                   {"seed", l->seed},
                   {"score", s ? json(*s) : json(nullptr)},
                   {"log_weight", l->log_weight},
                   {"state_hash", l->state_hash},
                   {"replay", l->replay}});
  }
  return out;
}

// The plots of report.html (gnuplot): the estimate and its interval against the final stage's
// runs, its relative error next to plain Monte Carlo's at the same p, the event's weights.
// Returns the PNG files made.
std::vector<std::string> writePlots(const std::string& out, const json& s, const std::vector<SweepLine>& lines,
                                    const RareEvent& e) {
  std::vector<std::string> pngs;
  {
    std::ostringstream est, w;
    double sum = 0.0, sum2 = 0.0;
    const double p_final = s["estimate"]["p"].get<double>();
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const double v = inEvent(e, lines[i]) ? std::exp(lines[i].log_weight) : 0.0;
      if (v > 0) w << std::log10(v) << "\n";
      sum += v, sum2 += v * v;
      const double n = static_cast<double>(i + 1), p = sum / n;
      const double se = i > 0 ? std::sqrt(std::max(0.0, (sum2 - n * p * p) / (n - 1) / n)) : 0.0;
      const double plain = p_final > 0 ? std::sqrt((1 - p_final) / (p_final * n)) : 0.0;
      est << n << " " << p << " " << std::max(0.0, p - 1.96 * se) << " " << p + 1.96 * se << " "
          << (p > 0 ? se / p : 1.0) << " " << plain << "\n";
    }
    writeFileAtomic(out + "/ce_estimate.dat", est.str());
    writeFileAtomic(out + "/ce_weights.dat", w.str());
    std::ostringstream g;
    g << "set terminal png size 800,450 noenhanced\nset grid\n"
      << "set output '" << out << "/ce_estimate.png'\nset title 'Estimate and 95 % interval over the final stage'\n"
      << "set xlabel 'runs of the final stage'\nset ylabel 'P(" << e.text << ")'\n"
      << "plot '" << out << "/ce_estimate.dat' using 1:3:4 with filledcurves lc rgb '#c0d0f0' title '95 %', "
      << "'' using 1:2 with lines lw 2 lc rgb '#3070b0' title 'estimate'\n"
      << "set output '" << out << "/ce_error.png'\nset title 'Relative standard error against runs'\n"
      << "set logscale xy\nset ylabel 'se / p'\n"
      << "plot '" << out << "/ce_estimate.dat' using 1:5 with lines lw 2 title 'importance sampling (final stage)', "
      << "'' using 1:6 with lines lw 2 dt 2 title 'plain Monte Carlo at the same p'\nunset logscale\n"
      << "set output '" << out << "/ce_weights.png'\nset title 'Weights of the final runs in the event'\n"
      << "set xlabel 'log10 weight'\nset ylabel 'runs'\nbinwidth = 0.1\nbin(x) = binwidth * floor(x / binwidth)\n"
      << "set style fill solid 0.6\nplot '" << out << "/ce_weights.dat' using (bin($1) + binwidth / 2):(1.0) "
      << "smooth frequency with boxes title 'runs' lc rgb '#3070b0'\n";
    writeFileAtomic(out + "/ce_plots.gp", g.str());
    if (runGnuplot(out + "/ce_plots.gp", out + "/ce_plots.log", "adit sweep --method ce"))
      pngs = {"ce_estimate.png", "ce_error.png", "ce_weights.png"};
  }
  return pngs;
}

// report.html: the estimate, the stages, the runs in the event with their replays, the plots.
void writeReport(const std::string& out, const json& s, const std::vector<SweepLine>& lines, const RareEvent& e,
                 bool plots) {
  const std::vector<std::string> pngs =
      plots && haveGnuplot("adit sweep --method ce") ? writePlots(out, s, lines, e) : std::vector<std::string>{};
  const json& r = s["estimate"];
  std::ostringstream h;
  h << "<!doctype html><html><head><meta charset='utf-8'><title>adit sweep --method ce: "
    << htmlEscape(s["scenario"].get<std::string>())
    << "</title><style>body{font-family:sans-serif;margin:2em;max-width:70em}td,th{padding:.2em .8em;text-align:left}"
       "code{background:#eee}</style></head><body>";
  h << "<h1>P(" << htmlEscape(e.text) << ") in " << htmlEscape(s["scenario"].get<std::string>()) << "</h1>";
  h << "<p>Cross-entropy importance sampling: <b>" << threeFigures(r["p"].get<double>()) << "</b> (95 % "
    << threeFigures(r["ci95"][0].get<double>()) << " .. " << threeFigures(r["ci95"][1].get<double>()) << "), "
    << r["in_event"] << " of " << r["runs"] << " final runs in the event, effective sample size "
    << threeFigures(r["ess"].get<double>()) << "; " << s["total_runs"]
    << " runs in all. Plain Monte Carlo would need about " << threeFigures(r["plain_runs_for_same_error"].get<double>())
    << " runs for the same standard error.</p>";
  if (!r["warning"].is_null()) h << "<p><b>Warning:</b> " << htmlEscape(r["warning"].get<std::string>()) << "</p>";
  h << "<h2>Stages</h2><table><tr><th>stage</th><th>runs</th><th>in the event</th><th>level</th>"
       "<th>drawn from</th></tr>";
  for (const json& st : s["stages"])
    h << "<tr><td>" << st["stage"] << "</td><td>" << st["runs"] << "</td><td>" << st["in_event"] << "</td><td>"
      << (st["level"].is_null() ? "-" : threeFigures(st["level"].get<double>())) << "</td><td><code>"
      << htmlEscape(st["proposal"]["draws"].empty() ? "the scenario's distributions" : st["proposal"]["draws"].dump())
      << "</code></td></tr>";
  h << "</table><h2>Runs in the event (nearest first)</h2><table><tr><th>run</th><th>score</th><th>log weight</th>"
       "<th>replay</th></tr>";
  int shown = 0;
  for (const json& f : s["failures"]) {
    if (++shown > 10) break;
    h << "<tr><td>" << f["index"] << "</td><td>"
      << (f["score"].is_null() ? "-" : threeFigures(f["score"].get<double>())) << "</td><td>"
      << threeFigures(f["log_weight"].get<double>()) << "</td><td><code>" << htmlEscape(f["replay"].get<std::string>())
      << "</code></td></tr>";
  }
  h << "</table>";
  for (const std::string& p : pngs) h << "<h2>" << htmlEscape(p) << "</h2>" << embeddedPng(out + "/" + p, p);
  h << "</body></html>\n";
  writeFileAtomic(out + "/report.html", h.str());
}

}  // namespace

int crossEntropySweep(const SweepOptions& o, const ScenarioDef& def) {
  if (def.conditioned)
    throw InputError(def.file + ": --method ce needs the density of every draw, and a require() conditions the draw " +
                     "on an event whose probability adit does not know; write the condition into the distributions");
  RareEvent event = parseEvent(o.event, def);
  if (event.fails) event.threshold = 0.0, event.or_equal = true;  // the levels move the robustness to 0
  const std::string out = !o.out.empty() ? o.out : "runs/ce-" + def.name;
  makeFolder(out, "--out");
  // One process per folder; the shards of a sharded one share it, each locking its own.
  std::optional<FolderLock> lock;
  if (o.shards == 1) lock.emplace(out, "adit sweep --method ce");
  checkPlan(out, "ce.json",
            {{"scenario", fs::absolute(o.scenario).lexically_normal().string()},
             {"event", event.text},
             {"seed", o.seed},
             {"runs_per_stage", o.runs},
             {"final_runs", o.final_runs},
             {"stages", o.stages},
             {"rho", o.rho}});
  CeSettings settings;
  settings.rho = o.rho;
  CrossEntropy ce(event, settings, o.stages);
  std::printf("adit sweep --method ce: %s, event %s, %d runs a stage (rho %.3g), at most %d stages, %d final runs\n",
              def.name.c_str(), event.text.c_str(), o.runs, o.rho, o.stages, o.final_runs);
  json stages = json::array();
  int total_runs = 0;
  for (;;) {
    const int k = ce.stage();
    const bool last = ce.finalStage();
    if (last && !ce.reachedEvent())
      std::printf(
          "adit sweep --method ce: warning: no stage's level reached the event; the final stage samples "
          "from the last proposal anyway (more --stages or runs per stage)\n");
    const StageResult st = runStage(o, def, out, k, last ? o.final_runs : o.runs, {ce.proposal()}, last);
    total_runs += static_cast<int>(st.lines.size());
    if (const int rc = stageExit(st); rc != 0) return rc;
    const Proposal drawn_from = ce.proposal();
    const double level = ce.record(st.lines);
    stages.push_back(stageJson(k, st, event, level, drawn_from));
    std::printf("stage %d: level %s (event below %s)\n", k, threeFigures(level).c_str(),
                threeFigures(event.threshold).c_str());
    if (!last) continue;
    const IsEstimate r = estimate(st.lines, event);
    json summary = {{"method", "ce"},
                    {"scenario", def.name},
                    {"event", event.text},
                    {"rho", o.rho},
                    {"runs_per_stage", o.runs},
                    {"total_runs", total_runs},
                    {"reached_event", ce.reachedEvent()},
                    {"stages", stages},
                    {"estimate", estimateJson(r)},
                    {"failures", failuresJson(st.lines, event)}};
    if (o.shard == 0) {  // every shard has the same answer; one writes it
      writeFileAtomic(out + "/summary.json", summary.dump(2) + "\n");
      writeReport(out, summary, st.lines, event, o.plots);
    }
    std::printf(
        "adit sweep --method ce: P(%s) = %s (95 %% %s .. %s), %d of %d final runs in the event, ESS %.1f; "
        "%d runs in all; plain Monte Carlo would need about %s runs for the same error\n",
        event.text.c_str(), threeFigures(r.p).c_str(), threeFigures(r.lo).c_str(), threeFigures(r.hi).c_str(), r.hits,
        r.runs, r.ess, total_runs, threeFigures(r.plain_runs_for_same_error).c_str());
    if (!r.warning.empty()) std::printf("adit sweep --method ce: warning: %s\n", r.warning.c_str());
    std::printf("  summary: %s/summary.json, report: %s/report.html\n", out.c_str(), out.c_str());
    return 0;
  }
}

namespace {

// A run of a falsification, by when it was drawn: the stage, then the index.
struct Found {
  int stage = 0, runs_before = 0;  // runs_before: runs of the earlier stages and of this one before it
  const SweepLine* line = nullptr;
  double score = 0.0;
};

json foundJson(const Found& f) {
  return {{"stage", f.stage},        {"index", f.line->index},          {"seed", f.line->seed},
          {"score", f.score},        {"after_runs", f.runs_before + 1}, {"state_hash", f.line->state_hash},
          {"replay", f.line->replay}};
}

// The slots a falsification stage drew from, with the run each kernel was centred on.
json slotsJson(const std::vector<Proposal>& slots, const std::vector<std::optional<std::pair<int, int>>>& centres) {
  json out = json::array();
  for (std::size_t j = 0; j < slots.size(); ++j) {
    json around = nullptr;
    if (j < centres.size() && centres[j]) around = {{"stage", centres[j]->first}, {"index", centres[j]->second}};
    out.push_back({{"proposal", proposalToJson(slots[j])}, {"around", around}});
  }
  return out;
}

}  // namespace

// Best-first local search (cli/local_search.hpp): stages until a run is in the event or the
// budget is spent. --random draws every stage from the scenario's own distributions with the
// same seeds: random search at the same budget.
int falsify(const SweepOptions& o, const ScenarioDef& def) {
  if (def.conditioned && !o.random)
    throw InputError(def.file + ": adit falsify steers the scenario's draws, and a require() conditions them on an " +
                     "event adit cannot steer around; write the condition into the distributions (or use --random)");
  RareEvent event = parseEvent(o.event, def);
  if (event.fails) event.threshold = 0.0, event.or_equal = true;
  const std::string out = !o.out.empty() ? o.out : "runs/falsify-" + def.name + (o.random ? "-random" : "");
  makeFolder(out, "--out");
  std::optional<FolderLock> lock;  // sharded: each shard locks its own folders
  if (o.shards == 1) lock.emplace(out, "adit falsify");
  checkPlan(out, "plan.json",
            {{"scenario", fs::absolute(o.scenario).lexically_normal().string()},
             {"event", event.text},
             {"seed", o.seed},
             {"runs_per_stage", o.runs},
             {"budget", o.budget},
             {"random", o.random},
             {"search", o.random ? "random" : "local"}});
  LocalSearch search(event, LocalSearchDef{});
  std::printf("adit falsify: %s, event %s, %d runs a stage, budget %d%s\n", def.name.c_str(), event.text.c_str(),
              o.runs, o.budget, o.random ? ", random search" : "");
  std::deque<StageResult> done;  // the lines stay where they are as stages are added
  json best_by_runs = json::array(), stages = json::array();
  std::optional<Found> worst, first;
  int used = 0;
  while (used < o.budget && !first) {
    const int k = search.stage(), runs = std::min(o.runs, o.budget - used);
    const std::vector<Proposal> slots = o.random ? std::vector<Proposal>{Proposal{}} : search.plan(runs);
    done.push_back(runStage(o, def, out, k, runs, slots, false));
    const StageResult& st = done.back();
    if (const int rc = stageExit(st); rc != 0) return rc;
    for (const SweepLine& l : st.lines) {
      const std::optional<double> sc = eventScore(event, l);
      const Found f{k, used + l.index, &l, sc.value_or(std::numeric_limits<double>::infinity())};
      if (sc && (!worst || *sc < worst->score)) worst = f;
      if (inEvent(event, l) && (!first || f.runs_before < first->runs_before)) first = f;
      if (worst) best_by_runs.push_back({f.runs_before + 1, worst->score});
    }
    used += static_cast<int>(st.lines.size());
    json stage = stageCounts(k, st, event);
    stage["slots"] = slotsJson(slots, search.centres());  // --random plans nothing: no centres
    stages.push_back(stage);
    search.record(st.lines);
    std::printf("stage %d: best score %s after %d runs\n", k, worst ? threeFigures(worst->score).c_str() : "-", used);
  }
  json summary = {{"method", o.random ? "random" : "local search"},
                  {"scenario", def.name},
                  {"event", event.text},
                  {"budget", o.budget},
                  {"runs", used},
                  {"found", first.has_value()},
                  {"first_in_event", first ? foundJson(*first) : json(nullptr)},
                  {"worst", worst ? foundJson(*worst) : json(nullptr)},
                  {"best_by_runs", best_by_runs},
                  {"stages", stages}};
  if (o.shard == 0) writeFileAtomic(out + "/summary.json", summary.dump(2) + "\n");  // the shards agree
  if (first)
    std::printf("adit falsify: found %s after %d runs (score %s):\n  %s\n", event.text.c_str(), first->runs_before + 1,
                threeFigures(first->score).c_str(), first->line->replay.c_str());
  else
    std::printf("adit falsify: no run in the event within %d runs; the worst scored %s:\n  %s\n", used,
                worst ? threeFigures(worst->score).c_str() : "-", worst ? worst->line->replay.c_str() : "-");
  std::printf("  summary: %s/summary.json\n", out.c_str());
  return first ? 1 : 0;
}

}  // namespace adit
