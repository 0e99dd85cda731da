#pragma once
// What `adit sweep` and its sampling methods share (private to the CLI): the options, and one
// plain sweep of a folder, recorded and resumable, whose runs may draw from a proposal.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "cli/sweep_record.hpp"
#include "cli/stats.hpp"
#include "scripting/scenario_def.hpp"

namespace adit {

struct SweepOptions {
  std::string scenario;
  int runs = 100;
  std::uint64_t seed = 1;
  int jobs = 1;
  std::string out;
  double timeout_s = 3600.0;
  int shard = 0, shards = 1;
  bool shard_given = false;  // by --shard or a Slurm array
  bool sprt = false;
  Sprt test;
  bool plots = true;
  bool ros = false;  // --ros: a ROS stack flies every run (ADIT_ROS_LAUNCH starts one per run)
  Overrides sets;
  // --method ce
  std::string method = "plain";
  std::string event;
  int stages = 8;      // at most, the final one included
  int final_runs = 0;  // 0: --runs
  double rho = 0.1;
  // The runs' --proposal files (absolute): run i draws from proposals[i % size], "" the scenario's
  // own distributions; none: every run from the scenario's own.
  std::vector<std::string> proposals;
  // adit falsify
  int budget = 200;     // runs in all
  bool random = false;  // --random: every stage from the scenario's own distributions
};

struct StageResult {
  SweepIdentity id;
  std::vector<SweepLine> lines;  // sorted by index
  bool complete = true;          // false: interrupted
  int not_recorded = 0;          // runs the environment made fail (redone on resume)
};

// The runs of o.runs with o.seed (and o.proposal) in folder out, resumed from what it holds;
// the caller has made out/runs and holds out's FolderLock. stop: asked after each recorded
// run with the lines so far; true stops launching.
StageResult runSweepStage(const SweepOptions& o, const ScenarioDef& def, const std::string& out,
                          const std::function<bool(const std::vector<SweepLine>&)>& stop);

// How a sweep that did not finish ends: 130 when interrupted (printed), 4 when runs could not
// be recorded; 0 otherwise.
int stageExit(const StageResult& st);

// --method ce and adit falsify (cli/src/sweep_ce.cpp).
int crossEntropySweep(const SweepOptions& o, const ScenarioDef& def);
int falsify(const SweepOptions& o, const ScenarioDef& def);

}  // namespace adit
