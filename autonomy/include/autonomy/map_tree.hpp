#pragma once
// The mapper's octree: OctoMap's OcTree plus a batched update. Internal to the mapper (and
// its test); the planner and FCL see it as a plain octomap::OcTree.
#include <octomap/OcTree.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

namespace adit::autonomy {

// The mapper's OcTree, with one addition: a frame's updates applied in one walk down the tree.
// updateNode(key, occupied, lazy_eval = false) per cell descends from the root twice (its
// search, then the update) and on the way back up recomputes and tries to prune each of the
// 16 nodes on the path, so the nodes near the root are redone for every cell. Here the
// updates are sorted by their path from the root (Morton order) and applied depth first:
// each node on the touched paths is visited once, with the same rules (a pruned node is
// expanded, a missing child created, a leaf updated and clamped, a node pruned if it can be
// and otherwise given its children's maximum), so the tree comes out as the one-by-one
// updates make it (tested: the same map.bt bytes).
class MapTree : public octomap::OcTree {
 public:
  struct Update {
    std::uint64_t path = 0;  // child indices from the root, three bits per level
    octomap::OcTreeKey key;
    bool occupied = false;
  };
  explicit MapTree(double resolution_m) : OcTree(resolution_m) {}
  static std::uint64_t path(const octomap::OcTreeKey& k) {
    std::uint64_t p = 0;
    for (int b = 15; b >= 0; --b)
      p = p << 3 | static_cast<std::uint64_t>((k[0] >> b & 1) | (k[1] >> b & 1) << 1 | (k[2] >> b & 1) << 2);
    return p;
  }
  void add(const octomap::OcTreeKey& key, bool occupied) { pending_.push_back({path(key), key, occupied}); }
  // Applies the updates added (each cell at most once); calls done(update, new log-odds)
  // per leaf.
  template <class Done>
  void apply(const Done& done) {
    std::vector<Update>& ups = pending_;
    if (ups.empty()) return;
    sortByPath(ups);
    bool created = false;
    if (root == nullptr) {
      root = new octomap::OcTreeNode();
      ++tree_size;
      created = true;
    }
    walk(root, created, 0, ups.data(), ups.data() + ups.size(), done);
    ups.clear();
  }

 private:
  std::vector<Update> pending_, sorted_;
  // Least significant digit first, 8 bits a pass, skipping the digits every path shares (a
  // frame's cells lie in a few metres, so the high ones do). The paths are distinct (a cell
  // is updated once a frame), so this is the order std::sort gives, at a fraction of its cost.
  void sortByPath(std::vector<Update>& ups) {
    std::uint64_t all_or = 0, all_and = ~std::uint64_t{0};
    for (const Update& u : ups) all_or |= u.path, all_and &= u.path;
    const std::uint64_t varies = all_or ^ all_and;
    sorted_.resize(ups.size());
    for (unsigned shift = 0; shift < 64; shift += 8) {
      if ((varies >> shift & 0xff) == 0) continue;
      std::size_t start[257] = {};
      for (const Update& u : ups) ++start[(u.path >> shift & 0xff) + 1];
      for (int d = 0; d < 256; ++d) start[d + 1] += start[d];
      for (const Update& u : ups) sorted_[start[u.path >> shift & 0xff]++] = u;
      ups.swap(sorted_);
    }
  }
  template <class Done>
  void walk(octomap::OcTreeNode* node, bool just_created, unsigned depth, const Update* b, const Update* e,
            const Done& done) {
    if (depth == tree_depth) {
      // updateNodeLogOdds: add, then clamp
      float l = node->getLogOdds() + (b->occupied ? prob_hit_log : prob_miss_log);
      l = l < clamping_thres_min ? clamping_thres_min : l > clamping_thres_max ? clamping_thres_max : l;
      node->setLogOdds(l);
      done(*b, l);
      return;
    }
    const unsigned shift = 3 * (tree_depth - 1 - depth);
    for (const Update* p = b; p < e;) {
      const unsigned pos = static_cast<unsigned>(p->path >> shift & 7);
      const Update* q = p + 1;
      while (q < e && static_cast<unsigned>(q->path >> shift & 7) == pos) ++q;
      bool child_created = false;
      if (!nodeChildExists(node, pos)) {
        if (!nodeHasChildren(node) && !just_created)
          expandNode(node);  // a pruned node
        else {
          createNodeChild(node, pos);
          child_created = true;
        }
      }
      walk(getNodeChild(node, pos), child_created, depth + 1, p, q, done);
      p = q;
    }
    if (!(collapsible(node) && pruneNode(node))) node->setLogOdds(maxChildLogOdds(node));
  }
  // OctoMap's isNodeCollapsible and getMaxChildLogOdds, inline: theirs are a virtual call and
  // a call into liboctomap for a few loads, on every node of every touched path.
  bool collapsible(const octomap::OcTreeNode* node) const {
    if (!nodeChildExists(node, 0)) return false;
    const octomap::OcTreeNode* first = getNodeChild(node, 0);
    if (nodeHasChildren(first)) return false;
    for (unsigned i = 1; i < 8; ++i)
      if (!nodeChildExists(node, i) || nodeHasChildren(getNodeChild(node, i)) ||
          getNodeChild(node, i)->getLogOdds() != first->getLogOdds())
        return false;
    return true;
  }
  float maxChildLogOdds(const octomap::OcTreeNode* node) const {
    float m = -std::numeric_limits<float>::max();
    for (unsigned i = 0; i < 8; ++i)
      if (nodeChildExists(node, i) && getNodeChild(node, i)->getLogOdds() > m) m = getNodeChild(node, i)->getLogOdds();
    return m;
  }
};

}  // namespace adit::autonomy
