#pragma once
// Distributions in scenario values: uniform, normal, truncnormal, choice, integer. A value
// that is a distribution is sampled when it is read and recorded (by its key path) among the
// run's parameters. Each sample depends only on the run's seed and its key path, so one
// override or an added value never shifts the others.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "engine/rng.hpp"
#include "scripting/proposal.hpp"

struct lua_State;

namespace adit {

struct Sampler {
  std::uint64_t seed = 1;
  std::vector<std::pair<std::string, std::string>>* record = nullptr;  // name, sampled value
  std::vector<DrawRecord>* draws = nullptr;  // with record: each draw's coordinate and densities
  const Proposal* proposal = nullptr;        // what the load's draws come from, if not their own
};

// The sampler seed of draw `draw` of a run (a require() that rejects a draw redraws with the
// next), and the random stream of the value at key path `path` under it: FNV-1a of the path.
std::uint64_t samplerSeed(std::uint64_t run_seed, int draw);
Rng valueStream(std::uint64_t sampler_seed, const std::string& path);

// Makes `s` the sampler of the state (it must outlive the state's use).
void installSampler(lua_State* L, Sampler* s);
// If the value at `index` is a distribution, samples it, records it as `name` and returns
// true; otherwise returns false and leaves v alone.
bool sampleIfDistribution(lua_State* L, int index, const std::string& name, double& v);

}  // namespace adit
