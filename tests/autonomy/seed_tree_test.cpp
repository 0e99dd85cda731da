// The run's seed tree (autonomy/interface/autonomy/seed_tree.hpp): one way to make a child
// seed, 64 bits throughout.
#include "autonomy/seed_tree.hpp"

#include <gtest/gtest.h>

#include <set>

using namespace adit;

TEST(SeedTree, SeedsThatDifferAbove32BitsGiveDifferentStreamsEvenCutTo32Bits) {
  // The old planner seed was (seed * 2654435761 + 17) cut to 32 bits: seeds 2^32 apart
  // planned the same RRT paths.
  for (std::uint64_t s : {1ull, 7ull, 123456789ull}) {
    const std::uint64_t a = streamSeed(s, Stream::Planner), b = streamSeed(s + (1ull << 32), Stream::Planner);
    EXPECT_NE(static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b));
    EXPECT_NE(static_cast<std::uint32_t>(childSeed(a, 0)), static_cast<std::uint32_t>(childSeed(b, 0)));
  }
}

TEST(SeedTree, EveryStreamOfARunHasItsOwnSeed) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t run : {0ull, 1ull, 2ull, ~0ull})
    for (std::uint64_t s = 1; s <= 11; ++s) EXPECT_TRUE(seen.insert(streamSeed(run, static_cast<Stream>(s))).second);
}

TEST(SeedTree, ChildrenOfOneParentNeverCollide) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t i = 0; i < 100000; ++i) EXPECT_TRUE(seen.insert(childSeed(42, i)).second) << i;
}

TEST(SeedTree, IsPinned) {
  // Part of the determinism contract: a change here changes every run (tests/pinned).
  EXPECT_EQ(childSeed(0, 0), 0x6db6ca64564daeaaull);
  EXPECT_EQ(streamSeed(1, Stream::Wind), childSeed(1, 1));
}
