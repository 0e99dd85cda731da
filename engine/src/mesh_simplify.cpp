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

Closure closure(const TriangleMesh& m) {
  if (m.triangles.empty()) return Closure::Open;
  // Per undirected edge (low, high): how often it is run low -> high and high -> low, and a
  // triangle on it; the triangles on an edge are one piece (union-find), which is wound one
  // way throughout when every edge is run once each way.
  struct Edge {
    int runs[2] = {0, 0};
    int triangle = -1;
  };
  std::unordered_map<std::uint64_t, Edge> edges;
  edges.reserve(m.triangles.size() * 2);
  std::vector<int> piece(m.triangles.size());
  for (std::size_t t = 0; t < piece.size(); ++t) piece[t] = static_cast<int>(t);
  auto root = [&](int t) {
    while (piece[t] != t) t = piece[t] = piece[piece[t]];
    return t;
  };
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = m.triangles[t][k], b = m.triangles[t][(k + 1) % 3];
      if (a == b) return Closure::Open;
      const std::uint64_t key =
          (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint32_t>(std::max(a, b));
      Edge& e = edges[key];
      ++e.runs[a < b ? 0 : 1];
      if (e.triangle < 0)
        e.triangle = static_cast<int>(t);
      else
        piece[root(static_cast<int>(t))] = root(e.triangle);
    }
  for (const auto& [key, e] : edges)
    if (e.runs[0] != 1 || e.runs[1] != 1) return Closure::Open;
  // Six times each piece's signed volume, the sum of p0 . (p1 x p2): all must agree in sign
  // (a cavity wound the other way, or a piece turned inside out, is not seen as a solid).
  std::unordered_map<int, double> volume6;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    volume6[root(static_cast<int>(t))] += m.vertices[tri[0]].dot(m.vertices[tri[1]].cross(m.vertices[tri[2]]));
  }
  int outward = 0, inward = 0;
  for (const auto& [r, v] : volume6) {
    if (v > 0)
      ++outward;
    else if (v < 0)
      ++inward;
    else
      return Closure::Open;  // flat: a sheet drawn on both sides
  }
  if (outward > 0 && inward > 0) return Closure::Open;
  return outward > 0 ? Closure::Outward : Closure::Inward;
}

}  // namespace adit
