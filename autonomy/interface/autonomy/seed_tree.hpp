#pragma once
// The run's seed tree: every random stream of a run is a child of the run's seed, made one
// way, 64 bits throughout. childSeed(parent, i) is splitmix64's finaliser over
// parent * golden + i + c, a bijection in i for each parent; a stream is the child for its
// Stream number, and a family of streams (a camera's frames, a sweep's runs, a scenario's
// sampled values) is the children of a stream's seed, and a sweep's runs the children of
// its base seed. Seeds that differ only above bit 32
// give different streams everywhere (OMPL takes the low 32 bits of a well-mixed child).
#include <cstdint>

namespace adit {

constexpr std::uint64_t childSeed(std::uint64_t parent, std::uint64_t index) {
  std::uint64_t z = parent * 0x9e3779b97f4a7c15ull + index + 0x632be59bd9b4e019ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// The streams of a run. Numbers are part of the determinism contract: append, never reuse.
enum class Stream : std::uint64_t {
  Wind = 1,   // per fan: childSeed(stream, fan index)
  Depth = 2,  // per frame: childSeed(stream, frame number)
  Detector = 3,
  Vio = 4,
  VioWander = 5,
  Imu = 6,
  Compass = 7,
  Battery = 8,
  Mocap = 9,
  Planner = 10,  // per RRT call: childSeed(stream, call number)
  Sampler = 11,  // per draw, then per key path: childSeed(childSeed(stream, draw), fnv1a(path))
};
// A sweep's run i has the seed childSeed(base seed, i) mod 10^12 (adit sweep).

constexpr std::uint64_t streamSeed(std::uint64_t run_seed, Stream s) {
  return childSeed(run_seed, static_cast<std::uint64_t>(s));
}

}  // namespace adit
