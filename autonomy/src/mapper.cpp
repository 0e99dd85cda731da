#include "autonomy/mapper.hpp"
#include "autonomy/geometry.hpp"

#include <octomap/OcTree.h>

#include "autonomy/map_tree.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unordered_map>

namespace adit::autonomy {

// What the mapper keeps per cell: whether this frame passed through it or hit it (a frame
// updates each cell once, as OctoMap's insertPointCloud with discretize does), and whether
// its occupancy sits at a clamping bound (a further update towards that bound changes
// nothing; OctoMap's updateNode finds that out only after searching the tree for the cell,
// so the mapper asks here first: most of a frame's free cells are saturated once the drone
// has looked at a place for a second).
//
// Kept in bricks of 16 x 16 x 16 cells found through a hash of brick coordinates: a ray walks
// through neighbouring cells, so it stays in one brick, and in the cache, for many steps,
// where a hash over single keys misses the cache on nearly every cell. A frame's marks are
// a generation stamp, so starting a frame clears nothing.
class Mapper::CellTable {
 public:
  enum Saturation : std::uint8_t { None = 0, Free = 1, Occupied = 2 };
  void beginFrame() {
    if (++gen_ == 0) {  // the stamps wrapped (after 65535 frames): clear them once
      for (auto& b : bricks_) b->passed.fill(0), b->hit.fill(0);
      gen_ = 1;
    }
  }
  // Each returns whether the cell was not yet marked this frame, and marks it.
  bool markPassed(const octomap::OcTreeKey& k) { return mark(brick(k).passed[cell(k)]); }
  bool markHit(const octomap::OcTreeKey& k) { return mark(brick(k).hit[cell(k)]); }
  bool hit(const octomap::OcTreeKey& k) { return brick(k).hit[cell(k)] == gen_; }
  std::uint8_t& saturation(const octomap::OcTreeKey& k) { return brick(k).saturation[cell(k)]; }

 private:
  static constexpr int kCells = 16 * 16 * 16;
  struct Brick {
    std::array<std::uint16_t, kCells> passed{}, hit{};
    std::array<std::uint8_t, kCells> saturation{};
  };
  bool mark(std::uint16_t& stamp) const {
    if (stamp == gen_) return false;
    stamp = gen_;
    return true;
  }
  static std::size_t cell(const octomap::OcTreeKey& k) {
    return static_cast<std::size_t>(k[0] & 15) | static_cast<std::size_t>(k[1] & 15) << 4 |
           static_cast<std::size_t>(k[2] & 15) << 8;
  }
  Brick& brick(const octomap::OcTreeKey& k) {
    const std::uint64_t id = static_cast<std::uint64_t>(k[0] >> 4) | static_cast<std::uint64_t>(k[1] >> 4) << 16 |
                             static_cast<std::uint64_t>(k[2] >> 4) << 32;
    if (id == last_id_ && last_ != nullptr) return *last_;
    auto [it, fresh] = index_.try_emplace(id, bricks_.size());
    if (fresh) bricks_.push_back(std::make_unique<Brick>());
    last_id_ = id;
    last_ = bricks_[it->second].get();
    return *last_;
  }
  std::vector<std::unique_ptr<Brick>> bricks_;
  std::unordered_map<std::uint64_t, std::size_t> index_;
  std::uint64_t last_id_ = 0;
  Brick* last_ = nullptr;
  std::uint16_t gen_ = 0;
};

Mapper::Mapper(const MapperDef& def)
    : def_(validated(def, "mapping", validateMapper)),
      map_(std::make_shared<MapTree>(def_.resolution_m)),
      tree_(map_),
      cells_(std::make_unique<CellTable>()),
      ray_(std::make_unique<octomap::KeyRay>()) {}
Mapper::~Mapper() = default;

bool Mapper::insert(const DepthImage& d, const StateEstimate& x, const std::vector<Eigen::Vector3d>& people,
                    double person_radius_m) {
  if (!takesFrame(d.seq)) return false;
  const Eigen::Isometry3d T_WC = T_WB(x) * d.T_BC;
  const Eigen::Vector3d o = T_WC.translation();
  const octomap::point3d origin(static_cast<float>(o.x()), static_cast<float>(o.y()), static_cast<float>(o.z()));
  cells_->beginFrame();
  passed_.clear();
  hit_.clear();
  const double r2 = person_radius_m * person_radius_m;
  auto onPerson = [&](const Eigen::Vector3d& p) {
    for (const Eigen::Vector3d& c : people)
      if ((p - c).head<2>().squaredNorm() < r2 && std::abs(p.z() - c.z()) < 1.2) return true;
    return false;
  };
  // Free cells along the ray from the camera to p (p's own cell excluded).
  auto carve = [&](const Eigen::Vector3d& p) {
    const octomap::point3d end(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
    if (!tree_->computeRayKeys(origin, end, *ray_)) return;
    for (const octomap::OcTreeKey& k : *ray_)
      if (cells_->markPassed(k)) passed_.push_back(k);
  };
  // The same update as OctoMap's insertPointCloud(..., discretize): returns within max_range
  // mark their cell occupied (one ray per distinct cell) and the cells before it free;
  // longer returns and pixels with no return carve free space only, up to max_range and
  // free_range; a cell both hit and passed is occupied.
  const int k = std::max(1, def_.pixel_stride);
  for (int v = k / 2; v < d.height; v += k)
    for (int u = k / 2; u < d.width; u += k) {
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
      if (cells_->markHit(key))
        hit_.push_back(key);
      else if (def_.discretize)
        continue;  // this cell's ray is cast already
      carve(p);
    }
  // lazy_eval = false: OctoMap updates the inner nodes on every touched path, so collision
  // queries (FCL reads inner nodes) see the new map without a whole-tree
  // updateInnerOccupancy(), which costs O(map size) per frame.
  // A cell at the bound its update goes towards is skipped: exactly what updateNode's own
  // early abort does, without the tree search. The rest go down the tree in one walk.
  const float lo = tree_->getClampingThresMinLog(), hi = tree_->getClampingThresMaxLog();
  auto add = [&](const octomap::OcTreeKey& key, bool occupied) {
    if (cells_->saturation(key) != (occupied ? CellTable::Occupied : CellTable::Free)) map_->add(key, occupied);
  };
  for (const octomap::OcTreeKey& key : passed_)
    if (!cells_->hit(key)) add(key, false);
  for (const octomap::OcTreeKey& key : hit_) add(key, true);
  map_->apply([&](const MapTree::Update& u, float l) {
    cells_->saturation(u.key) = l <= lo ? CellTable::Free : l >= hi ? CellTable::Occupied : CellTable::None;
  });
  ++inserted_;
  return true;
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
