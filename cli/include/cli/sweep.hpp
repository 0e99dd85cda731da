#pragma once
// `adit sweep`: a Monte Carlo safety sweep, one process per run, results appended to
// runs.jsonl as they finish (resumable), summarised with exact binomial intervals; and
// `adit merge`, which combines shard outputs into the summary one sweep of the same runs gives.
// The files are sweep_record's (sweep.json, runs.jsonl) and sweep_summary's.
#include <string>
#include <vector>

#include "cli/sweep_record.hpp"

namespace adit {

int sweepCommand(const std::vector<std::string>& args);
int mergeCommand(const std::vector<std::string>& args);
// `adit falsify`: the worst case of the scenario's draws for an event (cli/src/sweep_ce.cpp).
int falsifyCommand(const std::vector<std::string>& args);

}  // namespace adit
