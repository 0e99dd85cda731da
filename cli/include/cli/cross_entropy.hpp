#pragma once
// Cross-entropy adaptive importance sampling over a scenario's declared distributions (Rubinstein
// and Kroese 2004; O'Kelly et al. 2018 for a driving stack): the pieces, pure. A rare event is a
// score below a threshold; each stage's runs are drawn from a proposal, the runs whose score is
// within the stage's level (the rho-quantile, never below the threshold) refit the proposal by
// weighted maximum likelihood (moments for the Beta), and the final stage's runs give the
// estimate, weighted by their exact likelihood ratios.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "autonomy/seed_tree.hpp"
#include "cli/sweep_record.hpp"
#include "scripting/proposal.hpp"
#include "scripting/scenario_def.hpp"

namespace adit {

// A probability, level or weight as the summaries print it ("%.3g").
std::string threeFigures(double v);

struct RareEvent {
  enum class Score { Separation, Clearance, Expectation };
  Score score = Score::Separation;
  int expectation = -1;   // Score::Expectation: its index in the scenario's expect { }
  bool fails = false;     // "expect[i]": the event is that it fails; its robustness orders the runs
  bool or_equal = false;  // "<=" rather than "<"
  double threshold = 0.0;
  std::string text;  // as given
};
// "separation < 0.5", "clearance <= 0.05", "expect[2] < -0.5" or "expect[2]" (it fails).
// InputError saying what the scenario offers for anything else.
RareEvent parseEvent(const std::string& text, const ScenarioDef& def);

// The run's score (lower is nearer the event); none when the run has no outcome (it timed out,
// crashed or erred) or no such measurement: such a run is outside the event and the elite.
std::optional<double> eventScore(const RareEvent& e, const SweepLine& l);
bool inEvent(const RareEvent& e, const SweepLine& l);

struct CeSettings {
  double rho = 0.1;        // the share of a stage's runs that refit the proposal
  double smoothing = 0.7;  // means: new = smoothing * fit + (1 - smoothing) * old
  // Spreads (sd, a Beta's concentration, probabilities) move slower, and an sd shrinks by at
  // most `max_shrink` a stage: a handful of elite runs underestimates the spread, and a
  // proposal narrower than the event's own distribution gives weights that degenerate.
  double spread_smoothing = 0.5;
  double max_shrink = 0.5;
  // A normal proposal narrower than 1/sqrt(2) of the scenario's sd gives the weights an
  // infinite variance (p^2/q is not integrable in the tails): sd stays above this, in z.
  double min_sd = 0.8;
  // Each fitted draw mixes in this share of the scenario's own distribution, so no weight
  // exceeds 1 / defensive per draw (defensive importance sampling).
  double defensive = 0.1;
  // Refit only the draws whose elite values differ from the stage's (eliteDiffers): one the
  // event does not depend on keeps its distribution, instead of drifting with a few elite
  // runs' chance values and loading the weights with its ratios (cross-entropy with
  // screening, Rubinstein 2009).
  bool screen = true;
};

// Whether the elite runs' values of one draw (coordinates; indices for choice and integer)
// differ from those of all the stage's runs, which were drawn from the same proposal: were
// the event independent of the draw, the elites would be a random subset of the runs. Any of
// three distribution-free tests: the elites' mean rank (Mann-Whitney, |z| > 3), the number
// of runs within the elites' range (exactly, p < 0.001: a narrow window anywhere), or for
// indices, the elites' count of one value (hypergeometric, |z| > 3).
bool eliteDiffers(const std::vector<double>& all, const std::vector<double>& elite, bool indices);

// The stage's level: the rho-quantile of its scores, or the threshold once that is below it.
double stageLevel(const std::vector<SweepLine>& lines, const RareEvent& e, double rho);
// The proposal refitted to the runs scoring at most `level` (each weighted by its likelihood
// ratio), smoothed towards `previous` (the scenario's own distribution where it names none).
Proposal fitProposal(const std::vector<SweepLine>& lines, const RareEvent& e, double level, const Proposal& previous,
                     const CeSettings& s);

// The stages, apart from running them: what the current stage draws from, and, once its runs
// are recorded, the next. Stage 0 draws from the scenario's own distributions; the stage after
// the first whose level reaches the event is the final one, or the last of max_stages.
class CrossEntropy {
 public:
  CrossEntropy(const RareEvent& e, const CeSettings& s, int max_stages)
      : event_(e), settings_(s), final_(max_stages - 1) {}
  const Proposal& proposal() const { return proposal_; }
  int stage() const { return stage_; }
  bool finalStage() const { return stage_ == final_; }
  bool reachedEvent() const { return reached_; }
  // The current stage's runs: returns its level and moves to the next stage (fitted to
  // them), unless this was the final stage.
  double record(const std::vector<SweepLine>& lines);

 private:
  RareEvent event_;
  CeSettings settings_;
  Proposal proposal_;
  int stage_ = 0, final_;
  bool reached_ = false;
};

// The base seed of stage k's runs (a plain sweep's seeds under it, adit sweep --method ce).
inline std::uint64_t stageSeed(std::uint64_t base_seed, int k) {
  return childSeed(base_seed, static_cast<std::uint64_t>(k));
}

struct IsEstimate {
  int runs = 0, hits = 0;     // the final stage's runs; of them, in the event
  double p = 0.0;             // mean of w * 1[event]
  double se = 0.0;            // its standard error
  double lo = 0.0, hi = 0.0;  // 95 % interval (p +- 1.96 se, not below 0)
  double ess = 0.0;           // (sum w)^2 / sum w^2 over the event's runs
  double max_share = 0.0;     // the largest weight's share of the estimate
  std::string warning;        // non-empty when the weights degenerate
  // Plain Monte Carlo runs for the same relative standard error: p (1 - p) / se^2.
  double plain_runs_for_same_error = 0.0;
};
IsEstimate estimate(const std::vector<SweepLine>& lines, const RareEvent& e);

}  // namespace adit
