#include "autonomy/mapper.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <stdexcept>

namespace adit::autonomy {

// The cells one frame touches, deduplicated: an open-addressing set of packed OcTree keys,
// emptied by bumping a generation stamp, so a frame allocates nothing once it has grown.
// (OctoMap's own KeySet is a node-based hash set: a heap allocation per key.)
class Mapper::KeyTable {
 public:
  bool insert(const octomap::OcTreeKey& k) {
    if (2 * (list_.size() + 1) > slots_.size()) grow();
    const std::uint64_t v = pack(k);
    for (std::size_t h = hash(v);; h = (h + 1) & mask_) {
      if (stamp_[h] != gen_) {
        stamp_[h] = gen_, slots_[h] = v;
        list_.push_back(k);
        return true;
      }
      if (slots_[h] == v) return false;
    }
  }
  bool contains(const octomap::OcTreeKey& k) const {
    const std::uint64_t v = pack(k);
    for (std::size_t h = hash(v);; h = (h + 1) & mask_) {
      if (stamp_[h] != gen_) return false;
      if (slots_[h] == v) return true;
    }
  }
  void clear() {
    list_.clear();
    if (++gen_ == 0) std::fill(stamp_.begin(), stamp_.end(), 0u), gen_ = 1;
  }
  const std::vector<octomap::OcTreeKey>& keys() const { return list_; }

 private:
  static std::uint64_t pack(const octomap::OcTreeKey& k) {
    return static_cast<std::uint64_t>(k[0]) | static_cast<std::uint64_t>(k[1]) << 16 | static_cast<std::uint64_t>(k[2]) << 32;
  }
  std::size_t hash(std::uint64_t v) const { return static_cast<std::size_t>((v * 0x9E3779B97F4A7C15ull) >> 20) & mask_; }
  void grow() {
    const std::vector<octomap::OcTreeKey> keep = list_;
    const std::size_t n = std::max<std::size_t>(1 << 16, 2 * slots_.size());
    slots_.assign(n, 0);
    stamp_.assign(n, 0);
    mask_ = n - 1;
    gen_ = 1;
    list_.clear();
    for (const auto& k : keep) insert(k);
  }
  std::vector<std::uint64_t> slots_;
  std::vector<std::uint32_t> stamp_;
  std::vector<octomap::OcTreeKey> list_;
  std::size_t mask_ = 0;
  std::uint32_t gen_ = 1;
};

Mapper::Mapper(const MapperDef& def)
    : def_(def), tree_(std::make_shared<octomap::OcTree>(def.resolution_m)), free_(std::make_unique<KeyTable>()),
      occupied_(std::make_unique<KeyTable>()), ray_(std::make_unique<octomap::KeyRay>()) {}
Mapper::~Mapper() = default;

bool Mapper::insert(const DepthImage& d, const StateEstimate& x, const std::vector<Eigen::Vector3d>& people,
                    double person_radius_m) {
  if (seen_++ % std::max(1, def_.every_nth_frame) != 0) return false;
  Eigen::Isometry3d T_W_B = Eigen::Isometry3d::Identity();
  T_W_B.translate(x.p_WB);
  T_W_B.rotate(x.q_WB);
  const Eigen::Isometry3d T_W_C = T_W_B * d.T_B_C;
  const Eigen::Vector3d o = T_W_C.translation();
  const octomap::point3d origin(static_cast<float>(o.x()), static_cast<float>(o.y()), static_cast<float>(o.z()));
  free_->clear();
  occupied_->clear();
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
    for (const octomap::OcTreeKey& k : *ray_) free_->insert(k);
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
        carve(T_W_C * (ray.normalized() * (def_.free_range_m + 2 * def_.resolution_m)));
        continue;
      }
      const Eigen::Vector3d p = T_W_C * (ray * z);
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
      if (!occupied_->insert(key) && def_.discretize) continue;  // this cell's ray is cast already
      carve(p);
    }
  // lazy_eval = false: OctoMap updates the inner nodes on every touched path, so collision
  // queries (FCL reads inner nodes) see the new map without a whole-tree
  // updateInnerOccupancy(), which costs O(map size) per frame.
  for (const octomap::OcTreeKey& key : free_->keys())
    if (!occupied_->contains(key)) tree_->updateNode(key, false, false);
  for (const octomap::OcTreeKey& key : occupied_->keys()) tree_->updateNode(key, true, false);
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
  // OctoMap's .bt format: its header, then the tree's binary data. Written here rather than
  // through writeBinary / writeBinaryConst: Debian's liboctomap prints debug output from
  // those, and writeBinary turns the live tree into its maximum-likelihood version first.
  std::ofstream f(path, std::ios::binary);
  f << "# Octomap OcTree binary file\n# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
    << "id " << tree_->getTreeType() << "\n"
    << "size " << tree_->size() << "\n"
    << "res " << tree_->getResolution() << "\n"
    << "data\n";
  tree_->writeBinaryData(f);
  if (!f.flush()) throw std::runtime_error("cannot write " + path);
}

}  // namespace adit::autonomy
