#pragma once
// What a sweep keeps on disk and how it is read back: the sweep's identity (sweep.json) and
// one typed line per recorded run (runs.jsonl). Reading checks every line against the
// identity (its index in range and in this shard, its seed the seed of that index, its sweep
// the same sweep); conflicting duplicates are refused with both lines shown, and lines cut
// short or unreadable are reported, never dropped in silence.
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "scripting/proposal.hpp"
#include "scripting/scenario_def.hpp"

namespace adit {

// The seed of run `index` of a sweep with base seed `base`.
std::uint64_t sweepRunSeed(std::uint64_t base, int index);

// What makes two sweeps the same experiment: the scenario and every file it read (by
// digest), the adit build, the base seed, the run count, the --set values and the sharding.
struct SweepIdentity {
  std::string scenario;                       // the scenario's name
  std::string file;                           // the scenario file, absolute and normalised
  std::map<std::string, std::string> inputs;  // every file it read -> digest (hex)
  std::string build;                          // digest of the adit executable
  std::uint64_t base_seed = 1;
  int runs = 0;
  int shard = 0, shards = 1;
  std::vector<std::string> sets;  // "key=value", in the order given
  // Who flies the autonomy steps when not adit's own stack: "ros" and the ADIT_ROS_* settings
  // ("ros ADIT_ROS_LAUNCH=...; ADIT_ROS_RTF=4") for --ros; empty (and not in sweep.json) otherwise.
  std::string flown_by;

  // The identity of a sweep of def (loaded from file) with these numbers.
  static SweepIdentity of(const ScenarioDef& def, const std::string& file, std::uint64_t base_seed, int runs, int shard,
                          int shards, const Overrides& sets);
  // Adds a file the runs read besides the scenario's (a --proposal) to inputs, by digest.
  void addInput(const std::string& path);
  // The experiment, without its sharding (every shard and the merge share it), as a short
  // hex id that each line carries.
  std::string id() const;
  // Throws InputError naming the first difference ("base_seed was 5, now 6"; "scenarios/lib/
  // study.lua changed since the sweep started") when other is not this same sweep. With
  // same_shard false the shard index may differ (merging).
  void requireSame(const SweepIdentity& other, const std::string& where, bool same_shard = true) const;
  bool inShard(int index) const { return index >= 0 && index < runs && index % shards == shard; }
  int planned() const { return (runs - shard + shards - 1) / shards; }
};
void to_json(nlohmann::json& j, const SweepIdentity& s);
void from_json(const nlohmann::json& j, SweepIdentity& s);
// sweep.json of dir; nullopt when there is none; InputError when it cannot be read as one.
std::optional<SweepIdentity> readIdentity(const std::string& dir);

// An expectation of a recorded run: passed, and how far from failing (report.json's).
struct SweepScore {
  std::string name;
  bool passed = false;
  std::optional<double> robustness;
};

// One recorded run.
struct SweepLine {
  int index = 0;
  std::uint64_t seed = 0;
  std::string sweep;  // SweepIdentity::id()
  double wall_s = 0.0;
  int exit_code = -1;
  std::string status;  // pass, fail, timeout, crash, error
  bool success = false;
  std::map<std::string, nlohmann::json> parameters;
  std::optional<bool> collision, near_miss;  // known when the run completed
  std::optional<double> min_separation_m;
  std::optional<double> min_clearance_m;  // with no_collision() among the expectations
  std::vector<SweepScore> expectations;   // known when the run completed, in the scenario's order
  // report.json's sampling: log p/q of the run's draws (0 under the scenario's own
  // distributions) and each draw, for the importance-sampling estimate and fit.
  double log_weight = 0.0;
  std::vector<DrawRecord> draws;
  double near_miss_m = 1.0;
  std::string state_hash;
  std::string reason;
  std::string replay;
  bool hasOutcome() const { return collision.has_value(); }
};
void to_json(nlohmann::json& j, const SweepLine& l);
void from_json(const nlohmann::json& j, SweepLine& l);  // throws on a missing or mistyped key

// runs.jsonl read and checked against its sweep.
struct RunsFile {
  std::vector<SweepLine> lines;      // one per index, sorted by index
  std::vector<std::string> dropped;  // "line 7: cut short", one per line left out
  bool needs_rewrite = false;        // something was dropped: rewrite before appending
};
// Throws InputError for a line that belongs to another sweep, index or seed, and for two
// different lines of one index (both shown).
RunsFile readRuns(const std::string& path, const SweepIdentity& identity);
// The text of runs.jsonl holding exactly these lines.
std::string runsText(const std::vector<SweepLine>& lines);

}  // namespace adit
