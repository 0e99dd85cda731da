#pragma once
// scenarios/rare/walker_offset.lua without the simulator: the offset drawn from normal(2.0,
// 0.4), a walker speed from uniform(1.2, 1.6) that changes nothing, and the separation the twin
// measures for them, |offset| - 0.25 (to 1e-8, docs/validation.md). The event `separation <
// 0.5` is |offset| < 0.75, whose probability is kTrue. The draws go through the functions the
// scenario's sampler uses (drawValue), with either of two seedings: the model's own, or the
// seeds `adit sweep --method ce` gives each stage and run, with which the model's estimate is
// the twin's to the last digits (tests/e2e/importance_test.cpp).
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "autonomy/seed_tree.hpp"
#include "cli/cross_entropy.hpp"
#include "cli/sweep_record.hpp"
#include "engine/rng.hpp"
#include "scripting/distributions.hpp"

namespace adit::test {

// P(|offset| < 0.75) for offset ~ normal(2.0, 0.4).
inline const double kTrue = 0.5 * std::erfc(3.125 / std::sqrt(2.0)) - 0.5 * std::erfc(6.875 / std::sqrt(2.0));

inline DeclaredDist normalDist(double mean, double sd) {
  DeclaredDist d;
  d.kind = DistKind::Normal;
  d.mean = mean;
  d.sd = sd;
  return d;
}

inline DeclaredDist uniformDist(double a, double b) {
  DeclaredDist d;
  d.kind = DistKind::Uniform;
  d.a = a;
  d.b = b;
  return d;
}

inline const ProposalDist* findDraw(const Proposal& p, const std::string& path) {
  const auto it = p.draws.find(path);
  return it == p.draws.end() ? nullptr : &it->second;
}

// One run from the two draws' random streams.
inline SweepLine modelRun(const Proposal& q, int index, Rng offset_rng, Rng speed_rng) {
  SweepLine l;
  l.index = index;
  double offset = 0, speed = 0;
  l.draws.push_back(drawValue(offset_rng, normalDist(2.0, 0.4), findDraw(q, "offset"), "offset", offset));
  l.draws.push_back(
      drawValue(speed_rng, uniformDist(1.2, 1.6), findDraw(q, "walker_speed"), "walker_speed", speed));
  for (const DrawRecord& d : l.draws) l.log_weight += d.log_p - d.log_q;
  l.collision = false;
  l.min_separation_m = std::abs(offset) - 0.25;
  return l;
}

// One stage of n runs drawn from q, seeded the model's own way.
inline std::vector<SweepLine> modelStage(const Proposal& q, std::uint64_t seed, int n) {
  std::vector<SweepLine> lines;
  for (int i = 0; i < n; ++i)
    lines.push_back(modelRun(q, i, Rng::stream(childSeed(seed, static_cast<std::uint64_t>(i)), 1),
                             Rng::stream(childSeed(seed, static_cast<std::uint64_t>(i)), 2)));
  return lines;
}

// The same stage seeded as the sweep seeds it: run i of a stage whose seed is stage_seed has
// the seed sweepRunSeed(stage_seed, i), and each value comes from the run's sampler stream
// for its key path (the first draw of the load).
inline std::vector<SweepLine> sweepSeededStage(const Proposal& q, std::uint64_t stage_seed, int n) {
  std::vector<SweepLine> lines;
  for (int i = 0; i < n; ++i) {
    const std::uint64_t sampler = samplerSeed(sweepRunSeed(stage_seed, i), 0);
    lines.push_back(modelRun(q, i, valueStream(sampler, "offset"), valueStream(sampler, "walker_speed")));
  }
  return lines;
}

struct ModelOutcome {
  IsEstimate estimate;
  int runs = 0;
  bool reached = false;
};

struct ModelCe {
  int per_stage = 100, final_runs = 400;
  CeSettings settings{};
  int max_stages = 10;
  // false: the model's stage seeds childSeed(seed, 100 + k); true: the sweep's, stageSeed(seed,
  // k), with sweepSeededStage.
  bool sweep_seeds = false;
};

// A whole cross-entropy estimate from base seed `seed`.
inline ModelOutcome modelCrossEntropy(std::uint64_t seed, const ModelCe& m) {
  ScenarioDef def;
  const RareEvent e = parseEvent("separation < 0.5", def);
  CrossEntropy ce(e, m.settings, m.max_stages);
  ModelOutcome out;
  for (;;) {
    const bool last = ce.finalStage();
    const int n = last ? m.final_runs : m.per_stage;
    const std::uint64_t k = static_cast<std::uint64_t>(ce.stage());
    const std::vector<SweepLine> lines = m.sweep_seeds ? sweepSeededStage(ce.proposal(), stageSeed(seed, ce.stage()), n)
                                                       : modelStage(ce.proposal(), childSeed(seed, 100 + k), n);
    out.runs += static_cast<int>(lines.size());
    ce.record(lines);
    if (last) {
      out.estimate = estimate(lines, e);
      out.reached = ce.reachedEvent();
      return out;
    }
  }
}

}  // namespace adit::test
