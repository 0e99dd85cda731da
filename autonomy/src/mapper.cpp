#include "autonomy/mapper.hpp"

#include <octomap/OcTree.h>

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace adit::autonomy {

Mapper::Mapper(const MapperDef& def) : def_(def), tree_(std::make_shared<octomap::OcTree>(def.resolution_m)) {}
Mapper::~Mapper() = default;

bool Mapper::insert(const DepthImage& d, const StateEstimate& x, const std::vector<Eigen::Vector3d>& people,
                    double person_radius_m) {
  if (seen_++ % std::max(1, def_.every_nth_frame) != 0) return false;
  Eigen::Isometry3d T_W_B = Eigen::Isometry3d::Identity();
  T_W_B.translate(x.p_WB);
  T_W_B.rotate(x.q_WB);
  const Eigen::Isometry3d T_W_C = T_W_B * d.T_B_C;
  const Eigen::Vector3d o = T_W_C.translation();
  octomap::Pointcloud hits, misses;
  octomap::KeySet person_free;
  octomap::KeyRay ray_keys;
  const double r2 = person_radius_m * person_radius_m;
  auto onPerson = [&](const Eigen::Vector3d& p) {
    for (const Eigen::Vector3d& c : people)
      if ((p - c).head<2>().squaredNorm() < r2 && std::abs(p.z() - c.z()) < 1.2) return true;
    return false;
  };
  const int k = std::max(1, def_.pixel_stride);
  for (int v = k / 2; v < d.height; v += k)
    for (int u = k / 2; u < d.width; u += k) {
      const float z = d.depth_m[static_cast<std::size_t>(v) * d.width + u];
      const Eigen::Vector3d ray((u + 0.5 - d.cx) / d.fx, (v + 0.5 - d.cy) / d.fy, 1.0);
      if (std::isnan(z)) {
        // No return: free space along the ray up to free_range (the endpoint stays unknown).
        const Eigen::Vector3d p = T_W_C * (ray.normalized() * (def_.free_range_m + 2 * def_.resolution_m));
        misses.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
      } else {
        const Eigen::Vector3d p = T_W_C * (ray * z);
        if (!people.empty() && onPerson(p)) {
          // A person: free space up to them, nothing occupied (no ghost trail in the map).
          ++masked_;
          const octomap::point3d a(static_cast<float>(o.x()), static_cast<float>(o.y()), static_cast<float>(o.z()));
          const octomap::point3d b(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
          if (tree_->computeRayKeys(a, b, ray_keys)) person_free.insert(ray_keys.begin(), ray_keys.end());
          continue;
        }
        hits.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
      }
    }
  const octomap::point3d origin(static_cast<float>(o.x()), static_cast<float>(o.y()), static_cast<float>(o.z()));
  // lazy_eval = false: OctoMap updates the inner nodes on every touched path, so collision
  // queries (FCL reads inner nodes) see the new map without a whole-tree
  // updateInnerOccupancy(), which costs O(map size) per frame.
  tree_->insertPointCloud(hits, origin, def_.max_range_m, false, def_.discretize);
  // A ray longer than maxrange is inserted as free space only, up to maxrange.
  tree_->insertPointCloud(misses, origin, def_.free_range_m, false, def_.discretize);
  for (const octomap::OcTreeKey& key : person_free) tree_->updateNode(key, false, false);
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
