#pragma once
// `adit sweep`: a Monte Carlo safety sweep, one process per run, results appended to
// runs.jsonl as they finish (resumable), summarised with exact binomial intervals; and
// `adit merge`, which combines shard outputs into the summary one sweep of the same runs gives.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace adit {

// The seed of run `index` of a sweep with base seed `base`.
std::uint64_t sweepRunSeed(std::uint64_t base, int index);
// The summary of a sweep's lines (sorted by index): rates with Clopper-Pearson intervals,
// the closest runs, failed runs and rates by sampled parameter.
nlohmann::json sweepSummary(const nlohmann::json& meta, const std::vector<nlohmann::json>& lines,
                            const std::string& sprt_decision);

int sweepCommand(const std::vector<std::string>& args);
int mergeCommand(const std::vector<std::string>& args);

}  // namespace adit
