#include "autonomy/mapper.hpp"
#include "autonomy/map_tree.hpp"
#include "autonomy/ray_keys.hpp"
#include "../support/temp_file.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <set>
#include <sstream>

using namespace adit::autonomy;

namespace {

// A 64 x 48 depth image from a camera at the origin looking along world +x (optical frame:
// z forward, x right, y down), every pixel reading `z` (NaN: no return).
DepthImage frame(float z) {
  DepthImage d;
  d.width = 64;
  d.height = 48;
  d.fx = d.fy = 40.0;
  d.cx = 32.0;
  d.cy = 24.0;
  d.max_range_m = 9.0;
  Eigen::Matrix3d R;
  R.col(0) = -Eigen::Vector3d::UnitY();
  R.col(1) = -Eigen::Vector3d::UnitZ();
  R.col(2) = Eigen::Vector3d::UnitX();
  d.T_BC = Eigen::Isometry3d(R);
  d.depth_m.assign(64 * 48, z);
  return d;
}

MapperDef everyFrame() {
  MapperDef m;
  m.every_nth_frame = 1;
  m.pixel_stride = 2;
  return m;
}

}  // namespace

TEST(Mapper, WallAtKnownDepthIsOccupiedThereAndFreeBefore) {
  Mapper m(everyFrame());
  for (int i = 0; i < 3; ++i) m.insert(frame(3.0f), StateEstimate{});
  EXPECT_EQ(m.occupancy({3.02, 0.0, 0.0}), 1);
  EXPECT_EQ(m.occupancy({1.5, 0.0, 0.0}), 0);
  EXPECT_EQ(m.occupancy({5.0, 0.0, 0.0}), -1);  // behind the wall: never seen
}

TEST(Mapper, NoReturnCarvesFreeSpaceUpToItsRangeOnly) {
  MapperDef def = everyFrame();
  def.free_range_m = 4.0;
  Mapper m(def);
  for (int i = 0; i < 3; ++i) m.insert(frame(3.0f), StateEstimate{});
  ASSERT_EQ(m.occupancy({3.02, 0.0, 0.0}), 1);
  // The wall goes (a person walked away): frames with no return clear the ghost.
  for (int i = 0; i < 10; ++i) m.insert(frame(std::numeric_limits<float>::quiet_NaN()), StateEstimate{});
  EXPECT_EQ(m.occupancy({3.02, 0.0, 0.0}), 0);
  EXPECT_EQ(m.occupancy({6.0, 0.0, 0.0}), -1);  // beyond the carving range nothing is known
}

TEST(Mapper, UsesTheEstimatedPose) {
  Mapper m(everyFrame());
  StateEstimate x;
  x.p_WB = Eigen::Vector3d(10, 2, 1);
  x.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));  // facing +y
  for (int i = 0; i < 3; ++i) m.insert(frame(2.0f), x);
  EXPECT_EQ(m.occupancy({10.0, 4.02, 1.0}), 1);
  EXPECT_EQ(m.occupancy({12.02, 2.0, 1.0}), -1);
}

TEST(Mapper, InsertsEveryNthFrame) {
  MapperDef def;
  def.every_nth_frame = 3;
  Mapper m(def);
  int inserted = 0;
  for (int i = 0; i < 9; ++i) {
    DepthImage d = frame(3.0f);
    d.seq = static_cast<std::uint64_t>(i);  // frames 0, 3 and 6
    EXPECT_EQ(m.takesFrame(d.seq), i % 3 == 0);
    inserted += m.insert(d, StateEstimate{});
  }
  EXPECT_EQ(inserted, 3);
  EXPECT_EQ(m.framesInserted(), 3);
}

TEST(Mapper, WritesABinaryTreeThatOctomapReadsBack) {
  Mapper m(everyFrame());
  m.insert(frame(3.0f), StateEstimate{});
  const std::string path = adit::test::tempPath("map.bt");
  m.write(path);
  octomap::OcTree back(0.1);
  ASSERT_TRUE(back.readBinary(path));
  EXPECT_EQ(back.getResolution(), m.tree().getResolution());
  EXPECT_EQ(back.getNumLeafNodes(), m.tree().getNumLeafNodes());
  EXPECT_GT(back.getNumLeafNodes(), 100u);
}

namespace {
std::string treeBytes(const octomap::OcTree& t) {
  std::ostringstream s;
  t.writeBinaryData(s);
  return std::to_string(t.size()) + ":" + s.str();
}
}  // namespace

TEST(MapTree, ABatchMakesTheTreeThatOneByOneUpdatesMake) {
  // Many rounds of updates into a small block, so cells saturate, subtrees get pruned and
  // pruned nodes are expanded again; after every round the batched tree and OctoMap's own
  // one-by-one updateNode(..., lazy_eval = false) tree must be the same, node for node.
  MapTree batch(0.1);
  octomap::OcTree plain(0.1);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> cell(0, 11), occ(0, 9);
  std::size_t pruned_at_20 = 0;
  for (int round = 0; round < 60; ++round) {
    std::set<std::uint64_t> seen;
    int updates = 0;
    for (int i = 0; i < 400; ++i) {
      const octomap::OcTreeKey k(static_cast<std::uint16_t>(32760 + cell(rng)),
                                 static_cast<std::uint16_t>(32760 + cell(rng)),
                                 static_cast<std::uint16_t>(32760 + cell(rng) / 2));
      if (!seen.insert(MapTree::path(k)).second) continue;  // each cell once per batch
      // Free (saturating, so blocks get pruned), then some hits (pruned nodes expanded), then
      // hits only.
      const bool o = round < 20 ? false : round < 40 ? occ(rng) < 2 : true;
      batch.add(k, o);
      plain.updateNode(k, o, false);
      ++updates;
    }
    int leaves = 0;
    batch.apply([&](const MapTree::Update& u, float l) {
      ++leaves;
      const octomap::OcTreeNode* n = plain.search(u.key);
      ASSERT_NE(n, nullptr);
      EXPECT_EQ(n->getLogOdds(), l);
    });
    EXPECT_EQ(leaves, updates);
    ASSERT_EQ(treeBytes(batch), treeBytes(plain)) << "round " << round;
    if (round == 19) pruned_at_20 = plain.getNumLeafNodes();
  }
  // The saturated block got pruned, and the hits expanded it again: both paths were taken.
  EXPECT_LT(pruned_at_20, 600u);  // of 864 cells
  EXPECT_GT(plain.getNumLeafNodes(), pruned_at_20);
}

// The batch goes down the tree in path order (the walk relies on it): leaves come out sorted
// by path, wherever in the key space the cells are.
TEST(MapTree, AppliesTheUpdatesInPathOrder) {
  MapTree tree(0.1);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> any(0, 65535), near(-40, 40);
  std::set<std::uint64_t> paths;
  for (int i = 0; i < 3000; ++i) {  // half spread over the whole key space, half in a small block
    const bool spread = i % 2 == 0;
    const octomap::OcTreeKey k(static_cast<std::uint16_t>(spread ? any(rng) : 32768 + near(rng)),
                               static_cast<std::uint16_t>(spread ? any(rng) : 32768 + near(rng)),
                               static_cast<std::uint16_t>(spread ? any(rng) : 32768 + near(rng)));
    if (paths.insert(MapTree::path(k)).second) tree.add(k, i % 3 == 0);
  }
  std::vector<std::uint64_t> order;
  tree.apply([&](const MapTree::Update& u, float) { order.push_back(u.path); });
  EXPECT_EQ(order, std::vector<std::uint64_t>(paths.begin(), paths.end()));
}

TEST(MapTree, PathsSortInTheTreesDepthFirstOrder) {
  // The path's top three bits are the root's child index of the key.
  const octomap::OcTreeKey a(32768, 0, 0), b(0, 32768, 0), c(0, 0, 32768);
  EXPECT_EQ(MapTree::path(a) >> 45, 1u);
  EXPECT_EQ(MapTree::path(b) >> 45, 2u);
  EXPECT_EQ(MapTree::path(c) >> 45, 4u);
  EXPECT_EQ(MapTree::path(octomap::OcTreeKey(1, 0, 0)), 1u);
}

// forEachRayKey must give exactly computeRayKeys' cells, in its order: the mapper's map is
// then the one OctoMap's own ray casting makes.
TEST(RayKeys, TheSameCellsInTheSameOrderAsComputeRayKeys) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> pos(-12.f, 12.f), unit(-1.f, 1.f), len(0.f, 9.f);
  std::uniform_int_distribution<int> grid(-120, 120), kind(0, 5);
  octomap::KeyRay expected;
  std::vector<octomap::OcTreeKey> got;
  std::size_t cells = 0;
  for (const double res : {0.1, 0.05, 0.3}) {
    const octomap::OcTree tree(res);
    for (int i = 0; i < 400000; ++i) {
      octomap::point3d o(pos(rng), pos(rng), pos(rng)), d(unit(rng), unit(rng), unit(rng));
      switch (kind(rng)) {
        case 0:  // on cell borders
          o = octomap::point3d(grid(rng) * 0.1f, grid(rng) * 0.1f, grid(rng) * 0.1f);
          break;
        case 1:  // along an axis or in a plane
          d(rng() % 3) = 0.f;
          if (rng() % 2) d(rng() % 3) = 0.f;
          break;
        case 2:  // short
          d *= 0.02f;
          break;
        default: break;
      }
      const octomap::point3d e = o + d * len(rng);
      got.clear();
      const bool ok = forEachRayKey(tree, o, e, [&](std::uint64_t k) { got.push_back(unpackKey(k)); });
      ASSERT_EQ(ok, tree.computeRayKeys(o, e, expected));
      ASSERT_EQ(got.size(), expected.size()) << "ray " << i << " at resolution " << res;
      std::size_t j = 0;
      for (const octomap::OcTreeKey& k : expected) ASSERT_TRUE(got[j++] == k) << "ray " << i << ", cell " << j;
      cells += got.size();
    }
    // Out of the tree's bounds: nothing, and false, as computeRayKeys.
    got.clear();
    const octomap::point3d far(1e5f, 0.f, 0.f);
    EXPECT_FALSE(
        forEachRayKey(tree, octomap::point3d(0, 0, 0), far, [&](std::uint64_t k) { got.push_back(unpackKey(k)); }));
    EXPECT_TRUE(got.empty());
  }
  EXPECT_GT(cells, 10'000'000u);  // the comparison really walked long rays
}

TEST(RayKeys, PackedKeysRoundTrip) {
  const octomap::OcTreeKey k(1, 65535, 32768);
  EXPECT_TRUE(unpackKey(packKey(k)) == k);
  EXPECT_EQ(packKey(k), 1u | 65535ull << 16 | 32768ull << 32);
}
