// Mapping benchmark. Fixed workload: the depth frames the mapper takes in the reference
// mission (scenarios/experiments/tunnel_inspection.lua, seed 1: 40 x 30 rays a frame,
// OctoMap 0.1 m, max range 8 m), recorded once with the estimate they were flown at, then
// inserted into a fresh map --repeat times (default 5). Prints the median milliseconds per
// inserted frame and the cells a frame walks, so a change to the ray casting or the tree
// update is measured without the rest of the mission around it. The map's bytes are
// printed as a hash: an exact change leaves it as it is.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "autonomy/mapper.hpp"
#include "engine/state_hash.hpp"
#include "scripting/scenario_def.hpp"
#include "sim/simulation.hpp"

namespace {
struct Recorded {
  adit::autonomy::DepthImage image;
  adit::autonomy::StateEstimate x;
};
}  // namespace

int main(int argc, char** argv) {
  int repeat = 5;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--repeat") == 0 && i + 1 < argc)
      repeat = std::max(1, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: bench_mapping [--repeat N]\n");
      return 2;
    }
  }
  const adit::ScenarioDef def =
      adit::loadScenario(std::string(ADIT_SOURCE_DIR) + "/scenarios/experiments/tunnel_inspection.lua", {}, 1);
  const adit::autonomy::MapperDef mapping;  // the mission's: the scenario keeps the defaults
  const adit::autonomy::Mapper probe(mapping);
  std::vector<Recorded> frames;
  adit::RunOptions opt;
  opt.seed = 1;
  opt.observer = [&](const adit::TickView& v) {
    if (v.frame.depth != nullptr && probe.takesFrame(v.frame.depth->seq)) frames.push_back({*v.frame.depth, v.estimate});
  };
  adit::runScenario(def, opt);
  std::vector<double> ms;
  std::string map_hash;
  for (int r = 0; r < repeat; ++r) {
    adit::autonomy::Mapper m(mapping);
    const auto t0 = std::chrono::steady_clock::now();
    for (const Recorded& f : frames) m.insert(f.image, f.x);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() /
                 static_cast<double>(frames.size()));
    std::ostringstream bytes;
    m.write(bytes);
    adit::StateHasher h;
    h.add(bytes.str());
    map_hash = adit::hashHex(h.value());
  }
  std::sort(ms.begin(), ms.end());
  std::printf("%zu frames of the reference mission, %d repeat(s)\n", frames.size(), repeat);
  std::printf("insert: %.3f ms per frame (median; range %.3f-%.3f)\n", ms[ms.size() / 2], ms.front(), ms.back());
  std::printf("map bytes fnv1a %s\n", map_hash.c_str());
  return 0;
}
