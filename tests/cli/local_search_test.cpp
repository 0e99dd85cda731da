// adit falsify's best-first local search without the simulator: on the rare offset of
// scenarios/rare/walker_offset.lua (tests/support/rare_offset_model.hpp), and on a noisy score
// like the sweep scenario's, where most low scores are chance and a narrow band of values makes
// the event likely.
#include <gtest/gtest.h>

#include <cmath>

#include "autonomy/seed_tree.hpp"
#include "cli/cross_entropy.hpp"
#include "cli/local_search.hpp"
#include "engine/rng.hpp"
#include "../support/rare_offset_model.hpp"

using namespace adit;

namespace {

SweepLine withDraw(DistKind kind, double coord, int n = 0, std::vector<double> nominal = {}) {
  SweepLine l;
  DrawRecord d;
  d.path = "x", d.kind = kind, d.coord = coord, d.n = n, d.nominal = std::move(nominal);
  l.draws.push_back(d);
  return l;
}

// The noisy model: two uniform draws; the score is 1.5 m with 0.3 m of noise of its own, and
// 1.0 m less in a band, u1 in [0.4, 0.5) and u2 in [0.6, 0.8) (2 % of the runs). Of the runs
// below 1.0 m, seven in ten come from outside the band, by chance.
struct NoisyModel {
  static constexpr double kBandLo = 0.40, kBandHi = 0.50, kBand2Lo = 0.6, kBand2Hi = 0.8;
  static SweepLine run(const Proposal& q, std::uint64_t seed, int index) {
    SweepLine l;
    l.index = index;
    double u1 = 0, u2 = 0;
    Rng ra = Rng::stream(seed, std::uint64_t{1}), rb = Rng::stream(seed, std::uint64_t{2});
    Rng noise = Rng::stream(seed, std::uint64_t{3});
    l.draws.push_back(drawValue(ra, adit::test::uniformDist(0, 1), adit::test::findDraw(q, "a"), "a", u1));
    l.draws.push_back(drawValue(rb, adit::test::uniformDist(0, 1), adit::test::findDraw(q, "b"), "b", u2));
    l.collision = false;
    l.min_separation_m = 1.5 + 0.3 * noise.normal() - (u1 >= kBandLo && u1 < kBandHi && u2 >= kBand2Lo && u2 < kBand2Hi ? 1.0 : 0.0);
    return l;
  }
};

// Runs until the first in the event (at most `budget`), `per_stage` a stage, from base seed
// `seed`: by the local search, or with `random` every run from the scenario's distributions.
template <class Run>
int runsToFirst(const std::string& event, Run run, std::uint64_t seed, int per_stage, int budget, bool random,
                const LocalSearchDef& d = {}) {
  ScenarioDef def;
  const RareEvent e = parseEvent(event, def);
  LocalSearch search(e, d);
  int used = 0;
  while (used < budget) {
    const int n = std::min(per_stage, budget - used);
    const std::vector<Proposal> slots = random ? std::vector<Proposal>{Proposal{}} : search.plan(n);
    std::vector<SweepLine> lines;
    for (int i = 0; i < n; ++i) {
      const std::uint64_t s = childSeed(childSeed(seed, static_cast<std::uint64_t>(search.stage())), i);
      lines.push_back(run(slots[static_cast<std::size_t>(i) % slots.size()], s, i));
      if (inEvent(e, lines.back())) return used + i + 1;
    }
    used += n;
    search.record(lines);
  }
  return budget + 1;
}

}  // namespace

TEST(LocalSearch, TheKernelCentresOnTheRunAndKeepsTheSupport) {
  const LocalSearchDef d;
  const ProposalDist u = kernelAround(withDraw(DistKind::Uniform, 0.3), d).draws.at("x");
  const double mean = u.alpha / (u.alpha + u.beta);
  const double sd = std::sqrt(mean * (1 - mean) / (u.alpha + u.beta + 1));
  EXPECT_NEAR(mean, 0.3, 1e-12);
  EXPECT_NEAR(sd, d.width_u, 1e-12);
  const ProposalDist edge = kernelAround(withDraw(DistKind::Uniform, 0.0), d).draws.at("x");
  EXPECT_GT(edge.alpha, 0.0);  // a run at the end of the range: still a Beta, near it
  EXPECT_LT(edge.alpha / (edge.alpha + edge.beta), 0.05);
  const ProposalDist z = kernelAround(withDraw(DistKind::Normal, -1.7), d).draws.at("x");
  EXPECT_EQ(z.mean, -1.7);
  EXPECT_EQ(z.sd, d.width_z);
  // A choice the scenario cannot make keeps no probability; the others share what is left.
  const ProposalDist c = kernelAround(withDraw(DistKind::Choice, 2, 4, {0.5, 0.0, 0.25, 0.25}), d).draws.at("x");
  ASSERT_EQ(c.p.size(), 4u);
  EXPECT_DOUBLE_EQ(c.p[2], 0.7);
  EXPECT_DOUBLE_EQ(c.p[1], 0.0);
  EXPECT_DOUBLE_EQ(c.p[0], 0.3 * 0.5 / 0.75);
  EXPECT_DOUBLE_EQ(c.p[3], 0.3 * 0.25 / 0.75);
  const ProposalDist i = kernelAround(withDraw(DistKind::Integer, 0, 3), d).draws.at("x");
  EXPECT_DOUBLE_EQ(i.p[0], 0.7);
  EXPECT_DOUBLE_EQ(i.p[1], 0.15);
  EXPECT_TRUE(kernelAround(withDraw(DistKind::Integer, 5, 5000), d).draws.empty());
  // A kernel is a proposal every draw accepts: its values stay in the declared range.
  Rng r = Rng::stream(7, std::uint64_t{1});
  for (int k = 0; k < 1000; ++k) {
    double v = 0;
    drawValue(r, adit::test::uniformDist(2, 4), &edge, "x", v);
    ASSERT_GE(v, 2.0);
    ASSERT_LT(v, 4.0);
  }
}

TEST(LocalSearch, EachStageExploresInOneSlotAndCentresTheOthersOnTheBestRunsNotYetUsed) {
  ScenarioDef def;
  LocalSearchDef d;
  d.runs_per_centre = 5;
  LocalSearch s(parseEvent("separation < 0.5", def), d);
  EXPECT_EQ(s.plan(15).size(), 1u);  // stage 0: the scenario's distributions
  std::vector<SweepLine> lines;
  for (int i = 0; i < 15; ++i) {
    lines.push_back(withDraw(DistKind::Uniform, i / 15.0));
    lines.back().index = i, lines.back().collision = false, lines.back().min_separation_m = 2.0 - 0.1 * (i % 5);
  }
  s.record(lines);
  const std::vector<Proposal> slots = s.plan(15);
  ASSERT_EQ(slots.size(), 3u);
  EXPECT_TRUE(slots[0].draws.empty());
  // Runs 4 and 9 score 1.6, the lowest; the earlier index first.
  ASSERT_TRUE(s.centres()[1] && s.centres()[2]);
  EXPECT_EQ(s.centres()[1]->second, 4);
  EXPECT_EQ(s.centres()[2]->second, 9);
  s.record({});
  s.plan(15);
  EXPECT_EQ(s.centres()[1]->second, 14);  // 4 and 9 were used
  EXPECT_EQ(s.centres()[2]->second, 3);
  EXPECT_EQ(s.plan(4).size(), 2u);  // a short stage still has a kernel
  LocalSearch one(parseEvent("separation < 0.5", def), LocalSearchDef{});
  one.record(lines);
  EXPECT_EQ(one.plan(15).size(), 2u);  // by default, one kernel a stage of up to 44 runs
  EXPECT_EQ(one.plan(45).size(), 3u);
}

TEST(LocalSearch, FindsTheRareOffsetInFarFewerRunsThanRandomSearch) {
  double total = 0;
  int found = 0;
  const auto run = [](const Proposal& q, std::uint64_t seed, int index) {
    return adit::test::modelRun(q, index, Rng::stream(seed, std::uint64_t{1}), Rng::stream(seed, std::uint64_t{2}));
  };
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const int n = runsToFirst("separation < 0.5", run, seed, 15, 400, false);
    found += n <= 400;
    total += n;
  }
  EXPECT_EQ(found, 20);
  EXPECT_LT(total / 20, 1.0 / adit::test::kTrue / 5) << total / 20;  // random search: 1,125 on average
}

namespace {

// Mean runs to the first in the event over 400 base seeds, 15 runs a stage: (local search,
// random search with the same seeds).
std::pair<double, double> noisyMeans(const std::string& event, int budget) {
  double local = 0, random = 0;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    local += runsToFirst(event, NoisyModel::run, seed, 15, budget, false);
    random += runsToFirst(event, NoisyModel::run, seed, 15, budget, true);
  }
  return {local / 400, random / 400};
}

}  // namespace

TEST(LocalSearch, OnANoisyScoreItFindsARareEventInFarFewerRunsThanRandomSearch) {
  // Below 0.05 m: one run in 750, and one in 15 within the band.
  const auto [local, random] = noisyMeans("separation < 0.05", 3000);
  EXPECT_GT(random, 600.0);
  EXPECT_LT(local, random / 4) << "local " << local << ", random " << random;
}

TEST(LocalSearch, WhereTheEventIsLikelyInTheBandItIsNoWorseThanRandomSearch) {
  // Below 0.6 m: 1.4 %, but nearly two runs in three within the band, so the first run there
  // is likely in the event already and there is little to gain; half of each stage explores.
  const auto [local, random] = noisyMeans("separation < 0.6", 1000);
  EXPECT_GT(random, 55.0);
  EXPECT_LT(local, 1.1 * random) << "local " << local << ", random " << random;
}
