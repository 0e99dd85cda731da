// The cross-entropy method on a score whose event probability is known exactly, without the
// simulator: scenarios/rare/walker_offset.lua's draws and separation (tests/support/
// rare_offset_model.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "autonomy/seed_tree.hpp"
#include "cli/cross_entropy.hpp"
#include "engine/errors.hpp"
#include "../support/rare_offset_model.hpp"

using namespace adit;

namespace {

using adit::test::findDraw;
using adit::test::kTrue;
using adit::test::modelStage;

adit::test::ModelOutcome crossEntropy(std::uint64_t seed, int per_stage, int final_runs,
                                      const CeSettings& settings = CeSettings{}) {
  adit::test::ModelCe m;
  m.per_stage = per_stage, m.final_runs = final_runs, m.settings = settings;
  return adit::test::modelCrossEntropy(seed, m);
}

}  // namespace

TEST(CrossEntropy, ItsIntervalsCoverTheKnownProbabilityWithTenTimesFewerRunsThanPlainMonteCarlo) {
  int covered = 0, runs = 0;
  double rel_err = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const adit::test::ModelOutcome o = crossEntropy(seed, 100, 400);
    EXPECT_TRUE(o.reached) << seed;
    EXPECT_TRUE(o.estimate.warning.empty()) << seed << ": " << o.estimate.warning;
    covered += o.estimate.lo <= kTrue && kTrue <= o.estimate.hi;
    runs += o.runs;
    rel_err += o.estimate.se / o.estimate.p / 20;
  }
  EXPECT_GE(covered, 18);
  // Plain Monte Carlo needs (1 - p) / (p rel^2) runs for a relative error rel.
  const double plain = (1 - kTrue) / (kTrue * rel_err * rel_err);
  EXPECT_GT(plain / (runs / 20.0), 10.0) << "relative error " << rel_err << " in " << runs / 20 << " runs";
}

TEST(CrossEntropy, FittedProposalsKeepTheSupportAndAreDefensive) {
  ScenarioDef def;
  const RareEvent e = parseEvent("separation < 0.5", def);
  CrossEntropy ce(e, CeSettings{}, 10);
  ce.record(modelStage(ce.proposal(), 3, 100));
  const ProposalDist* o = findDraw(ce.proposal(), "offset");
  ASSERT_NE(o, nullptr);
  EXPECT_LT(o->mean, -0.5);  // towards the event: small offsets are low z
  EXPECT_GT(o->sd, 0.0);
  EXPECT_DOUBLE_EQ(o->defensive, 0.1);
  // The walker's speed changes nothing: screened out, it keeps the scenario's own
  // distribution; refitted anyway (screen off), it stays a Beta on its support.
  EXPECT_EQ(findDraw(ce.proposal(), "walker_speed"), nullptr);
  CeSettings unscreened;
  unscreened.screen = false;
  CrossEntropy all(e, unscreened, 10);
  all.record(modelStage(all.proposal(), 3, 100));
  const ProposalDist* s = findDraw(all.proposal(), "walker_speed");
  ASSERT_NE(s, nullptr);
  EXPECT_GT(s->alpha, 0.0);
  EXPECT_GT(s->beta, 0.0);
  // A stage's lines with no score (runs that did not complete) leave the proposal as it was.
  std::vector<SweepLine> none(5);
  const Proposal before = ce.proposal();
  ce.record(none);
  EXPECT_EQ(proposalToJson(ce.proposal()), proposalToJson(before));
}

// Screening: elites that are a random subset of the stage's runs show no difference (one
// test in a few hundred errs), the lowest values or a narrow window anywhere do, and so does
// a choice the elites all made.
TEST(CrossEntropy, ScreeningTellsADrawTheEventDependsOnFromOneItDoesNot) {
  Rng r = Rng::stream(7, 1);
  int false_alarms = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    std::vector<double> all(60), elite;
    for (double& x : all) x = r.uniform();
    for (int i = 0; i < 6; ++i) elite.push_back(all[static_cast<std::size_t>(10 * i + trial % 10)]);
    false_alarms += eliteDiffers(all, elite, false);
  }
  EXPECT_LT(false_alarms, 20);
  std::vector<double> all(60);
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<double>(i * 37 % 60) / 60.0;
  std::vector<double> sorted = all;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_TRUE(eliteDiffers(all, {sorted.begin(), sorted.begin() + 6}, false));        // the lowest
  EXPECT_TRUE(eliteDiffers(all, {sorted.begin() + 27, sorted.begin() + 33}, false));  // a window mid-range
  EXPECT_FALSE(eliteDiffers(all, {sorted[3], sorted[13], sorted[25], sorted[38], sorted[47], sorted[58]}, false));
  EXPECT_FALSE(eliteDiffers(all, all, false));  // every run is elite
  EXPECT_FALSE(eliteDiffers(all, {}, false));
  std::vector<double> index(60);
  for (std::size_t i = 0; i < index.size(); ++i) index[i] = static_cast<double>(i % 4);
  EXPECT_TRUE(eliteDiffers(index, {2, 2, 2, 2, 2, 2}, true));
  EXPECT_FALSE(eliteDiffers(index, {0, 1, 2, 3, 2, 1}, true));
}

TEST(CrossEntropy, EventsAreParsedOrRefusedNamingWhatExists) {
  ScenarioDef def;
  def.file = "s.lua";
  ExpectDef a;
  a.kind = ExpectDef::Kind::NoCollision;
  a.name = "no_collision()";
  ExpectDef b;
  b.kind = ExpectDef::Kind::MissionCompleted;
  b.name = "mission_completed";
  def.expects = {a, b};
  EXPECT_EQ(parseEvent("separation < 0.5", def).threshold, 0.5);
  EXPECT_TRUE(parseEvent("clearance <= 0.05", def).or_equal);
  EXPECT_TRUE(parseEvent("expect[1]", def).fails);
  EXPECT_EQ(parseEvent(" expect[1] < -0.1 ", def).threshold, -0.1);
  for (const char* bad :
       {"speed < 3", "separation", "separation < x", "expect[3]", "expect[2]", "expect[0] < 1", "separation < inf", ""})
    EXPECT_THROW(parseEvent(bad, def), InputError) << bad;
  try {
    parseEvent("speed < 3", def);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expect[1] (no_collision())"), std::string::npos) << e.what();
  }
}

TEST(CrossEntropy, TheEstimateWarnsWhenNoRunOrOneWeightCarriesIt) {
  ScenarioDef def;
  const RareEvent e = parseEvent("separation < 0.5", def);
  std::vector<SweepLine> lines(50);
  for (SweepLine& l : lines) l.collision = false, l.min_separation_m = 2.0;
  EXPECT_NE(estimate(lines, e).warning.find("no run"), std::string::npos);
  lines[0].min_separation_m = 0.1, lines[0].log_weight = std::log(5.0);
  lines[1].min_separation_m = 0.2, lines[1].log_weight = std::log(0.01);
  const IsEstimate r = estimate(lines, e);
  EXPECT_DOUBLE_EQ(r.p, 5.01 / 50);
  EXPECT_NE(r.warning.find("degenerate"), std::string::npos);
  EXPECT_GT(r.max_share, 0.99);
}

// At the setting the twin's estimates use (60 runs a stage, 200 in the final one), 500
// estimates with different base seeds: screening out the speed, which the event does not
// depend on, brings the intervals' cover to 95 % (473 of 500; without it 460, most of the
// misses below the true value as the twin's were).
TEST(CrossEntropy, ScreeningKeepsTheIntervalsHonestWithFewRunsAStage) {
  auto cover = [](bool screen) {
    CeSettings settings;
    settings.screen = screen;
    int covered = 0;
    for (std::uint64_t seed = 1; seed <= 500; ++seed) {
      const IsEstimate e = crossEntropy(seed, 60, 200, settings).estimate;
      covered += e.lo <= kTrue && kTrue <= e.hi;
    }
    return covered;
  };
  const int screened = cover(true), unscreened = cover(false);
  EXPECT_GE(screened, 470);
  EXPECT_GT(screened, unscreened + 5);
}

// With the sweep's own seeds the model gives the twin's estimates: the forty of
// docs/validation.md (adit sweep scenarios/rare/walker_offset.lua --method ce --event
// "separation < 0.5" --runs 60 --final-runs 200 --rho 0.1 --seed 11 .. 50; 16 of the first
// twenty cover, 18 of the second) come out again to the printed digits, so the twin adds no
// scatter of its own. Over 2,000 base seeds these intervals cover 94.8 %: 16 of 20 was an
// unlucky set of seeds (at 94.8 %, fewer than one set of twenty in fifty covers 16 times or
// fewer).
TEST(CrossEntropy, WithTheSweepsSeedsTheModelGivesTheTwinsEstimatesAndTheirCover) {
  adit::test::ModelCe m;
  m.per_stage = 60, m.final_runs = 200, m.max_stages = 8, m.sweep_seeds = true;
  const std::pair<std::uint64_t, double> twin[] = {{11, 0.0008905071182004434}, {19, 0.00063263202461245},
                                                   {23, 0.000661272289373387},  {26, 0.001161907132875648},
                                                   {46, 0.0006831573437},       {50, 0.0006844603861}};
  for (const auto& [seed, p] : twin) EXPECT_NEAR(adit::test::modelCrossEntropy(seed, m).estimate.p, p, 1e-12) << seed;
  auto cover = [&](std::uint64_t from, std::uint64_t to) {
    int n = 0;
    for (std::uint64_t seed = from; seed <= to; ++seed) {
      const IsEstimate e = adit::test::modelCrossEntropy(seed, m).estimate;
      n += e.lo <= kTrue && kTrue <= e.hi;
    }
    return n;
  };
  EXPECT_EQ(cover(11, 30), 16);
  EXPECT_EQ(cover(31, 50), 18);
  int covered = 0;
  for (std::uint64_t seed = 1; seed <= 2000; ++seed) {
    const IsEstimate e = adit::test::modelCrossEntropy(seed, m).estimate;
    covered += e.lo <= kTrue && kTrue <= e.hi;
  }
  EXPECT_GE(covered, 1880) << "of 2000";  // 1,896
}
