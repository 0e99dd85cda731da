// adit sweep --method ce: cross-entropy adaptive importance sampling, as a sequence of plain
// sweeps (stage-0, stage-1, ... in the output folder), each drawing from the proposal the
// stage before it fitted (its proposal.json). A stage is a synchronisation point; within one
// the runs are a plain sweep's (jobs, resume, replay). See docs/sweeps.md.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "autonomy/seed_tree.hpp"
#include "cli/cross_entropy.hpp"
#include "cli/workers.hpp"
#include "engine/errors.hpp"
#include "sim/durable.hpp"
#include "sweep_stage.hpp"

namespace adit {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string sci(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

// The stage's proposal file: written when new; when resuming, the refit must give the same
// text, or the earlier stages are not what this folder holds.
std::string writeProposal(const std::string& dir, const Proposal& p) {
  const std::string path = fs::absolute(dir + "/proposal.json").lexically_normal().string();
  const std::string text = proposalToJson(p).dump(2) + "\n";
  if (const std::optional<std::string> old = readWholeFile(path)) {
    if (*old != text)
      throw InputError(path + " differs from the proposal refitted from the stage before it: that stage's runs " +
                       "changed; remove the folder or choose another --out");
    return path;
  }
  writeFileAtomic(path, text);
  return path;
}

// ce.json: the settings the stages were made with. A resume with others is refused, naming
// the first that differs (the stage folders check the rest: scenario files, build, seeds).
void checkPlan(const std::string& out, const json& now) {
  const std::string path = out + "/ce.json";
  if (const std::optional<std::string> text = readWholeFile(path)) {
    json old;
    try {
      old = json::parse(*text);
    } catch (const json::exception&) {
      throw InputError(path + ": not JSON; remove the folder or choose another --out");
    }
    for (auto it = now.begin(); it != now.end(); ++it)
      if (!old.contains(it.key()) || old.at(it.key()) != it.value())
        throw InputError(out + " holds a cross-entropy sweep with " + it.key() + " " +
                         (old.contains(it.key()) ? old.at(it.key()).dump() : "unset") + ", now " + it.value().dump() +
                         ": run it with the same settings to resume, or choose another --out");
    return;
  }
  writeFileAtomic(path, now.dump(2) + "\n");
}

json stageJson(int k, const StageResult& st, const RareEvent& e, double level, const Proposal& drawn_from) {
  int hits = 0;
  for (const SweepLine& l : st.lines) hits += inEvent(e, l);
  return {{"stage", k},
          {"runs", st.lines.size()},
          {"in_event", hits},
          {"level", std::isfinite(level) ? json(level) : json(nullptr)},
          {"proposal", proposalToJson(drawn_from)}};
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

}  // namespace

int crossEntropySweep(const SweepOptions& o, const ScenarioDef& def) {
  if (def.conditioned)
    throw InputError(def.file + ": --method ce needs the density of every draw, and a require() conditions the draw " +
                     "on an event whose probability adit does not know; write the condition into the distributions");
  RareEvent event = parseEvent(o.event, def);
  if (event.fails) event.threshold = 0.0, event.or_equal = true;  // the levels move the robustness to 0
  const std::string out = !o.out.empty() ? o.out : "runs/ce-" + def.name;
  makeFolder(out, "--out");
  const FolderLock lock(out, "adit sweep --method ce");
  checkPlan(out, {{"scenario", fs::absolute(o.scenario).lexically_normal().string()},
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
      std::printf("adit sweep --method ce: warning: no stage's level reached the event; the final stage samples "
                  "from the last proposal anyway (more --stages or runs per stage)\n");
    SweepOptions so = o;
    so.seed = childSeed(o.seed, static_cast<std::uint64_t>(k));  // each stage its own draws
    so.runs = last ? o.final_runs : o.runs;
    const std::string dir = out + "/stage-" + std::to_string(k);
    makeFolder(dir + "/runs", "--out");
    const FolderLock stage_lock(dir, "adit sweep --method ce");
    so.proposal = k == 0 ? "" : writeProposal(dir, ce.proposal());
    std::printf("stage %d%s: %d runs%s\n", k, last ? " (final)" : "", so.runs,
                k == 0 ? " from the scenario's distributions" : (" from " + so.proposal).c_str());
    const StageResult st = runSweepStage(so, def, dir, {});
    total_runs += static_cast<int>(st.lines.size());
    if (const int rc = stageExit(st); rc != 0) return rc;
    const Proposal drawn_from = ce.proposal();
    const double level = ce.record(st.lines);
    stages.push_back(stageJson(k, st, event, level, drawn_from));
    std::printf("stage %d: level %s (event below %s)\n", k, sci(level).c_str(), sci(event.threshold).c_str());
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
    writeFileAtomic(out + "/summary.json", summary.dump(2) + "\n");
    std::printf("adit sweep --method ce: P(%s) = %s (95 %% %s .. %s), %d of %d final runs in the event, ESS %.1f; "
                "%d runs in all; plain Monte Carlo would need about %s runs for the same error\n",
                event.text.c_str(), sci(r.p).c_str(), sci(r.lo).c_str(), sci(r.hi).c_str(), r.hits, r.runs, r.ess,
                total_runs, sci(r.plain_runs_for_same_error).c_str());
    if (!r.warning.empty()) std::printf("adit sweep --method ce: warning: %s\n", r.warning.c_str());
    std::printf("  summary: %s/summary.json\n", out.c_str());
    return 0;
  }
}

}  // namespace adit
