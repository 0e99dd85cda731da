#include "engine/mesh_simplify.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>

namespace adit {
namespace {

struct TripleHash {
  std::size_t operator()(const std::array<int, 3>& t) const {
    std::uint64_t h = 1469598103934665603ull;
    for (int v : t) h = (h ^ static_cast<std::uint32_t>(v)) * 1099511628211ull;
    return static_cast<std::size_t>(h);
  }
};

}  // namespace

TriangleMesh clusterVertices(const TriangleMesh& m, double cell_m) {
  TriangleMesh out;
  if (m.vertices.empty() || !(cell_m > 0)) return m;
  Eigen::Vector3d lo = m.vertices[0];
  for (const auto& v : m.vertices) lo = lo.cwiseMin(v);
  // Cube of each vertex, and each cube's index in the output; sums for the means.
  std::unordered_map<std::array<int, 3>, int, TripleHash> cube_index;
  std::vector<int> cluster(m.vertices.size());
  std::vector<Eigen::Vector3d> sum;
  std::vector<int> count;
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const Eigen::Vector3d c = ((m.vertices[i] - lo) / cell_m).array().floor();
    const std::array<int, 3> key{static_cast<int>(c.x()), static_cast<int>(c.y()), static_cast<int>(c.z())};
    const auto [it, fresh] = cube_index.emplace(key, static_cast<int>(sum.size()));
    if (fresh) sum.emplace_back(Eigen::Vector3d::Zero()), count.push_back(0);
    cluster[i] = it->second;
    sum[it->second] += m.vertices[i];
    ++count[it->second];
  }
  // Only clusters a kept triangle uses become vertices.
  std::vector<int> used(sum.size(), -1);
  std::unordered_set<std::array<int, 3>, TripleHash> seen;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    const std::array<int, 3> c{cluster[tri[0]], cluster[tri[1]], cluster[tri[2]]};
    if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) continue;
    std::array<int, 3> key = c;
    std::sort(key.begin(), key.end());
    if (!seen.insert(key).second) continue;
    std::array<int, 3> v{};
    for (int k = 0; k < 3; ++k) {
      if (used[c[k]] < 0) {
        used[c[k]] = static_cast<int>(out.vertices.size());
        out.vertices.push_back(sum[c[k]] / count[c[k]]);
      }
      v[k] = used[c[k]];
    }
    out.triangles.push_back(v);
    if (!m.surface.empty()) out.surface.push_back(m.surface[t]);
  }
  return out;
}

std::vector<MeshLevel> detailLevels(const TriangleMesh& m) {
  std::vector<MeshLevel> levels;
  if (m.triangles.size() < kDetailMinTriangles) return levels;
  double edges = 0;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) edges += (m.vertices[t[k]] - m.vertices[t[(k + 1) % 3]]).norm();
  const double mean_edge = edges / (3.0 * m.triangles.size());
  Eigen::Vector3d lo = m.vertices[0], hi = lo;
  for (const auto& v : m.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const double size = (hi - lo).maxCoeff();
  std::size_t last = m.triangles.size();
  for (double cell = mean_edge; cell <= size / 4; cell *= std::sqrt(2.0)) {
    TriangleMesh c = clusterVertices(m, cell);
    if (c.triangles.size() < 200) break;
    if (c.triangles.size() > last * 6 / 10) continue;
    last = c.triangles.size();
    levels.push_back({cell, std::move(c)});
  }
  return levels;
}

}  // namespace adit
