#include "autonomy/mapper.hpp"
#include "autonomy/geometry.hpp"

#include <octomap/OcTree.h>

#include "autonomy/map_tree.hpp"
#include "autonomy/ray_keys.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

namespace adit::autonomy {

// What the mapper remembers of each cell between frames: whether its occupancy sits at a
// clamping bound (a further update towards that bound changes nothing; OctoMap's updateNode
// finds that out only after searching the tree for the cell, so the mapper asks here first:
// most of a frame's free cells are saturated once the drone has looked at a place for a
// second). Kept in bricks of 16 x 16 x 16 cells found through a hash of brick coordinates:
// cells looked up one after another are mostly neighbours, so they share a brick.
class Mapper::CellTable {
 public:
  enum Saturation : std::uint8_t { None = 0, Free = 1, Occupied = 2 };
  std::uint8_t& saturation(std::uint64_t k) {
    Brick& b = brick(k >> 4 & 0xfff, k >> 20 & 0xfff, k >> 36 & 0xfff);
    return b.saturation[(k & 15) | (k >> 16 & 15) << 4 | (k >> 32 & 15) << 8];
  }

 private:
  struct Brick {
    std::array<std::uint8_t, 16 * 16 * 16> saturation{};
  };
  // The last brick, then a small direct-mapped cache of recent ones (a frame's rays fan out
  // over a few hundred bricks, each left and re-entered many times), then the hash.
  Brick& brick(std::uint64_t bx, std::uint64_t by, std::uint64_t bz) {
    const std::uint64_t id = bx | by << 16 | bz << 32;
    if (id == last_id_ && last_ != nullptr) return *last_;
    Recent& r = recent_[(id * 0x9E3779B97F4A7C15ull) >> (64 - kRecentBits)];
    if (r.brick == nullptr || r.id != id) {
      auto [it, fresh] = index_.try_emplace(id, bricks_.size());
      if (fresh) bricks_.push_back(std::make_unique<Brick>());
      r = {id, bricks_[it->second].get()};
    }
    last_id_ = id;
    last_ = r.brick;
    return *last_;
  }
  static constexpr int kRecentBits = 10;
  struct Recent {
    std::uint64_t id = 0;
    Brick* brick = nullptr;
  };
  std::vector<std::unique_ptr<Brick>> bricks_;
  std::unordered_map<std::uint64_t, std::size_t> index_;
  std::array<Recent, std::size_t{1} << kRecentBits> recent_{};
  std::uint64_t last_id_ = 0;
  Brick* last_ = nullptr;
};

// This frame's marks: whether a ray passed through a cell or ended in it (a frame updates
// each cell once, as OctoMap's insertPointCloud with discretize does). Bits of a cube of
// cells around the camera, which holds every ray of a frame (a key outside it, from a ray
// longer than the ranges the cube was sized for, goes to a hash set). A word holds a block
// of 4 x 4 x 4 cells, its passed and hit words side by side: a ray stays in one block for
// several steps, so the marks stay in the cache. The bits a frame set are cleared at its end
// from the lists of cells it marked.
class Mapper::FrameMarks {
 public:
  explicit FrameMarks(int radius_cells)
      : radius_(radius_cells),
        side_(2 * static_cast<std::uint64_t>(radius_cells) + 1),
        blocks_((side_ + 3) / 4),
        words_(2 * blocks_ * blocks_ * blocks_) {}
  void begin(std::uint64_t origin) {
    for (int i = 0; i < 3; ++i) base_[i] = static_cast<std::int64_t>(origin >> (16 * i) & 0xffff) - radius_;
    far_passed_.clear();
    far_hit_.clear();
  }
  // Each returns whether the cell was not yet marked this frame, and marks it.
  bool markPassed(std::uint64_t k) { return mark(k, 0, far_passed_); }
  bool markHit(std::uint64_t k) { return mark(k, 1, far_hit_); }
  bool hit(std::uint64_t k) const {
    const Bit b = bit(k);
    return b.word == kFar ? far_hit_.count(k) > 0 : (words_[b.word + 1] & b.mask) != 0;
  }
  void clear(const std::uint64_t* keys, const std::uint64_t* end) {
    for (; keys != end; ++keys) {
      const Bit b = bit(*keys);
      if (b.word != kFar) words_[b.word] &= ~b.mask, words_[b.word + 1] &= ~b.mask;
    }
  }

 private:
  static constexpr std::uint64_t kFar = ~std::uint64_t{0};
  struct Bit {
    std::uint64_t word, mask;  // the block's passed word (hit is the next), the cell's bit
  };
  Bit bit(std::uint64_t k) const {
    const auto x = static_cast<std::uint64_t>(static_cast<std::int64_t>(k & 0xffff) - base_[0]);
    const auto y = static_cast<std::uint64_t>(static_cast<std::int64_t>(k >> 16 & 0xffff) - base_[1]);
    const auto z = static_cast<std::uint64_t>(static_cast<std::int64_t>(k >> 32 & 0xffff) - base_[2]);
    if (x >= side_ || y >= side_ || z >= side_) return {kFar, 0};
    return {2 * ((x >> 2) + blocks_ * ((y >> 2) + blocks_ * (z >> 2))),
            std::uint64_t{1} << ((x & 3) | (y & 3) << 2 | (z & 3) << 4)};
  }
  // Without a branch on whether the cell is new: that is a coin flip along a ray.
  bool mark(std::uint64_t k, int which, std::unordered_set<std::uint64_t>& far) {
    const Bit b = bit(k);
    if (b.word == kFar) return far.insert(k).second;
    std::uint64_t& w = words_[b.word + which];
    const bool fresh = (w & b.mask) == 0;
    w |= b.mask;
    return fresh;
  }
  std::int64_t radius_;
  std::uint64_t side_, blocks_;
  std::int64_t base_[3] = {0, 0, 0};
  std::vector<std::uint64_t> words_;
  std::unordered_set<std::uint64_t> far_passed_, far_hit_;
};

namespace {
// The cube of cells around the camera that holds a frame's rays: the longest ray the
// mapper casts (max_range, or free_range and two cells), and a margin; at most 255 cells a
// side (2 MB of bits each for passed and hit), so fine resolutions send far cells to the set.
int frameRadiusCells(const MapperDef& d) {
  const double cells = std::max(d.max_range_m, d.free_range_m + 2 * d.resolution_m) / d.resolution_m;
  return static_cast<int>(std::min(125.0, std::ceil(cells))) + 2;
}
}  // namespace

Mapper::Mapper(const MapperDef& def)
    : def_(validated(def, "mapping", validateMapper)),
      map_(std::make_shared<MapTree>(def_.resolution_m)),
      tree_(map_),
      cells_(std::make_unique<CellTable>()),
      marks_(std::make_unique<FrameMarks>(frameRadiusCells(def_))) {}
Mapper::~Mapper() = default;

bool Mapper::insert(const DepthImage& d, const StateEstimate& x, const std::vector<Eigen::Vector3d>& people,
                    double person_radius_m) {
  if (!takesFrame(d.seq)) return false;
  const Eigen::Isometry3d T_WC = T_WB(x) * d.T_BC;
  const Eigen::Vector3d o = T_WC.translation();
  const octomap::point3d origin(static_cast<float>(o.x()), static_cast<float>(o.y()), static_cast<float>(o.z()));
  const octomap::OcTreeKey origin_key = tree_->coordToKey(origin);
  marks_->begin(packKey(origin_key));
  hit_.clear();  // passed_ keeps its size: it is filled by index, and growing it zero-fills
  const double r2 = person_radius_m * person_radius_m;
  auto onPerson = [&](const Eigen::Vector3d& p) {
    for (const Eigen::Vector3d& c : people)
      if ((p - c).head<2>().squaredNorm() < r2 && std::abs(p.z() - c.z()) < 1.2) return true;
    return false;
  };
  // Free cells along the ray from the camera to p (p's own cell excluded), appended to
  // passed_ when new this frame (room made first, at most three cells per cell of length,
  // so the append needs no branch). A cell already at the free bound is left out: its free
  // update would change nothing, and if a ray ends in it, the hit updates it all the same.
  std::size_t n_passed = 0;
  auto carve = [&](const Eigen::Vector3d& p) {
    const octomap::point3d end(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
    const auto most = static_cast<std::size_t>(3 * std::ceil((p - o).norm() / def_.resolution_m) + 8);
    if (passed_.size() < n_passed + most) passed_.resize(2 * (n_passed + most));
    if (ray_.size() < most) ray_.resize(most);
    // The walk first, alone in its loop (its state stays in registers), then the cells it gave.
    std::uint64_t* ray = ray_.data();
    std::size_t n_ray = 0;
    forEachRayKey(*tree_, origin, end, [&](std::uint64_t k) { ray[n_ray++] = k; });
    std::uint64_t* out = passed_.data();
    for (std::size_t i = 0; i < n_ray; ++i) {
      const std::uint64_t k = ray[i];
      if (cells_->saturation(k) == CellTable::Free) continue;
      out[n_passed] = k;
      n_passed += marks_->markPassed(k);
    }
  };
  // The same update as OctoMap's insertPointCloud(..., discretize): returns within max_range
  // mark their cell occupied (one ray per distinct cell) and the cells before it free;
  // longer returns and pixels with no return carve free space only, up to max_range and
  // free_range; a cell both hit and passed is occupied.
  const int k = std::max(1, def_.pixel_stride);
  for (int v = k / 2; v < d.height; v += k)
    for (int u = k / 2; u < d.width; u += k) {
      if (!d.measured(u, v)) continue;  // a frame made for another grid: not a "no return"
      const float z = d.depth_m[static_cast<std::size_t>(v) * d.width + u];
      const Eigen::Vector3d ray((u + 0.5 - d.cx) / d.fx, (v + 0.5 - d.cy) / d.fy, 1.0);
      if (std::isnan(z)) {
        // No return: free space along the ray up to free_range (the endpoint stays unknown).
        carve(T_WC * (ray.normalized() * (def_.free_range_m + 2 * def_.resolution_m)));
        continue;
      }
      const Eigen::Vector3d p = T_WC * (ray * z);
      if (!people.empty() && onPerson(p)) {
        // A person: free space up to them, nothing occupied (no ghost trail in the map).
        ++masked_;
        carve(p);
        continue;
      }
      const double range = (p - o).norm();
      if (range > def_.max_range_m) {
        carve(o + (p - o) * (def_.max_range_m / range));
        continue;
      }
      octomap::OcTreeKey key;
      if (!tree_->coordToKeyChecked(p.x(), p.y(), p.z(), key)) continue;
      if (marks_->markHit(packKey(key)))
        hit_.push_back(packKey(key));
      else if (def_.discretize)
        continue;  // this cell's ray is cast already
      carve(p);
    }
  updateTree(n_passed);
  ++inserted_;
  return true;
}

// The frame's marks into the tree: its passed cells free unless hit, its hit cells occupied.
// lazy_eval = false: OctoMap updates the inner nodes on every touched path, so collision
// queries (FCL reads inner nodes) see the new map without a whole-tree
// updateInnerOccupancy(), which costs O(map size) per frame.
// A cell at the bound its update goes towards is skipped: exactly what updateNode's own
// early abort does, without the tree search. The rest go down the tree in one walk.
void Mapper::updateTree(std::size_t n_passed) {
  const float lo = tree_->getClampingThresMinLog(), hi = tree_->getClampingThresMaxLog();
  const std::uint64_t* const passed = passed_.data();
  for (const std::uint64_t* key = passed; key != passed + n_passed; ++key)
    if (!marks_->hit(*key)) map_->add(unpackKey(*key), false);  // none of them at the free bound
  for (std::uint64_t key : hit_)
    if (cells_->saturation(key) != CellTable::Occupied) map_->add(unpackKey(key), true);
  marks_->clear(passed, passed + n_passed);
  marks_->clear(hit_.data(), hit_.data() + hit_.size());
  map_->apply([&](const MapTree::Update& u, float l) {
    cells_->saturation(packKey(u.key)) = l <= lo ? CellTable::Free : l >= hi ? CellTable::Occupied : CellTable::None;
  });
}

void Mapper::markFree(const Eigen::Vector3d& c, const Eigen::Vector3d& half) {
  const double res = tree_->getResolution();
  for (double x = c.x() - half.x(); x <= c.x() + half.x(); x += res)
    for (double y = c.y() - half.y(); y <= c.y() + half.y(); y += res)
      for (double z = c.z() - half.z(); z <= c.z() + half.z(); z += res) {
        octomap::OcTreeKey k;
        if (!tree_->coordToKeyChecked(x, y, z, k)) continue;
        const octomap::OcTreeNode* n = tree_->search(k);
        if (n == nullptr) tree_->updateNode(k, false, false);  // only unseen space: cheap when repeated
      }
}

const octomap::OcTree& Mapper::tree() const { return *tree_; }

int Mapper::occupancy(const Eigen::Vector3d& p) const {
  const octomap::OcTreeNode* n = tree_->search(p.x(), p.y(), p.z());
  if (n == nullptr) return -1;
  return tree_->isNodeOccupied(n) ? 1 : 0;
}

void Mapper::write(const std::string& path) const {
  // Whole under another name, then renamed: a full disk or a kill leaves the part file,
  // never a truncated map that a judge would read.
  const std::string part = path + ".part";
  std::ofstream f(part, std::ios::binary | std::ios::trunc);
  write(f);
  f.close();
  std::error_code ec;
  if (f) std::filesystem::rename(part, path, ec);
  if (!f || ec) {
    std::filesystem::remove(part, ec);
    throw std::runtime_error("cannot write " + path);
  }
}

void Mapper::write(std::ostream& f) const {
  // OctoMap's .bt format: its header, then the tree's binary data. Written here rather than
  // through writeBinary / writeBinaryConst: Debian's liboctomap prints debug output from
  // those, and writeBinary turns the live tree into its maximum-likelihood version first.
  f << "# Octomap OcTree binary file\n# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
    << "id " << tree_->getTreeType() << "\n"
    << "size " << tree_->size() << "\n"
    << "res " << tree_->getResolution() << "\n"
    << "data\n";
  tree_->writeBinaryData(f);
}

}  // namespace adit::autonomy
