#pragma once
// adit falsify's search, apart from running it: best-first local search over a scenario's
// declared draws, for a score that is noisy. Each run of the twin has its own sensor noise and
// random trees besides its drawn values, so a run may score low by chance: on the sweep
// scenario three of its four closest passes came from values whose other runs pass well clear
// (docs/validation.md). Stage 0 draws from the scenario's own distributions. Each later stage
// splits its runs between slots: the first keeps drawing from the scenario's distributions
// (exploration); each other samples a narrow kernel around one earlier run, the lowest-scoring
// runs not yet centred on. A run that scored low by chance has neighbours that score as usual
// and drop down the ranking; values where the event is likely keep giving low scores, and the
// search stays with them.
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "cli/cross_entropy.hpp"
#include "cli/sweep_record.hpp"
#include "scripting/proposal.hpp"

namespace adit {

struct LocalSearchDef {
  // A stage of N runs has N / runs_per_centre slots, at least 2: on a noisy model
  // (tests/cli/local_search_test.cpp) one kernel a stage of 6 to 30 runs did best, several
  // kernels of 3 or 5 runs each spent their runs on centres that scored low by chance.
  int runs_per_centre = 15;
  // The kernel around a run, per draw, in its standard coordinate (scripting/proposal.hpp).
  // On the sweep scenario the walker speeds that bring the walker close span about 0.07 m/s
  // of 0.5 (u 0.14, docs/validation.md); a kernel half as wide as that region was best there.
  double width_u = 0.05;  // uniform: a Beta about the run's u with this sd (a share of the range)
  double width_z = 0.3;   // normal, truncnormal: a normal about the run's z with this sd
  double keep = 0.7;      // choice, integer: the run's value's probability; the rest as declared
};

// The kernel around `centre`'s draws. An integer of more than 1,000 values keeps its own
// distribution, as the cross-entropy fit does.
Proposal kernelAround(const SweepLine& centre, const LocalSearchDef& d);

class LocalSearch {
 public:
  LocalSearch(const RareEvent& e, const LocalSearchDef& d) : event_(e), def_(d) {}
  int stage() const { return stage_; }
  // The slots of the current stage of `runs` runs: run i draws from slot i % size, an empty
  // proposal being the scenario's own distributions. Stage 0 has the one slot.
  std::vector<Proposal> plan(int runs);
  // The run each slot of the planned stage centres on, as (stage, index); none for slot 0.
  const std::vector<std::optional<std::pair<int, int>>>& centres() const { return centres_; }
  // The planned stage's runs: its centres are used, its runs join the candidates.
  void record(const std::vector<SweepLine>& lines);

 private:
  struct Candidate {
    double score;
    int stage, index;
    SweepLine line;
  };
  // The `n` best candidates not yet centred on (lowest score; ties by stage, then index).
  std::vector<const Candidate*> best(int n) const;

  RareEvent event_;
  LocalSearchDef def_;
  int stage_ = 0;
  std::vector<Candidate> pool_;
  std::set<std::pair<int, int>> used_;  // (stage, index) of the runs centred on
  std::vector<std::optional<std::pair<int, int>>> centres_;
};

}  // namespace adit
